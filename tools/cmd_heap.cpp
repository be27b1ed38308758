#include "tools/commands.hpp"

namespace fl::tools {
void register_heap_commands(CLI::App& /*app*/) {}
}  // namespace fl::tools
