// flowlayer CLI — each verb registers itself on the top-level app.
#pragma once

#include <CLI/CLI.hpp>

namespace fl::tools {

void register_simulate(CLI::App& app);           // cmd_simulate.cpp
void register_analysis_commands(CLI::App& app);  // cmd_analysis.cpp: layer, quiver, sweep, regime
void register_kpi_commands(CLI::App& app);       // cmd_kpi.cpp: kpi, plot
/// cmd_heap.cpp: `simulate ledge|incline` and `kpi ledge|incline`; call after the two above.
void register_heap_commands(CLI::App& app);

}  // namespace fl::tools
