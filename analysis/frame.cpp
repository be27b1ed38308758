#include "analysis/frame.hpp"

#include "analysis/huge_pages.hpp"
#include "analysis/io/error.hpp"

#include <cmath>
#include <sstream>

namespace fl::analysis {

namespace {
/// m.resize(rows, cols), a fresh allocation advised for huge pages (analysis/huge_pages.hpp).
template <class M>
void resize_huge(M& m, Eigen::Index rows, Eigen::Index cols) {
  const bool fresh = m.size() != rows * cols;
  m.resize(rows, cols);
  if (fresh) advise_huge_pages(m.data(), static_cast<std::size_t>(m.size()) * sizeof(typename M::Scalar));
}
}  // namespace

void Frame::resize(std::size_t n, bool with_angular_velocity) {
  const auto rows = static_cast<Eigen::Index>(n);
  analysis::resize_huge(id, n);
  resize_huge(position, rows, 3);
  resize_huge(velocity, rows, 3);
  if (with_angular_velocity) {
    if (!angular_velocity) angular_velocity.emplace();
    resize_huge(*angular_velocity, rows, 3);  // the storage of the frame before is reused
  } else {
    angular_velocity.reset();
  }
  resize_huge(diameter, rows, 1);
  resize_huge(mass, rows, 1);
  analysis::resize_huge(material, n);
}

namespace {
std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
void check_rows(const std::string& where, const char* field, Eigen::Index rows, std::size_t n) {
  if (static_cast<std::size_t>(rows) != n) {
    throw InputError(where, 0, field, "has " + std::to_string(rows) + " rows for " + std::to_string(n) + " particles");
  }
}
void check_finite(const std::string& where, const char* field, const RowMatX3& m, const std::vector<std::int64_t>& id) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(m(i, c))) {
        throw InputError(where, 0, std::string(field) + "[" + std::to_string(c) + "]",
                         "is not finite for particle id " + std::to_string(id[static_cast<std::size_t>(i)]),
                         num(m(i, c)));
      }
    }
  }
}
}  // namespace

void Frame::validate(const std::string& where) const {
  const std::size_t n = id.size();
  check_rows(where, "position", position.rows(), n);
  check_rows(where, "velocity", velocity.rows(), n);
  check_rows(where, "diameter", diameter.size(), n);
  check_rows(where, "mass", mass.size(), n);
  if (angular_velocity) check_rows(where, "angular_velocity", angular_velocity->rows(), n);
  if (!material.empty() && material.size() != n) {
    throw InputError(where, 0, "material",
                     "has " + std::to_string(material.size()) + " rows for " + std::to_string(n) + " particles");
  }
  if (force) check_rows(where, "force", force->rows(), n);
  if (!contacts.empty() && contacts.size() != n) {
    throw InputError(where, 0, "contacts",
                     "has " + std::to_string(contacts.size()) + " rows for " + std::to_string(n) + " particles");
  }
  if (!std::isfinite(time)) throw InputError(where, 0, "time", "is not finite", num(time));
  check_finite(where, "position", position, id);
  check_finite(where, "velocity", velocity, id);
  if (angular_velocity) check_finite(where, "angular_velocity", *angular_velocity, id);
  if (force) check_finite(where, "force", *force, id);
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (!(std::isfinite(diameter[k]) && diameter[k] > 0.0)) {
      throw InputError(where, 0, "diameter", "must be finite and > 0 for particle id " + std::to_string(id[i]),
                       num(diameter[k]));
    }
    if (!(std::isfinite(mass[k]) && mass[k] > 0.0)) {
      throw InputError(where, 0, "mass", "must be finite and > 0 for particle id " + std::to_string(id[i]),
                       num(mass[k]));
    }
  }
}

}  // namespace fl::analysis
