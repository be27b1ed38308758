#include "tools/commands.hpp"

namespace fl::tools {
void register_simulate(CLI::App& /*app*/) {}
}  // namespace fl::tools
