#include "app/cli_support.hpp"

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string_view>

#include "plan/planner_registry.hpp"
#include "softplan/render/gl_context.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::app {
namespace {

// The way a user writes a number, without trailing zeros ("-3", "0.5", "1e-05").
std::string number_text(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

// What a value looked like, for "got ...": the text itself, or a word for an empty one.
std::string given_text(const std::string& text) {
  return text.empty() ? std::string("an empty value") : text;
}

}  // namespace

void on_command(CLI::App& cmd, CommandContext& context,
                std::function<int(std::vector<std::string> given)> command) {
  cmd.callback([&cmd, &context, command = std::move(command)] {
    std::vector<std::string> given;
    for (const CLI::Option* option : cmd.get_options()) {
      if (option->count() > 0) given.push_back(option->get_name());
    }
    context.exit_code = command(std::move(given));
  });
}

void print_diagnostics(const std::vector<Diagnostic>& diagnostics) {
  for (const Diagnostic& d : diagnostics) std::fprintf(stderr, "%s\n", d.to_string().c_str());
}

void print_flag_notice(const std::string& command, const std::string& flag,
                       const std::string& message) {
  std::fprintf(stderr, "softplan %s: notice: %s: %s\n", command.c_str(), flag.c_str(),
               message.c_str());
}

int strict_exit(bool strict, const std::vector<std::string>& warnings, int code) {
  if (!strict || warnings.empty()) return code;
  std::fprintf(stderr, "softplan: --strict: %zu warning(s) make this an error (exit 2)\n",
               warnings.size());
  return to_int(ExitCode::kBadInput);
}

std::string exit_code_help() {
  return "Exit codes:\n"
         "  0  success (a run reached its goal)\n"
         "  1  internal error (a bug, or the environment: output not writable, no GL context)\n"
         "  2  bad input (scene, mesh or argument invalid; the message says file:line:col)\n"
         "  3  no_safe_path: routes existed; every one broke a material limit or stalled the "
         "body\n"
         "  4  replan_budget: planner.max_replans segments failed\n"
         "  5  unstable: NaN/inf, runaway speed or energy (the report says where)\n"
         "  6  time_budget: simulation.max_time or the wall-clock budget ran out\n"
         "  7  roadmap_budget: start and goal never connected within the planner's budget\n"
         "  8  tunnelled: body nodes passed through an obstacle in a free run (tunnelled_nodes)\n"
         "  130  interrupted: SIGINT (the report is complete up to the interruption)\n"
         "  143  interrupted: SIGTERM (the report is complete up to the interruption)\n";
}

namespace {

class PlainFlagFormatter : public CLI::Formatter {
 public:
  std::string make_option_name(const CLI::Option* option, bool is_positional) const override {
    std::string name = CLI::Formatter::make_option_name(option, is_positional);
    // "--no-hud{false}": the braces hold the value the flag stores, never something to type.
    for (std::size_t open = name.find('{'); open != std::string::npos; open = name.find('{')) {
      const std::size_t close = name.find('}', open);
      if (close == std::string::npos) break;
      name.erase(open, close - open + 1);
    }
    return name;
  }
};

void point_below(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands({})) {
    sub->footer("Exit codes: see `softplan --help`.");
    point_below(*sub);
  }
}

}  // namespace

std::shared_ptr<CLI::Formatter> help_formatter() { return std::make_shared<PlainFlagFormatter>(); }

void point_to_exit_codes(CLI::App& app) {
  app.footer(exit_code_help());
  point_below(app);
}

void add_verbosity_flags(CLI::App& cmd, Verbosity& verbosity, const std::string& quiet_keeps) {
  CLI::Option* quiet =
      cmd.add_flag("-q,--quiet", verbosity.quiet,
                   "Errors and warnings only: no progress, summaries or notices" +
                       (quiet_keeps.empty() ? std::string(" (the exit code says how it ended)")
                                            : "; " + quiet_keeps + " still prints"));
  cmd.add_flag("-v,--verbose", verbosity.verbose, "Also how long each stage took (on stderr)")
      ->excludes(quiet);
}

void print_diagnostics(const std::vector<Diagnostic>& diagnostics, const Verbosity& verbosity) {
  for (const Diagnostic& d : diagnostics) {
    if (verbosity.quiet && d.severity == Severity::kNotice) continue;
    std::fprintf(stderr, "%s\n", d.to_string().c_str());
  }
}

StageClock::StageClock(std::string command, const Verbosity& verbosity)
    : command_(std::move(command)),
      verbose_(verbosity.verbose),
      last_(std::chrono::steady_clock::now()) {}

