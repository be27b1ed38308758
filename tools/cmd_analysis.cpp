#include "tools/commands.hpp"

namespace fl::tools {
void register_analysis_commands(CLI::App& /*app*/) {}
}  // namespace fl::tools
