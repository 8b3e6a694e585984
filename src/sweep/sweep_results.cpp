// Reading a sweep's folder back and the tables made from it (sweep_results.hpp).

#include "sweep/sweep_results.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "base/number_text.hpp"
#include "run/report_names.hpp"
#include "softplan/run/run_result.hpp"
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

// A number the tables could not hold (nlohmann reads 1e999 as inf): anywhere in the report.
bool all_finite(const json& value) {
  if (value.is_number_float()) return std::isfinite(value.get<double>());
  if (value.is_structured()) {
    for (const json& item : value)
      if (!all_finite(item)) return false;
  }
  return true;
}

// What every report.json holds (report_json.cpp); "" when `report` has it.
std::string check_report(const json& report) {
  if (!report.is_object()) return "is not a JSON object";
  const auto integer = [&](const char* key) {
    return report.contains(key) && report[key].is_number_integer();
  };
  const auto number_or_null = [&](const char* key) {
    return report.contains(key) && (report[key].is_number() || report[key].is_null());
  };
  if (!integer("schema_version") || !integer("exit_code") || !integer("steps"))
    return "lacks schema_version, exit_code or steps";
  if (!report.contains("outcome") || !report["outcome"].is_string() ||
      !run::kRunOutcomes.parse(report["outcome"].get<std::string>()))
    return "has no known outcome";
  if (!report.contains("success") || !report["success"].is_boolean()) return "has no success flag";
  if (!number_or_null("wall_seconds") || !number_or_null("simulated_seconds"))
    return "lacks wall_seconds or simulated_seconds";
  if (!all_finite(report)) return "holds a number that is not finite";
  return "";
}

std::string report_path(const std::string& folder) {
  return (std::filesystem::path(folder) / kReportName).string();
}

RunRecord read_record(const PlannedRun& run, const std::string& dir) {
  RunRecord record;
  record.run = &run;
  const std::string folder = run_folder(dir, run);
  record.status = read_run_status(folder);
  if (record.status.state != RunState::kFinished) return record;
  std::string problem;
  const json report = detail::read_json_file(report_path(folder), &problem);
  if (problem.empty()) problem = check_report(report);
  if (!problem.empty()) {
    // Finished, yet the report is gone, torn or not a report: the run must be made again (the
    // runner does, on the next invocation: report_problem).
    record.status.state = RunState::kFailed;
    record.status.detail = std::string(kReportName) + " " + problem;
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

std::string report_problem(const std::string& folder) {
  std::string problem;
  const json report = detail::read_json_file(report_path(folder), &problem);
  return problem.empty() ? check_report(report) : problem;
}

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

std::string markdown_cell(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (c == '\\' || c == '|') {
      out += '\\';  // GitHub's tables: \| is a pipe in a cell, \\ a backslash before one
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += ' ';  // a line break would end the row; other controls have no place in a table
    } else {
      out += c;
    }
  }
  return out;
}

std::string gnuplot_data_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') {
      out += '\'';
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += ' ';
    } else {
      out += c;
    }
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
    out += "| " + markdown_cell(r.scene_name) + " | " + markdown_cell(r.configuration) + " | " +
           runs + " | " + success + " | " + quartile_text(r.wall_seconds, 2) + " | " +
           quartile_text(r.simulated_seconds, 2) + " | " + quartile_text(r.replans, 1) + " | " +
           quartile_text(r.max_spring_strain, 3) + " |\n";
  }
  return out;
}

}  // namespace softplan::sweep
