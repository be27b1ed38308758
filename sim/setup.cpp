#include "sim/setup.hpp"

#include "analysis/io/error.hpp"

#include <array>

namespace fl::sim {

namespace {
constexpr std::array<std::string_view, 3> kKindNames = {"drum", "ledge", "incline"};
static_assert(std::variant_size_v<SetupParams> == kKindNames.size());
}  // namespace

std::string_view to_string(SetupKind kind) { return kKindNames.at(static_cast<std::size_t>(kind)); }

SetupKind setup_kind_from_string(std::string_view name, const std::string& source, long line,
                                 const std::string& field) {
  for (std::size_t k = 0; k < kKindNames.size(); ++k)
    if (kKindNames[k] == name) return static_cast<SetupKind>(k);
  throw InputError(source, line, field, "is not a setup (choose drum, ledge or incline)", std::string(name));
}

Setup Setup::defaults(SetupKind kind) {
  switch (kind) {
    case SetupKind::Drum:
      return Setup{dem::DrumParams{}};
    case SetupKind::Ledge:
      return Setup{dem::LedgeParams{}};
    case SetupKind::Incline:
      return Setup{dem::InclineParams{}};
  }
  throw std::invalid_argument("Setup::defaults: not a setup kind");
}

void Setup::validate() const {
  std::visit(
      [](const auto& p) {
        p.validate();
        p.law.validate();
      },
      params);
}

}  // namespace fl::sim
