#pragma once
// Shared pieces of the CLI commands: printing diagnostics, the exit-code table, and the
// CommandOutcome each command's handler returns to main().

#include <string>
#include <vector>

#include "softplan/base/diagnostic.hpp"
#include "softplan/base/exit_codes.hpp"

namespace CLI {
class App;
}

namespace softplan::app {

// Writes every diagnostic to stderr, one per line (errors and notices).
void print_diagnostics(const std::vector<Diagnostic>& diagnostics);

// The exit-code table as text, for --help and the README.
std::string exit_code_help();

// Each command registers a subcommand on `app` and sets `exit_code` when it runs.
struct CommandContext {
  int exit_code = to_int(ExitCode::kSuccess);
};

void register_validate_command(CLI::App& app, CommandContext& context);
void register_render_command(CLI::App& app, CommandContext& context);
void register_run_command(CLI::App& app, CommandContext& context);
void register_bench_command(CLI::App& app, CommandContext& context);
void register_compare_command(CLI::App& app, CommandContext& context);

}  // namespace softplan::app
