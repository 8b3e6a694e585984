// Reading a sweep's folder back and the tables made from it (sweep_results.hpp).

#include "softplan/sweep/sweep_results.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "softplan/base/number_text.hpp"
#include "sweep/json_file.hpp"

namespace softplan::sweep {
namespace {

using nlohmann::json;

std::string number_text(double value) { return round_trip_text(value); }

ReportValue scalar_value(const json& value) {
  if (value.is_boolean()) return {value.get<bool>() ? "true" : "false", value.get<bool>() ? 1 : 0};
  if (value.is_number_integer()) {
    const auto n = value.get<std::int64_t>();
    return {std::to_string(n), static_cast<double>(n)};
  }
  if (value.is_number_unsigned()) {
    const auto n = value.get<std::uint64_t>();
    return {std::to_string(n), static_cast<double>(n)};
  }
  if (value.is_number()) {
    const double d = value.get<double>();
    return {number_text(d), d};
  }
  if (value.is_string()) return {value.get<std::string>(), std::nullopt};
  return {"", std::nullopt};  // null
}

// The report's `scene` is the path as the run's process opened it (it differs between a local
// pool and a cluster's tasks) and its `scene_name` repeats the plan's: the CSV's own `scene` and
// `scene_name` columns say both.
bool kept_report_key(const std::string& key) { return key != "scene" && key != "scene_name"; }

void flatten(const json& object, const std::string& prefix,
             std::vector<std::pair<std::string, ReportValue>>& out) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_array()) continue;
    if (it->is_object()) {
      if (prefix.empty()) flatten(*it, key, out);  // one level: roadmap.milestones
      continue;
    }
    if (kept_report_key(key)) out.emplace_back(key, scalar_value(*it));
  }
}

RunRecord read_record(const PlannedRun& run, const std::string& dir) {
  RunRecord record;
  record.run = &run;
  const std::string folder = run_folder(dir, run);
  record.status = read_run_status(folder);
  if (record.status.state != RunState::kFinished) return record;
  const json report =
      detail::read_json_file((std::filesystem::path(folder) / "report.json").string());
  if (!report.is_object()) {
    // Finished, yet the report is gone or torn: the run must be made again.
    record.status.state = RunState::kFailed;
    record.status.detail = "report.json is missing or unreadable";
    return record;
  }
  record.has_report = true;
  flatten(report, "", record.fields);
  return record;
}

std::string quartile_cells(const Quartiles& q) {
  if (q.count == 0) return ",,";
  return number_text(q.median) + "," + number_text(q.q1) + "," + number_text(q.q3);
}

std::string quartile_text(const Quartiles& q, int decimals) {
  if (q.count == 0) return "-";
  char text[96];
  std::snprintf(text, sizeof text, "%.*f [%.*f, %.*f]", decimals, q.median, decimals, q.q1,
                decimals, q.q3);
  return text;
}

}  // namespace

std::string run_folder(const std::string& dir, const PlannedRun& run) {
  return (std::filesystem::path(dir) / kRunsDirName / run.id).string();
}

const ReportValue* RunRecord::field(std::string_view key) const {
  for (const auto& [name, value] : fields)
    if (name == key) return &value;
  return nullptr;
}

std::optional<double> RunRecord::number(std::string_view key) const {
  const ReportValue* value = field(key);
  return value != nullptr ? value->number : std::nullopt;
}

bool RunRecord::success() const {
  const std::optional<double> ok = number("success");
  return finished() && ok && *ok != 0.0;
}

