// flowlayer — command-line entry point. Verbs live in cmd_*.cpp; errors end here with a
// message that says what and where, and a non-zero exit: no arguments print the help (exit 0),
// a usage error (an unknown option, a missing or malformed value) and bad input exit 2, other
// errors 1, every message prefixed "flowlayer:".
#include "analysis/io/error.hpp"
#include "sim/build_info.hpp"
#include "tools/cli_util.hpp"
#include "tools/commands.hpp"
#include "tools/option_checks.hpp"

#include <fmt/core.h>

#include <cstdio>
#include <exception>
#include <iostream>

namespace {

/// CLI11's parse errors under the project's conventions: help and version on stdout (exit 0), a
/// verb's own exit status (CLI::RuntimeError) as it is, every usage error exit 2 with the prefix.
int parse_error_exit(const CLI::App& app, const CLI::ParseError& e) {
  if (e.get_exit_code() == 0) return app.exit(e);  // --help, --help-all, --version
  if (dynamic_cast<const CLI::RuntimeError*>(&e) != nullptr) return e.get_exit_code();
  std::fprintf(stderr, "flowlayer: error: %s\nRun with --help for more information.\n", e.what());
  return 2;
}

}  // namespace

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
  fl::tools::require_finite_numbers(app);
  if (argc <= 1) {
    std::cout << app.help();
    return 0;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return parse_error_exit(app, e);
  } catch (const fl::InputError& e) {
    std::fprintf(stderr, "flowlayer: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flowlayer: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
