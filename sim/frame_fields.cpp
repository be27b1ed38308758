#include "sim/frame_fields.hpp"

#include "analysis/io/error.hpp"
#include "dem/neighbours.hpp"

#include <algorithm>
#include <sstream>

namespace fl::sim {

FrameFields parse_frame_fields(const std::string& list, const std::string& option) {
  FrameFields f;
  std::stringstream ss(list);
  for (std::string name; std::getline(ss, name, ',');) {
    if (name == "force") {
      f.force = true;
    } else if (name == "contacts") {
      f.contacts = true;
    } else if (!name.empty()) {
      throw InputError("command line", 0, option, "expected a list of force, contacts", name);
    }
  }
  return f;
}

std::string to_string(const FrameFields& f) {
  if (f.force && f.contacts) return "force,contacts";
  if (f.force) return "force";
  return f.contacts ? "contacts" : "";
}

std::vector<std::int32_t> contact_counts(const dem::System& sys) {
  const dem::Particles& p = sys.particles();
  std::vector<std::int32_t> n(p.size(), 0);
  if (p.size() == 0) return n;
  const double r_min = *std::min_element(p.radius.begin(), p.radius.end());
  dem::NeighbourList list;  // every pair within r_i + r_j + skin; the touching ones are counted
  const dem::Domain& domain = sys.config().domain;
  list.build(p.position, p.radius, domain, 0.1 * r_min, 1);
  for (std::size_t k = 0; k < list.pair_count(); ++k) {
    const std::uint32_t i = list.pair_i()[k], j = list.pair_j()[k];
    const double reach = p.radius[i] + p.radius[j];
    if (domain.delta(p.position[i], p.position[j]).squaredNorm() < reach * reach) {
      ++n[i];
      ++n[j];
    }
  }
  std::vector<dem::Wall> walls = sys.walls();
  for (dem::Wall& w : walls) {
    w.update(sys.time());
    for (std::size_t i = 0; i < p.size(); ++i)
      if (w.contact(p.position[i], p.radius[i])) ++n[i];
  }
  return n;
}

}  // namespace fl::sim
