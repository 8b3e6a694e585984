// OMPL benchmark logs of a sweep (ompl_log.hpp). The layout follows what
// ompl::tools::Benchmark::saveResultsToStream writes and ompl_benchmark_statistics parses: the
// experiment name and host are the last word of their lines, a run's values end with "; ".

#include "sweep/ompl_log.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "run/report_names.hpp"
#include "softplan/base/version.hpp"
#include "softplan/run/run_result.hpp"

namespace softplan::sweep {
namespace {

// A word for a line whose last word the parser takes (experiment names, hosts).
std::string one_word(std::string text) {
  for (char& c : text)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  return text.empty() ? std::string("unnamed") : text;
}

// A file name from a scene's name, which may hold anything ("../../x" must not leave ompl/).
std::string file_stem(std::string text) {
  for (char& c : text)
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_' && c != '-') c = '_';
  return text;
}

// A value for a "; "-separated run line: no separator, no line break.
std::string cell(std::string text) {
  for (char& c : text)
    if (c == ';' || c == '\n' || c == '\r') c = ' ';
  return text;
}

struct Property {
  const char* name;  // "time REAL": the parser takes the last word as the SQL type
  const char* report_key;
};

// time, solved and outcome are computed; the rest are report fields, in this order.
constexpr std::array<Property, 13> kReportProperties{{
    {"seed INTEGER", "seed"},
    {"simulated_time REAL", "simulated_seconds"},
    {"replans INTEGER", "replans"},
    {"path_length REAL", "path_length"},
    {"distance_to_goal REAL", "distance_to_goal"},
    {"max_spring_strain REAL", "max_spring_strain"},
    {"min_volume_ratio REAL", "min_volume_ratio"},
    {"max_penetration REAL", "max_penetration"},
    {"steps INTEGER", "steps"},
    {"milestones INTEGER", "roadmap.milestones"},
    {"roadmap_edges INTEGER", "roadmap.edges"},
    {"plan_time REAL", "roadmap.plan_seconds"},
    {"recoveries INTEGER", "recoveries"},
}};

int outcome_index(const RunRecord& r) {
  const std::vector<std::string> names = ompl_outcome_names();
  std::string name(kRunStates.name(r.status.state));
  if (r.finished())
    if (const ReportValue* outcome = r.field("outcome")) name = outcome->text;
  const auto it = std::find(names.begin(), names.end(), name);
  return static_cast<int>(it - names.begin());
}

std::string run_line(const RunRecord& r) {
  std::ostringstream line;
  char number[32];
  const double time =
      r.finished() && r.number("wall_seconds") ? *r.number("wall_seconds") : r.status.wall_seconds;
  std::snprintf(number, sizeof number, "%.9g", time);
  line << number << "; " << (r.success() ? 1 : 0) << "; " << outcome_index(r) << "; ";
  for (const Property& p : kReportProperties) {
    const ReportValue* value = r.field(p.report_key);
    if (value != nullptr && value->number && std::isfinite(*value->number))
      line << cell(value->text);
    line << "; ";
  }
  return line.str();
}

void write_planner(std::ostringstream& out, const std::string& configuration,
                   const std::vector<const RunRecord*>& runs) {
  out << configuration << "\n";
  std::vector<std::string> common;
  for (const auto& [key, value] : runs.front()->run->axis_values)
    common.push_back(one_word(key) + " = " + cell(value));
  std::sort(common.begin(), common.end());
  out << common.size() << " common properties\n";
  for (const std::string& c : common) out << c << "\n";
  out << kReportProperties.size() + 3 << " properties for each run\n";
  out << "time REAL\nsolved BOOLEAN\noutcome ENUM\n";
  for (const Property& p : kReportProperties) out << p.name << "\n";
  out << runs.size() << " runs\n";
  for (const RunRecord* r : runs) out << run_line(*r) << "\n";
  out << ".\n";
}

std::string experiment_text(
    const SweepPlan& plan, const std::string& experiment, const std::string& scene,
    const std::vector<std::pair<std::string, std::vector<const RunRecord*>>>& planners,
    const OmplLogHeader& header) {
  std::ostringstream out;
  std::size_t most_runs = 0;
  for (const auto& [name, runs] : planners) most_runs = std::max(most_runs, runs.size());
  unsigned first_seed = 0;
  if (const std::optional<double> seed = planners.front().second.front()->number("seed"))
    first_seed = static_cast<unsigned>(*seed);
  out << "softplan version " << softplan_version() << "\n";
  out << "Experiment " << experiment << "\n";
  out << "Running on " << one_word(header.host) << "\n";
  out << "Starting at " << header.start_time << "\n";
  out << "<<<|\nsoftplan sweep " << plan.name << ": scene " << scene << ", " << planners.size()
      << " configurations\n|>>>\n";
  if (!header.cpu_info.empty()) out << "<<<|\n" << header.cpu_info << "\n|>>>\n";
  out << first_seed << " is the random seed\n";
  out << plan.limits.max_wall_seconds.value_or(0.0) << " seconds per run\n";
  out << "0 MB per run\n";
  out << most_runs << " runs per planner\n";
  out << header.total_seconds << " seconds spent to collect the data\n";
  out << "1 enum type\noutcome";
  for (const std::string& name : ompl_outcome_names()) out << "|" << name;
  out << "\n" << planners.size() << " planners\n";
  for (const auto& [name, runs] : planners) write_planner(out, name, runs);
  return out.str();
}

}  // namespace

std::vector<std::string> ompl_outcome_names() {
  std::vector<std::string> names;
  for (const auto& e : run::kRunOutcomes.entries()) names.emplace_back(e.name);
  for (const auto& e : kRunStates.entries())
    if (e.value != RunState::kPending && e.value != RunState::kFinished &&
        std::find(names.begin(), names.end(), e.name) == names.end())
      names.emplace_back(e.name);
  return names;
}

std::vector<OmplLog> ompl_benchmark_logs(const SweepPlan& plan, const SweepResults& results,
                                         const OmplLogHeader& header) {
  // scene -> configuration -> started runs, all in plan order.
  std::vector<
      std::pair<std::string, std::vector<std::pair<std::string, std::vector<const RunRecord*>>>>>
      scenes;
  for (const RunRecord& r : results.records) {
    if (r.status.state == RunState::kPending) continue;
    auto scene = std::find_if(scenes.begin(), scenes.end(),
                              [&](const auto& s) { return s.first == r.run->scene; });
    if (scene == scenes.end()) scene = scenes.insert(scenes.end(), {r.run->scene, {}});
    auto& planners = scene->second;
    auto planner = std::find_if(planners.begin(), planners.end(),
                                [&](const auto& p) { return p.first == r.run->configuration; });
    if (planner == planners.end())
      planner = planners.insert(planners.end(), {r.run->configuration, {}});
    planner->second.push_back(&r);
  }
  std::vector<OmplLog> logs;
  std::set<std::string> names;
  for (const auto& [scene, planners] : scenes) {
    const std::string experiment = one_word(planners.front().second.front()->run->scene_name);
    std::string file = file_stem(experiment);
    for (int k = 2; !names.insert(file).second; ++k) file = experiment + "-" + std::to_string(k);
    logs.push_back(
        {experiment, file + ".log", experiment_text(plan, experiment, scene, planners, header)});
  }
  return logs;
}

}  // namespace softplan::sweep
