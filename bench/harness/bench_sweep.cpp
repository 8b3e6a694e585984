// The sweep section of `softplan bench` (bench_sweep.hpp).

#include "harness/bench_sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "harness/data_directory.hpp"
#include "sweep/shell_command.hpp"
#include "sweep/sweep_plan.hpp"
#include "sweep/sweep_results.hpp"

namespace softplan::bench {

using sweep::shell_quoted;
using sweep::this_executable;

namespace {

using Clock = std::chrono::steady_clock;

std::string scene(const char* name) { return data_directory() + "/scenes/" + name; }

std::filesystem::path write_spec(const std::filesystem::path& dir, const std::string& name,
                                 const std::string& body) {
  std::filesystem::create_directories(dir);
  std::filesystem::path path = dir / (name + ".yaml");
  std::ofstream(path) << "softplan_sweep: 1\nname: " << name << "\n" << body;
  return path;
}

// Wall seconds of `softplan sweep SPEC --out OUT -j JOBS`; negative when it failed.
double time_sweep(const std::filesystem::path& spec, const std::filesystem::path& out, int jobs,
                  bool fresh) {
  if (fresh) std::filesystem::remove_all(out);
  const std::string command = shell_quoted(this_executable()) + " sweep " +
                              shell_quoted(spec.string()) + " --out " + shell_quoted(out.string()) +
                              " -j " + std::to_string(jobs) + " -q --no-plots > /dev/null 2>&1";
  const Clock::time_point start = Clock::now();
  const int status = std::system(command.c_str());
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return status == 0 ? seconds : -1.0;
}

// The sum of the runs' own wall time (report.json's wall_seconds) in a finished sweep.
double runs_own_seconds(const std::filesystem::path& out) {
  Result<sweep::SweepPlan> plan = sweep::read_plan_json((out / sweep::kPlanFileName).string());
  if (!plan) return 0.0;
  const sweep::SweepResults results = sweep::collect_results(plan.value(), out.string());
  double total = 0.0;
  for (const sweep::RunRecord& r : results.records) total += r.number("wall_seconds").value_or(0.0);
  return total;
}

// -j 1 and -j 2 alternately, three times each; the best of each (the least disturbed) is compared.
void throughput(bool quick, const std::filesystem::path& dir,
                const std::function<void(BenchRow)>& add) {
  const int seeds = quick ? 4 : 16;
  const std::filesystem::path spec =
      write_spec(dir, "cpu_bound",
                 "scenes: [" + scene("plate_hole_fits.yaml") +
                     "]\nseeds: {from: 1, to: " + std::to_string(seeds) + "}\n");
  double best[3] = {1e300, 1e300, 1e300};
  for (int rep = 0; rep < (quick ? 1 : 3); ++rep) {
    for (const int jobs : {1, 2}) {
      const double s = time_sweep(spec, dir / ("cpu_j" + std::to_string(jobs)), jobs, true);
      if (s < 0) {
        add({"sweep", "native", "cpu-bound sweep", 0, 0, "", "sweep failed"});
        return;
      }
      best[jobs] = std::min(best[jobs], s);
    }
  }
  const std::string config = "plate_hole_fits x " + std::to_string(seeds) + " seeds";
  add({"sweep", "native", config + ", -j 1", 1, best[1], "s wall", "best of 3"});
  add({"sweep", "native", config + ", -j 2", 2, best[2], "s wall", "best of 3"});
  add({"sweep", "native", "throughput -j 2 / -j 1", 2, best[1] / best[2], "x",
       "target >= 1.8 on 2 cores"});
}

void overhead_and_resume(bool quick, const std::filesystem::path& dir,
                         const std::function<void(BenchRow)>& add) {
  const int runs = quick ? 100 : 1000;
  // One step of a small free body: the run itself is about 2 ms, the rest is the sweep's.
  const std::filesystem::path spec =
      write_spec(dir, "trivial",
                 "scenes: [" + scene("drop_low_pressure.yaml") +
                     "]\noverrides:\n  simulation.max_time: [0.002]\nseeds: {from: 1, to: " +
                     std::to_string(runs) + "}\n");
  const std::filesystem::path out = dir / "trivial";
  const double total = time_sweep(spec, out, 1, true);
  if (total < 0) {
    add({"sweep", "native", "trivial runs", 0, 0, "", "sweep failed"});
    return;
  }
  const double own = runs_own_seconds(out);
  const double n = runs;
  const std::string config = std::to_string(runs) + " trivial runs, -j 1";
  add({"sweep", "native", config + ", per run", n, 1e3 * total / n, "ms wall",
       "fork, scene load, run, files, aggregation"});
  add({"sweep", "native", config + ", overhead per run", n, 1e3 * (total - own) / n, "ms wall",
       "target <= 20 ms: all but the runs' own wall time"});
  const double resume = time_sweep(spec, out, 1, false);
  add({"sweep", "native", config + ", resume when finished", n, resume, "s wall",
       resume < 0 ? "sweep failed" : "target <= 1 s: plans, skips every run, aggregates"});
}

}  // namespace

void bench_sweep(bool quick, const std::string& out_dir, const std::function<void(BenchRow)>& add) {
  std::printf("sweep: softplan sweep -j 1 / -j 2, trivial runs, resume\n");
  const std::filesystem::path dir = std::filesystem::path(out_dir) / "sweep";
  throughput(quick, dir, add);
  overhead_and_resume(quick, dir, add);
}

}  // namespace softplan::bench
