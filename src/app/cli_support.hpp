#pragma once
// Shared pieces of the CLI commands: printing diagnostics, the exit-code table, the CommandOutcome
// each command's handler returns to main(), and the validators of numeric flags.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "softplan/base/diagnostic.hpp"
#include "softplan/base/exit_codes.hpp"
#include "softplan/scene/scene.hpp"

namespace CLI {
class App;
class Formatter;
class Validator;
}  // namespace CLI

namespace softplan::app {

// Writes every diagnostic to stderr, one per line (errors and notices).
void print_diagnostics(const std::vector<Diagnostic>& diagnostics);

// "softplan COMMAND: notice: FLAG: MESSAGE" on stderr: a flag that has no effect in this
// combination says so, and the command goes on.
void print_flag_notice(const std::string& command, const std::string& flag,
                       const std::string& message);

// `--strict`: with warnings (RunResult::warnings), says on stderr that they fail the command and
// returns 2 (bad input: the scene asks for what the run can only approximate); otherwise `code`.
int strict_exit(bool strict, const std::vector<std::string>& warnings, int code);

// The exit-code table as text, for --help and the README.
std::string exit_code_help();

// The help formatter of every command: flags read as plain flags (CLI11 alone writes a negated
// flag's default into its name: `--no-hud{false}`).
std::shared_ptr<CLI::Formatter> help_formatter();

// The exit-code table is the top-level help's footer; every sub-command (and theirs) points to it
// in one line instead of repeating it. Called once every command is registered.
void point_to_exit_codes(CLI::App& app);

// `-q/--quiet` and `-v/--verbose`, worded alike on every command that prints progress.
struct Verbosity {
  bool quiet = false;    // errors and warnings only: no progress, summaries or notices
  bool verbose = false;  // also how long each stage took (stderr)
};
// `quiet_keeps`: what --quiet still prints on this command, for its help ("" = nothing on stdout).
void add_verbosity_flags(CLI::App& cmd, Verbosity& verbosity, const std::string& quiet_keeps = {});

// print_diagnostics, without the notices under --quiet.
void print_diagnostics(const std::vector<Diagnostic>& diagnostics, const Verbosity& verbosity);

// With --verbose: "softplan COMMAND: STAGE: 0.123 s" on stderr, the time since the previous
// stage (or since the clock was made).
class StageClock {
 public:
  StageClock(std::string command, const Verbosity& verbosity);
  void stage(const std::string& name);

 private:
  std::string command_;
  bool verbose_;
  std::chrono::steady_clock::time_point last_;
};

// ---- numeric flags: checked like scene keys ----
// Every floating-point flag takes a finite number within its bounds (CLI11's own PositiveNumber
// and Range let NaN through, and strtold reads "inf" and "1e400"); every integer flag a whole
// number in decimal within its range (CLI11 alone would read "010" as octal 8 and say only
// "Could not convert" for "-1"). A bad value is a ValidationError naming the flag
// ("--fps: expected a finite number > 0, got nan"): exit 2, before anything runs.

// The bounds of a floating-point flag; an absent end is unbounded (the value is finite anyway).
struct NumberBounds {
  std::optional<double> min;
  std::optional<double> max;
  bool min_open = false;  // min excluded
  bool max_open = false;  // max excluded

  static NumberBounds any() { return {}; }
  static NumberBounds positive() { return {0.0, std::nullopt, true, false}; }
  static NumberBounds non_negative() { return {0.0, std::nullopt, false, false}; }
  static NumberBounds closed(double lo, double hi) { return {lo, hi, false, false}; }
  static NumberBounds open(double lo, double hi) { return {lo, hi, true, true}; }

  [[nodiscard]] bool accepts(double value) const;
  // "a finite number > 0", "a finite number in [1, 179]", "a finite number".
  [[nodiscard]] std::string describe() const;
};

// "" when `text` is a finite number within `bounds`, else what was expected and what came
// ("expected a finite number > 0, got nan").
std::string check_finite_number(const std::string& text, const NumberBounds& bounds);
// "" when `text` is a whole number in decimal (an optional sign, digits) within [min, max], else
// the message; on success `text` is rewritten without sign or leading zeros, so that CLI11's
// conversion (which reads "010" as octal) takes the decimal value.
std::string check_whole_number(std::string& text, std::int64_t min, std::int64_t max);

// The CLI11 validators of the two checks: `->check(finite_number(NumberBounds::positive()))`,
// `->transform(whole_number(1, 8192))` (transform, not check: CLI11 would otherwise discard the
// rewritten text and read "010" as 8).
CLI::Validator finite_number(const NumberBounds& bounds = NumberBounds::any());
CLI::Validator whole_number(std::int64_t min, std::int64_t max);

// `--planner NAME` (the built-in planners) and `--seed N` (planner.seed and simulation.seed), the
// same on `run` and `compare`; "" and no seed: the scene's own.
void add_planner_option(CLI::App& cmd, std::string& planner);
void add_seed_option(CLI::App& cmd, std::optional<unsigned>& seed);

// `--gl osmesa|egl|auto` (render::kGlBackends) on `cmd`; `when` prefixes the help ("With
// --frames: ").
void add_gl_option(CLI::App& cmd, std::string& value, const std::string& when = {});

// The scene a frame log names (or `given`, from --scene) for `render` and `view`, its diagnostics
// printed; when it does not load, the message says to pass it with --scene.
std::optional<Scene> load_logged_scene(const std::string& logged, const std::string& given,
                                       const std::string& command);

// Each command registers a subcommand on `app` and sets `exit_code` when it runs.
struct CommandContext {
  int exit_code = to_int(ExitCode::kSuccess);
};

// Sets `cmd`'s callback: it lists the flags given on the command line (their names, for the
// "has no effect" notices), runs `command` with them and keeps its exit code in `context`.
void on_command(CLI::App& cmd, CommandContext& context,
                std::function<int(std::vector<std::string> given)> command);

void register_validate_command(CLI::App& app, CommandContext& context);
void register_render_command(CLI::App& app, CommandContext& context);
void register_run_command(CLI::App& app, CommandContext& context);
void register_bench_command(CLI::App& app, CommandContext& context);
void register_compare_command(CLI::App& app, CommandContext& context);
void register_sweep_command(CLI::App& app, CommandContext& context);
void register_view_command(CLI::App& app, CommandContext& context);
void register_export_command(CLI::App& app, CommandContext& context);

}  // namespace softplan::app