SweepResults collect_results(const SweepPlan& plan, const std::string& dir) {
  SweepResults results;
  for (const PlannedRun& run : plan.runs) {
    results.records.push_back(read_record(run, dir));
    const RunState state = results.records.back().status.state;
    if (state == RunState::kFinished) {
      ++results.finished;
    } else if (state == RunState::kPending) {
      ++results.pending;
    } else {
      ++results.unfinished;
    }
  }
  return results;
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string sweep_csv(const SweepPlan& plan, const SweepResults& results) {
  // The report's columns: every key any report has, in the order they first appear.
  std::vector<std::string> report_columns;
  for (const RunRecord& r : results.records)
    for (const auto& [key, value] : r.fields)
      if (std::find(report_columns.begin(), report_columns.end(), key) == report_columns.end())
        report_columns.push_back(key);
  std::string out = "run_id,index,scene,scene_name,configuration";
  for (const std::string& axis : plan.axis_keys) out += "," + csv_field("axis." + axis);
  out += ",sweep_seed,run_state,run_attempts,run_exit_code,run_wall_seconds";
  for (const std::string& column : report_columns) out += "," + csv_field(column);
  out += "\n";
  for (const RunRecord& r : results.records) {
    const PlannedRun& run = *r.run;
    out += run.id + "," + std::to_string(run.index) + "," + csv_field(run.scene) + "," +
           csv_field(run.scene_name) + "," + csv_field(run.configuration);
    for (const auto& [key, value] : run.axis_values) out += "," + csv_field(value);
    out += "," + (run.seed ? std::to_string(*run.seed) : std::string());
    out += "," + std::string(kRunStates.name(r.status.state)) + "," +
           std::to_string(r.status.attempts) + "," +
           (r.status.state == RunState::kPending ? std::string()
                                                 : std::to_string(r.status.exit_code)) +
           "," + (r.status.attempts > 0 ? number_text(r.status.wall_seconds) : std::string());
    for (const std::string& column : report_columns) {
      const ReportValue* value = r.field(column);
      out += "," + (value != nullptr ? csv_field(value->text) : std::string());
    }
    out += "\n";
  }
  return out;
}

std::vector<ConfigurationSummary> summarize(const SweepResults& results) {
  std::vector<ConfigurationSummary> rows;
  std::map<std::pair<std::string, std::string>, std::size_t> row_of;
  struct Samples {
    std::vector<double> wall, simulated, replans, strain;
  };
  std::vector<Samples> samples;
  for (const RunRecord& r : results.records) {
    auto [it, added] =
        row_of.emplace(std::make_pair(r.run->scene, r.run->configuration), rows.size());
    if (added) {
      ConfigurationSummary row;
      row.scene_name = r.run->scene_name;
      row.configuration = r.run->configuration;
      rows.push_back(std::move(row));
      samples.emplace_back();
    }
    ConfigurationSummary& row = rows[it->second];
    Samples& s = samples[it->second];
    ++row.planned;
    if (!r.finished()) continue;
    ++row.finished;
    row.successes += r.success() ? 1 : 0;
    auto add = [&r](const char* key, std::vector<double>& to) {
      if (const std::optional<double> v = r.number(key); v && std::isfinite(*v)) to.push_back(*v);
    };
    add("wall_seconds", s.wall);
    add("simulated_seconds", s.simulated);
    add("replans", s.replans);
    add("max_spring_strain", s.strain);
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].success_95 = wilson_interval(rows[i].successes, rows[i].finished);
    rows[i].wall_seconds = quartiles(samples[i].wall);
    rows[i].simulated_seconds = quartiles(samples[i].simulated);
    rows[i].replans = quartiles(samples[i].replans);
    rows[i].max_spring_strain = quartiles(samples[i].strain);
  }
  return rows;
}

std::string summary_csv(const std::vector<ConfigurationSummary>& rows) {
  std::string out =
      "scene,configuration,planned,finished,successes,success_rate,success_low_95,"
      "success_high_95,wall_seconds_median,wall_seconds_q1,wall_seconds_q3,"
      "simulated_seconds_median,simulated_seconds_q1,simulated_seconds_q3,replans_median,"
      "replans_q1,replans_q3,max_spring_strain_median,max_spring_strain_q1,"
      "max_spring_strain_q3\n";
  for (const ConfigurationSummary& r : rows) {
    out += csv_field(r.scene_name) + "," + csv_field(r.configuration) + "," +
           std::to_string(r.planned) + "," + std::to_string(r.finished) + "," +
           std::to_string(r.successes) + "," +
           (r.finished > 0 ? number_text(r.success_rate()) : std::string()) + "," +
           number_text(r.success_95.low) + "," + number_text(r.success_95.high) + "," +
           quartile_cells(r.wall_seconds) + "," + quartile_cells(r.simulated_seconds) + "," +
           quartile_cells(r.replans) + "," + quartile_cells(r.max_spring_strain) + "\n";
  }
  return out;
}

std::string summary_markdown(const std::vector<ConfigurationSummary>& rows) {
  std::string out =
      "| scene | configuration | runs | success (95 % Wilson) | wall s, median [IQR] | "
      "simulated s | replans | max strain |\n|---|---|---|---|---|---|---|---|\n";
  for (const ConfigurationSummary& r : rows) {
    char success[96];
    std::snprintf(success, sizeof success, "%d/%d = %.0f %% [%.0f, %.0f]", r.successes, r.finished,
                  100.0 * r.success_rate(), 100.0 * r.success_95.low, 100.0 * r.success_95.high);
    std::string runs = std::to_string(r.finished);
    if (r.finished != r.planned) runs += " of " + std::to_string(r.planned);
    out += "| " + r.scene_name + " | " + r.configuration + " | " + runs + " | " + success + " | " +
           quartile_text(r.wall_seconds, 2) + " | " + quartile_text(r.simulated_seconds, 2) +
           " | " + quartile_text(r.replans, 1) + " | " + quartile_text(r.max_spring_strain, 3) +
           " |\n";
  }
  return out;
}

}  // namespace softplan::sweep
