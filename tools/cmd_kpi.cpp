#include "tools/commands.hpp"

namespace fl::tools {
void register_kpi_commands(CLI::App& /*app*/) {}
}  // namespace fl::tools