void StageClock::stage(const std::string& name) {
  const auto now = std::chrono::steady_clock::now();
  if (verbose_) {
    std::fprintf(stderr, "softplan %s: %s: %.3f s\n", command_.c_str(), name.c_str(),
                 std::chrono::duration<double>(now - last_).count());
  }
  last_ = now;
}

// ---- numeric flags ----

bool NumberBounds::accepts(double value) const {
  if (!std::isfinite(value)) return false;
  if (min && (min_open ? !(value > *min) : !(value >= *min))) return false;
  if (max && (max_open ? !(value < *max) : !(value <= *max))) return false;
  return true;
}

std::string NumberBounds::describe() const {
  if (min && max) {
    return "a finite number in " + std::string(min_open ? "(" : "[") + number_text(*min) + ", " +
           number_text(*max) + (max_open ? ")" : "]");
  }
  if (min) return "a finite number " + std::string(min_open ? "> " : ">= ") + number_text(*min);
  if (max) return "a finite number " + std::string(max_open ? "< " : "<= ") + number_text(*max);
  return "a finite number";
}

std::string check_finite_number(const std::string& text, const NumberBounds& bounds) {
  const std::string expected = "expected " + bounds.describe() + ", got ";
  if (text.empty()) return expected + given_text(text);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') return expected + "`" + text + "`";
  // strtod reads "nan", "inf" and an overflow such as "1e400" (as inf): none is a value.
  if (!std::isfinite(value)) return expected + text + " (not finite)";
  if (!bounds.accepts(value)) return expected + text;
  return "";
}

std::string check_whole_number(std::string& text, std::int64_t min, std::int64_t max) {
  const std::string expected =
      "expected a whole number in [" + std::to_string(min) + ", " + std::to_string(max) + "], got ";
  std::size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) negative = text[i++] == '-';
  if (i == text.size()) return expected + given_text(text);
  // Magnitudes up to 2^63 fit; anything with more digits than that is out of range anyway.
  constexpr std::uint64_t kLimit = std::uint64_t{1} << 63U;
  std::uint64_t magnitude = 0;
  bool too_big = false;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c < '0' || c > '9') return expected + "`" + text + "`";
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (magnitude > (kLimit - digit) / 10) too_big = true;
    if (!too_big) magnitude = magnitude * 10 + digit;
  }
  if (too_big || (!negative && magnitude == kLimit)) return expected + text;
  const std::int64_t value = negative
                                 ? (magnitude == kLimit ? std::numeric_limits<std::int64_t>::min()
                                                        : -static_cast<std::int64_t>(magnitude))
                                 : static_cast<std::int64_t>(magnitude);
  if (value < min || value > max) return expected + text;
  text = std::to_string(value);
  return "";
}

CLI::Validator finite_number(const NumberBounds& bounds) {
  std::string description = bounds.describe();
  description.erase(0, std::string("a ").size());  // "finite number > 0"
  return {[bounds](std::string& text) { return check_finite_number(text, bounds); }, description};
}

CLI::Validator whole_number(std::int64_t min, std::int64_t max) {
  return {[min, max](std::string& text) { return check_whole_number(text, min, max); },
          "whole number in [" + std::to_string(min) + ", " + std::to_string(max) + "]"};
}

void add_planner_option(CLI::App& cmd, std::string& planner) {
  std::vector<std::string> names;
  for (const PlannerEntry& e : builtin_planners()) names.emplace_back(e.name);
  cmd.add_option("--planner", planner, "Planner for scenes with a task (default: planner.type)")
      ->check(CLI::IsMember(names));
}

void add_seed_option(CLI::App& cmd, std::optional<unsigned>& seed) {
  cmd.add_option("--seed", seed, "Planner seed (default: planner.seed)")
      ->transform(whole_number(0, std::numeric_limits<unsigned>::max()));
}

void add_gl_option(CLI::App& cmd, std::string& value, const std::string& when) {
  std::vector<std::string> names;
  for (const std::string_view name : render::kGlBackends.names()) names.emplace_back(name);
  cmd.add_option("--gl", value,
                 when +
                     "the OpenGL context: osmesa or egl (surfaceless); auto: OSMesa when it "
                     "loads, else EGL")
      ->check(CLI::IsMember(names));
}

std::optional<Scene> load_logged_scene(const std::string& logged, const std::string& given,
                                       const std::string& command) {
  const std::string path = given.empty() ? logged : given;
  Result<Scene> scene = load_scene(path);
  print_diagnostics(scene.diagnostics());
  if (scene.ok()) return std::move(scene).value();
  std::fprintf(stderr,
               "softplan %s: the run's scene %s could not be loaded; pass it with --scene\n",
               command.c_str(), path.c_str());
  return std::nullopt;
}

}  // namespace softplan::app
