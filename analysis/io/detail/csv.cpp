#include "analysis/io/detail/csv.hpp"

#include "analysis/io/detail/text.hpp"

#include <cctype>
#include <numbers>
#include <utility>

namespace fl::io::detail {
namespace {

struct Name {
  const char* normalized;
  Slot slot;
};

// Header names after normalisation: units in brackets removed, lower case, letters and digits only.
constexpr Name kNames[] = {
    {"time", Slot::Time},
    {"t", Slot::Time},
    {"id", Slot::Id},
    {"particleid", Slot::Id},
    {"pid", Slot::Id},
    {"x", Slot::PosX},
    {"posx", Slot::PosX},
    {"positionx", Slot::PosX},
    {"y", Slot::PosY},
    {"posy", Slot::PosY},
    {"positiony", Slot::PosY},
    {"z", Slot::PosZ},
    {"posz", Slot::PosZ},
    {"positionz", Slot::PosZ},
    {"vx", Slot::VelX},
    {"velx", Slot::VelX},
    {"velocityx", Slot::VelX},
    {"vy", Slot::VelY},
    {"vely", Slot::VelY},
    {"velocityy", Slot::VelY},
    {"vz", Slot::VelZ},
    {"velz", Slot::VelZ},
    {"velocityz", Slot::VelZ},
    {"wx", Slot::AngX},
    {"omegax", Slot::AngX},
    {"angvelx", Slot::AngX},
    {"angularvelocityx", Slot::AngX},
    {"wy", Slot::AngY},
    {"omegay", Slot::AngY},
    {"angvely", Slot::AngY},
    {"angularvelocityy", Slot::AngY},
    {"wz", Slot::AngZ},
    {"omegaz", Slot::AngZ},
    {"angvelz", Slot::AngZ},
    {"angularvelocityz", Slot::AngZ},
    {"diameter", Slot::Diameter},
    {"physicaldiameter", Slot::Diameter},
    {"radius", Slot::Radius},
    {"physicalradius", Slot::Radius},
    {"mass", Slot::Mass},
    {"type", Slot::Type},
    {"material", Slot::Type},
    {"particletype", Slot::Type},
};

std::string_view unquote(std::string_view s) {
  s = trim(s);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = trim(s.substr(1, s.size() - 2));
  return s;
}

std::string normalize_unit(std::string_view u) {
  std::string r;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const char c = u[i];
    const auto uc = static_cast<unsigned char>(c);
    // UTF-8: "\xc2\xb7" middle dot (dropped), "\xc2\xb5" / "\xce\xbc" micro (-> 'u').
    if (i + 1 < u.size()) {
      const std::string_view two = u.substr(i, 2);
      if (two == "\xc2\xb7") {
        ++i;
        continue;
      }
      if (two == "\xc2\xb5" || two == "\xce\xbc") {
        r.push_back('u');
        ++i;
        continue;
      }
    }
    if (std::isspace(uc) || c == '^' || c == '*' || c == '.') continue;
    r.push_back(static_cast<char>(std::tolower(uc)));
  }
  return r;
}

}  // namespace

void split_csv(std::string_view line, char delim, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"') {
      quoted = !quoted;
    } else if (c == delim && !quoted) {
      out.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  }
  out.push_back(line.substr(start));
}

CsvColumn classify_column(std::string_view raw) {
  CsvColumn c;
  const std::string_view name = unquote(raw);
  c.name = std::string(name);
  std::string bare;
  int depth = 0;
  std::string unit;
  for (char ch : name) {
    if (ch == '[' || ch == '(') {
      ++depth;
      continue;
    }
    if ((ch == ']' || ch == ')') && depth > 0) {
      --depth;
      continue;
    }
    if (depth > 0) {
      if (unit.size() < 64) unit += ch;
      continue;
    }
    const auto uc = static_cast<unsigned char>(ch);
    if (std::isalnum(uc)) bare += static_cast<char>(std::tolower(uc));
  }
  c.unit = std::string(trim(unit));
  for (const Name& n : kNames) {
    if (bare == n.normalized) {
      c.slot = n.slot;
      break;
    }
  }
  return c;
}

bool parse_csv_header(std::string_view line, std::vector<CsvColumn>& cols, char& delim) {
  std::size_t counts[3] = {0, 0, 0};  // ';', '\t', ','
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (quoted) continue;
    if (c == ';') ++counts[0];
    if (c == '\t') ++counts[1];
    if (c == ',') ++counts[2];
  }
  if (counts[0] == 0 && counts[1] == 0 && counts[2] == 0) return false;
  delim = counts[0] >= counts[1] && counts[0] >= counts[2] ? ';' : counts[1] >= counts[2] ? '\t' : ',';
  std::vector<std::string_view> fields;
  split_csv(line, delim, fields);
  cols.clear();
  bool has_x = false;
  for (std::string_view f : fields) {
    cols.push_back(classify_column(f));
    if (cols.back().slot == Slot::PosX) has_x = true;
  }
  return has_x;
}

