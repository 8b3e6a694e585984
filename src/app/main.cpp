// softplan: plan and simulate motions of pressurized soft bodies. Exceptions stop here, at the CLI
// boundary; everything below reports through Result values and status flags.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "app/cli_support.hpp"
#include "softplan/base/version.hpp"

namespace {

// `softplan frobnicate`: say which commands exist (CLI11 alone says "A subcommand is required").
bool reject_unknown_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  std::string known;
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->get_name() == argv[1]) return false;
    known += (known.empty() ? "" : ", ") + sub->get_name();
  }
  std::fprintf(stderr, "softplan: unknown command `%s`; expected one of: %s (see --help)\n",
               argv[1], known.c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace softplan;
  CLI::App app{"softplan — motion planning for physically simulated soft bodies"};
  app.formatter(app::help_formatter());
  app.require_subcommand(1);
  app.set_version_flag("--version", "softplan " + std::string(softplan_version()));
  app::CommandContext context;
  app::register_validate_command(app, context);
  app::register_render_command(app, context);
  app::register_run_command(app, context);
  app::register_bench_command(app, context);
  app::register_compare_command(app, context);
  app::register_sweep_command(app, context);
  app::register_view_command(app, context);
  app::register_export_command(app, context);
  app::point_to_exit_codes(app);
  if (reject_unknown_command(app, argc, argv)) return to_int(ExitCode::kBadInput);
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
