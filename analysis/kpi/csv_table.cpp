// flowlayer — small CSV table reader (see csv_table.hpp).
#include "analysis/kpi/csv_table.hpp"

#include "analysis/io/error.hpp"

#include <charconv>
#include <cmath>
#include <fstream>

namespace fl::kpi {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line, const std::string& file, long ln) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (quoted) throw InputError(file, ln, "", "unterminated quote");
  out.push_back(trim(cur));
  return out;
}

}  // namespace

double parse_csv_number(const std::string& text, const std::string& file, long line, const std::string& field) {
  const std::string t = trim(text);
  double v = 0.0;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (first != last && *first == '+') ++first;
  const auto r = std::from_chars(first, last, v);
  if (t.empty() || r.ec != std::errc() || r.ptr != last || !std::isfinite(v)) {
    throw InputError(file, line, field, "is not a finite number", t);
  }
  return v;
}

CsvTable read_csv_table(const std::filesystem::path& path) {
  CsvTable t;
  t.path = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(t.path, 0, "", "cannot open CSV file");
  std::string line;
  long ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string s = trim(line);
    if (s.empty()) continue;
    if (s.front() == '#') {
      t.comments.push_back(s.substr(1));
      continue;
    }
    auto fields = split(line, t.path, ln);
    if (t.header.empty()) {
      t.header = std::move(fields);
      t.header_line = ln;
      continue;
    }
    if (fields.size() != t.header.size()) {
      throw InputError(
          t.path, ln, "",
          "row has " + std::to_string(fields.size()) + " fields, the header has " + std::to_string(t.header.size()));
    }
    t.rows.push_back(std::move(fields));
    t.row_line.push_back(ln);
  }
  if (t.header.empty()) throw InputError(t.path, 0, "", "empty CSV file (no header row)");
  return t;
}

std::optional<std::size_t> CsvTable::find_column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  return std::nullopt;
}

std::size_t CsvTable::column(const std::string& name) const {
  if (auto c = find_column(name)) return *c;
  std::string have;
  for (const auto& h : header) have += (have.empty() ? "" : ",") + h;
  throw InputError(path, header_line, name, "missing column (header: " + have + ")");
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  return parse_csv_number(rows.at(row).at(col), path, row_line.at(row), header.at(col));
}

std::optional<double> CsvTable::optional_number(std::size_t row, std::size_t col) const {
  const std::string& s = rows.at(row).at(col);
  if (s.empty()) return std::nullopt;
  return number(row, col);
}

}  // namespace fl::kpi
