#pragma once
// Shared by the reliability and regression tests: running the built CLI (SOFTPLAN_CLI) in a
// shell, fresh output directories, and the "no hidden NaN" checks on the files a run writes.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/json_schema.hpp"

namespace softplan::reliability {

using test_support::CommandResult;
using test_support::run_cli;
using test_support::shell_quote;

inline std::string source_path(const std::string& relative) {
  return std::string(SOFTPLAN_SOURCE_DIR) + "/" + relative;
}

// An empty directory unique to this process and `name` (removed first if it exists).
inline std::filesystem::path fresh_out_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("softplan-reliability-" + std::to_string(getpid())) / name;
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir, ec);
  return dir;
}

inline nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
}

// JSON members allowed to be null: an absent instability, and the offending value of one (a
// NaN or inf reading is written as null on purpose); the dt: auto estimate of a run whose dt was
// given (and backward Euler's stable_dt, which is infinite); the solver figures of an explicit
// integrator. Anywhere else a null is a number that was not finite, i.e. a NaN that the writer
// hid.
inline bool null_allowed(const std::string& key) {
  static const std::set<std::string> allowed = {"instability", "unstable",  "value",
                                                "stable_dt",   "omega_max", "solver"};
  return allowed.count(key) != 0;
}

// Appends to `problems` every null outside the allowed members (JSON cannot hold NaN itself:
// nlohmann writes a non-finite double as null).
inline void find_hidden_nan(const nlohmann::json& j, const std::string& where,
                            std::vector<std::string>& problems) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.value().is_null() && !null_allowed(it.key())) {
        problems.push_back(where + "/" + it.key() + " is null");
      } else {
        find_hidden_nan(it.value(), where + "/" + it.key(), problems);
      }
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (j[i].is_null()) {
        problems.push_back(where + "/" + std::to_string(i) + " is null");
      } else {
        find_hidden_nan(j[i], where + "/" + std::to_string(i), problems);
      }
    }
  } else if (j.is_number_float() && !std::isfinite(j.get<double>())) {
    problems.push_back(where + " is not finite");
  }
}

// The columns every trajectory.csv starts with (src/run/run_outputs.hpp); they must always hold a
// finite number. Columns after them (the planner's) may be empty but never non-finite.
inline constexpr int kTrajectoryCoreColumns = 8;

// Checks a trajectory.csv: a header, at least one row, every cell a finite number.
inline void check_trajectory(const std::filesystem::path& file,
                             std::vector<std::string>& problems) {
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line) || line.rfind("time,", 0) != 0) {
    problems.push_back(file.string() + ": no header");
    return;
  }
  int row = 0;
  while (std::getline(in, line)) {
    ++row;
    std::stringstream cells(line);
    std::string cell;
    int column = 0;
    while (std::getline(cells, cell, ',')) {
      const std::string at = file.filename().string() + " row " + std::to_string(row) + " column " +
                             std::to_string(column + 1);
      if (cell.empty()) {
        if (column < kTrajectoryCoreColumns) problems.push_back(at + " is empty");
      } else {
        char* end = nullptr;
        const double value = std::strtod(cell.c_str(), &end);
        if (end == cell.c_str() || *end != '\0' || !std::isfinite(value)) {
          problems.push_back(at + " is `" + cell + "`, not a finite number");
        }
      }
      ++column;
    }
    if (column < kTrajectoryCoreColumns) {
      problems.push_back(file.filename().string() + " row " + std::to_string(row) + " has " +
                         std::to_string(column) + " cells");
    }
    if (problems.size() > 20) return;
  }
  if (row == 0) problems.push_back(file.string() + ": no rows");
}

// Every report.json, compare.json and trajectory.csv under `dir`: parseable, no hidden NaN.
// Returns how many files were checked.
inline int check_run_outputs(const std::filesystem::path& dir, std::vector<std::string>& problems) {
  int checked = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name == "report.json" || name == "compare.json") {
      ++checked;
      const nlohmann::json j = read_json(entry.path());
      if (j.is_discarded()) {
        problems.push_back(entry.path().string() + ": not valid JSON");
      } else {
        find_hidden_nan(j, entry.path().string(), problems);
      }
    } else if (name == "trajectory.csv") {
      ++checked;
      check_trajectory(entry.path(), problems);
    }
  }
  return checked;
}

// Whether `dir` holds a report.json or compare.json anywhere below it.
inline bool has_json_outputs(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name == "report.json" || name == "compare.json") return true;
  }
  return false;
}

}  // namespace softplan::reliability
