// The aggregated files of a sweep (sweep_outputs.hpp).

#include "sweep/sweep_outputs.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "run/run_directory.hpp"
#include "sweep/ompl_log.hpp"
#include "sweep/shell_command.hpp"

namespace softplan::sweep {
namespace {

std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return "unknown";
  return name;
}

std::string iso_now() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &local);
  return text;
}

// "Intel(R) Xeon(R) ... x 2": the first model name of /proc/cpuinfo and the processor count.
std::string cpu_info() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  std::string model;
  int processors = 0;
  while (std::getline(in, line)) {
    if (line.rfind("processor", 0) == 0) ++processors;
    if (model.empty() && line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 2);
    }
  }
  if (model.empty()) return "";
  return model + " x " + std::to_string(processors);
}

// Text inside a gnuplot '...' string, where a quote is written twice.
std::string gnuplot_text(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out;
}

bool write_plots(const sweep::SweepPlan& plan, const std::vector<sweep::ConfigurationSummary>& rows,
                 const std::filesystem::path& dir, std::string& error) {
  const std::string name = gnuplot_text(plan.name);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  std::string data = "# index label success low95 high95 wall_median wall_q1 wall_q3\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const sweep::ConfigurationSummary& r = rows[i];
    char numbers[256];
    std::snprintf(numbers, sizeof numbers, " %.6g %.6g %.6g %.6g %.6g %.6g", r.success_rate(),
                  r.success_95.low, r.success_95.high, r.wall_seconds.median, r.wall_seconds.q1,
                  r.wall_seconds.q3);
    data += std::to_string(i) + " " +
            sweep::gnuplot_data_string(r.scene_name + ": " + r.configuration) +
            (r.wall_seconds.count > 0 ? numbers : " 0 0 1 NaN NaN NaN") + "\n";
  }
  const std::string script =
      "set terminal pngcairo size 960,600\nset grid ytics\nset xtics rotate by -30 noenhanced\n"
      "set bmargin 9\nset xrange [-0.6:" +
      std::to_string(rows.size()) +
      "-0.4]\n"
      "set output 'success_rate.png'\nset title noenhanced '" +
      name +
      ": success rate per scene and configuration'\nset ylabel 'success rate (95 % Wilson "
      "interval)'\nset yrange [0:1.05]\nset style fill solid 0.5\nset boxwidth 0.6\n"
      "plot 'summary.dat' using 1:3:xtic(2) with boxes notitle, '' using 1:3:4:5 with "
      "yerrorbars lc rgb 'black' pt 0 notitle\n"
      "set output 'wall_time.png'\nset title noenhanced '" +
      name +
      ": wall time per run (median and interquartile range)'\nset ylabel 's'\n"
      "set autoscale y\nset logscale y\nplot 'summary.dat' using 1:6:7:8:xtic(2) with "
      "yerrorbars pt 7 notitle\n";
  if (!write_file_atomically((dir / "summary.dat").string(), data, error) ||
      !write_file_atomically((dir / "plots.gp").string(), script, error))
    return false;
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    std::printf("gnuplot not found: wrote %s/plots.gp and summary.dat, no PNG plots\n",
                dir.c_str());
    return true;
  }
  const std::string command =
      "cd " + shell_quoted(dir.string()) + " && gnuplot plots.gp 2>gnuplot.log";
  if (std::system(command.c_str()) != 0)
    std::printf("gnuplot failed; see %s/gnuplot.log\n", dir.c_str());
  return true;
}

}  // namespace

bool write_sweep_outputs(const sweep::SweepPlan& plan, const std::string& dir,
                         const SweepOutputOptions& options, sweep::SweepResults& results,
                         std::string& error) {
  const std::filesystem::path root(dir);
  results = sweep::collect_results(plan, dir);
  const std::vector<sweep::ConfigurationSummary> rows = sweep::summarize(results);
  if (!write_file_atomically((root / "sweep.csv").string(), sweep::sweep_csv(plan, results),
                             error) ||
      !write_file_atomically((root / "summary.csv").string(), sweep::summary_csv(rows), error) ||
      !write_file_atomically((root / "summary.md").string(), sweep::summary_markdown(rows), error))
    return false;
  sweep::OmplLogHeader header;
  header.host = host_name();
  header.start_time = iso_now();
  header.cpu_info = cpu_info();
  for (const sweep::RunRecord& r : results.records) header.total_seconds += r.status.wall_seconds;
  std::error_code ec;
  std::filesystem::create_directories(root / "ompl", ec);
  for (const sweep::OmplLog& log : sweep::ompl_benchmark_logs(plan, results, header)) {
    if (!write_file_atomically((root / "ompl" / log.file_name).string(), log.text, error))
      return false;
  }
  if (options.plots && !rows.empty()) return write_plots(plan, rows, root / "plots", error);
  return true;
}

void print_sweep_summary(const sweep::SweepPlan& plan, const sweep::SweepResults& results,
                         const std::string& dir) {
  std::printf("sweep %s: %zu of %zu runs finished", plan.name.c_str(), results.finished,
              results.records.size());
  if (results.unfinished > 0)
    std::printf("; %zu failed, crashed, killed or interrupted (run the sweep again to retry)",
                results.unfinished);
  if (results.pending > 0) std::printf("; %zu not run yet", results.pending);
  std::printf("\n");
  // What is missing, a few lines of it: enough to find the folders.
  constexpr std::size_t kListed = 10;
  std::size_t listed = 0;
  for (const sweep::RunRecord& r : results.records) {
    if (r.finished()) continue;
    if (listed++ == 0) std::printf("missing:\n");
    if (listed > kListed) continue;
    std::printf("  runs/%s  %s, %s, seed %s: %s%s%s\n", r.run->id.c_str(), r.run->scene.c_str(),
                r.run->configuration.c_str(),
                r.run->seed ? std::to_string(*r.run->seed).c_str() : "of the scene",
                std::string(sweep::kRunStates.name(r.status.state)).c_str(),
                r.status.detail.empty() ? "" : " — ", r.status.detail.c_str());
  }
  if (listed > kListed)
    std::printf("  ... and %zu more (sweep.csv lists them all)\n", listed - kListed);
  std::printf("\n%s\nresults in %s (sweep.csv, summary.md, ompl/*.log, plots/)\n",
              sweep::summary_markdown(sweep::summarize(results)).c_str(), dir.c_str());
}

}  // namespace softplan::sweep
