#include "sim/export/data_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iterator>
#include <stdexcept>

namespace fl::sim::exporting {

std::string data_file_text(const ExportModel& m, int types) {
  if (!m.bed) throw std::logic_error("data_file_text: the model has no bed");
  const dem::Particles& p = *m.bed;
  const auto& d = m.config.domain;
  std::string s;
  auto out = std::back_inserter(s);
  fmt::format_to(out, "flowlayer bed: {} particles at t = {:.17g} s of the setup\n\n{} atoms\n{} atom types\n\n",
                 p.size(), m.start_time, p.size(), types);
  fmt::format_to(out, "{:.17g} {:.17g} xlo xhi\n{:.17g} {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\nAtoms\n\n",
                 d.lo.x(), d.hi.x(), d.lo.y(), d.hi.y(), d.lo.z(), d.hi.z());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    const double density = p.mass[i] / (4.0 / 3.0 * M_PI * r * r * r);
    fmt::format_to(out, "{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id[i] + 1, p.material[i] + 1, 2.0 * r,
                   density, p.position[i].x(), p.position[i].y(), p.position[i].z());
  }
  fmt::format_to(out, "\nVelocities\n\n");
  for (std::size_t i = 0; i < p.size(); ++i)
    fmt::format_to(out, "{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id[i] + 1, p.velocity[i].x(),
                   p.velocity[i].y(), p.velocity[i].z(), p.angular_velocity[i].x(), p.angular_velocity[i].y(),
                   p.angular_velocity[i].z());
  return s;
}

}  // namespace fl::sim::exporting