bool is_length_like(Slot s) {
  switch (s) {
    case Slot::PosX:
    case Slot::PosY:
    case Slot::PosZ:
    case Slot::VelX:
    case Slot::VelY:
    case Slot::VelZ:
    case Slot::Diameter:
    case Slot::Radius:
      return true;
    default:
      return false;
  }
}

const char* quantity_name(Slot s) {
  switch (s) {
    case Slot::Time:
      return "time";
    case Slot::PosX:
    case Slot::PosY:
    case Slot::PosZ:
    case Slot::Diameter:
    case Slot::Radius:
      return "length";
    case Slot::VelX:
    case Slot::VelY:
    case Slot::VelZ:
      return "velocity";
    case Slot::AngX:
    case Slot::AngY:
    case Slot::AngZ:
      return "angular velocity";
    case Slot::Mass:
      return "mass";
    default:
      return "value";
  }
}

bool unit_factor(const CsvColumn& c, double& factor) {
  factor = 1.0;
  const std::string u = normalize_unit(c.unit);
  if (u.empty()) return true;
  struct U {
    const char* text;
    double f;
  };
  static constexpr U kLength[] = {{"m", 1.0}, {"mm", 1e-3}, {"cm", 1e-2}, {"um", 1e-6}, {"micron", 1e-6}};
  static constexpr U kTime[] = {{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}};
  static constexpr U kVelocity[] = {{"m/s", 1.0},    {"ms-1", 1.0},  {"mm/s", 1e-3},
                                    {"mms-1", 1e-3}, {"cm/s", 1e-2}, {"cms-1", 1e-2}};
  static constexpr U kAngular[] = {{"rad/s", 1.0},
                                   {"rads-1", 1.0},
                                   {"1/s", 1.0},
                                   {"s-1", 1.0},
                                   {"deg/s", std::numbers::pi / 180.0},
                                   {"degs-1", std::numbers::pi / 180.0},
                                   {"rpm", 2.0 * std::numbers::pi / 60.0}};
  static constexpr U kMass[] = {{"kg", 1.0}, {"g", 1e-3}, {"mg", 1e-6}};
  const auto look = [&](const auto& table) {
    for (const U& x : table) {
      if (u == x.text) {
        factor = x.f;
        return true;
      }
    }
    return false;
  };
  switch (c.slot) {
    case Slot::Time:
      return look(kTime);
    case Slot::PosX:
    case Slot::PosY:
    case Slot::PosZ:
    case Slot::Diameter:
    case Slot::Radius:
      return look(kLength);
    case Slot::VelX:
    case Slot::VelY:
    case Slot::VelZ:
      return look(kVelocity);
    case Slot::AngX:
    case Slot::AngY:
    case Slot::AngZ:
      return look(kAngular);
    case Slot::Mass:
      return look(kMass);
    default:
      return true;  // ID, Type: units ignored
  }
}

const char* accepted_names(Slot s) {
  switch (s) {
    case Slot::Time:
      return "'Time', 'T'";
    case Slot::Id:
      return "'ID', 'Particle ID', 'PID'";
    case Slot::PosX:
      return "'Position X', 'Pos X', 'X'";
    case Slot::PosY:
      return "'Position Y', 'Pos Y', 'Y'";
    case Slot::PosZ:
      return "'Position Z', 'Pos Z', 'Z'";
    case Slot::VelX:
      return "'Velocity X', 'Vel X', 'Vx'";
    case Slot::VelY:
      return "'Velocity Y', 'Vel Y', 'Vy'";
    case Slot::VelZ:
      return "'Velocity Z', 'Vel Z', 'Vz'";
    case Slot::AngX:
      return "'Angular Velocity X', 'AngVel X', 'Omega X', 'Wx'";
    case Slot::AngY:
      return "'Angular Velocity Y', 'AngVel Y', 'Omega Y', 'Wy'";
    case Slot::AngZ:
      return "'Angular Velocity Z', 'AngVel Z', 'Omega Z', 'Wz'";
    case Slot::Diameter:
      return "'Diameter', 'Physical Diameter', or 'Radius', 'Physical Radius'";
    case Slot::Radius:
      return "'Radius', 'Physical Radius'";
    case Slot::Mass:
      return "'Mass'";
    case Slot::Type:
      return "'Type', 'Material', 'Particle Type'";
    default:
      return "";
  }
}

std::string_view csv_number_text(std::string_view field, char delim, std::string& buf) {
  std::string_view t = unquote(field);
  if (delim == ';' && t.find(',') != std::string_view::npos && t.find('.') == std::string_view::npos) {
    buf.assign(t);
    for (char& c : buf) {
      if (c == ',') c = '.';
    }
    return buf;
  }
  return t;
}

}  // namespace fl::io::detail
