// softplan: plan and simulate motions of pressurized soft bodies. Exceptions stop here, at the CLI
// boundary; everything below reports through Result values and status flags.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "app/cli_support.hpp"

int main(int argc, char** argv) {
  using namespace softplan;
  CLI::App app{"softplan — motion planning for physically simulated soft bodies"};
  app.footer(app::exit_code_help());
  app.require_subcommand(1);
  app::CommandContext context;
  app::register_validate_command(app, context);
  app::register_render_command(app, context);
  app::register_run_command(app, context);
  app::register_bench_command(app, context);
  app::register_compare_command(app, context);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    // CLI11 returns 0 for --help; any real parse error is bad input.
    return rc == 0 ? 0 : to_int(ExitCode::kBadInput);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "softplan: internal error: %s\n", e.what());
    return to_int(ExitCode::kInternalError);
  }
  return context.exit_code;
}
