// flowlayer — command-line entry point. Verbs live in cmd_*.cpp; errors end here with a
// message that says what and where, and a non-zero exit.
#include "analysis/io/error.hpp"
#include "sim/build_info.hpp"
#include "tools/cli_util.hpp"
#include "tools/commands.hpp"

#include <fmt/core.h>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  CLI::App app{"flowlayer: DEM of dense granular flow and flowing-layer analysis (Algorithm 1)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", fmt::format("flowlayer {} (commit {})", fl::build::version(), fl::build::commit()));
  fl::tools::set_command_line(fl::tools::shell_command(argc, argv));
  fl::tools::register_simulate(app);
  fl::tools::register_layer(app);
  fl::tools::register_sweep(app);
  fl::tools::register_quiver(app);
  fl::tools::register_inspect(app);
  fl::tools::register_regime(app);
  fl::tools::register_kpi_commands(app);
  fl::tools::register_plot_commands(app);
  fl::tools::register_simulate_ledge(app);
  fl::tools::register_simulate_incline(app);
  fl::tools::register_kpi_heap(app);
  fl::tools::register_campaign_commands(app);
  fl::tools::register_diagnose(app);
  fl::tools::register_export(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const fl::InputError& e) {
    std::fprintf(stderr, "flowlayer: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flowlayer: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
