// Run-level bad input through the CLI: every case of tests/reliability/run_cases.txt and of the
// hostile corpus tests/reliability/hostile_cases.txt (exit code, message fragment, checks on the
// files written), no hidden NaN in any output, and the exit-code table that `softplan --help`
// and the README print agreeing with softplan/base/exit_codes.hpp.
//
// Each case runs under a wall-clock limit (a hang fails it: exit 124 from timeout(1)) and, on
// the release build, a 4 GiB address-space cap (unbounded memory fails it: the process dies or
// exits 1 with bad_alloc, never the expected code); a crash (a signal) never matches an exit code.
// The sanitizer build skips the cap (ASan reserves terabytes of address space).

#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "reliability/cli_runner.hpp"

namespace softplan::reliability {
namespace {

#ifndef SOFTPLAN_CASE_MEMORY_KB
#define SOFTPLAN_CASE_MEMORY_KB 4194304
#endif
constexpr int kCaseTimeoutSeconds = 120;

struct RunCase {
  std::string manifest;   // file name under tests/reliability/
  std::string arguments;  // after `softplan`, with {cases} {bad} {scenes} {out} unexpanded; or
                          // after `sh:`, a whole shell command with {softplan} for the CLI
  int exit_code = -1;     // -1: a malformed manifest line, which fails its test
  std::string fragment;
  std::vector<std::string> checks;
  int manifest_line = 0;
};

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t from = 0;
  for (;;) {
    const std::size_t bar = line.find(" | ", from);
    fields.push_back(trim(line.substr(from, bar == std::string::npos ? bar : bar - from)));
    if (bar == std::string::npos) return fields;
    from = bar + 3;
  }
}

std::string replace_all(std::string text, const std::string& from, const std::string& to);

void read_manifest(const std::string& name, std::vector<RunCase>& cases) {
  std::ifstream in(source_path("tests/reliability/" + name));
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    RunCase c;
    c.manifest = name;
    c.manifest_line = number;
    const std::vector<std::string> fields = split_fields(line);
    if (fields.size() == 3 || fields.size() == 4) {
      c.arguments = fields[0];
      const std::string& code = fields[1];
      if (!code.empty() && code.size() <= 3 &&
          code.find_first_not_of("0123456789") == std::string::npos) {
        c.exit_code = std::stoi(code);
      }
      c.fragment = fields[2];
      if (fields.size() == 4) {
        std::stringstream words(fields[3]);
        std::string word;
        while (words >> word) c.checks.push_back(word);
      }
    }
    if (c.exit_code < 0) c.arguments = "malformed manifest line " + std::to_string(number);
    cases.push_back(c);
  }
}

// The hostile corpus, one manifest per class of input (docs/reliability.md, "The hostile corpus").
constexpr std::array<const char*, 4> kHostileManifests{
    "hostile_cases.txt", "hostile_meshes.txt", "hostile_folders.txt", "hostile_results.txt"};

std::vector<RunCase> read_run_cases() {
  std::vector<RunCase> cases;
  read_manifest("run_cases.txt", cases);
  for (const char* name : kHostileManifests) read_manifest(name, cases);
  return cases;
}

// The case's command under its time limit and memory cap, output captured.
CommandResult run_case(const std::string& expanded) {
  const bool shell = expanded.rfind("sh:", 0) == 0;
  const std::string command =
      shell ? replace_all(expanded.substr(3), "{softplan}", shell_quote(SOFTPLAN_CLI))
            : shell_quote(SOFTPLAN_CLI) + " " + expanded;
  std::string limits;
  if (SOFTPLAN_CASE_MEMORY_KB > 0)
    limits = "ulimit -v " + std::to_string(SOFTPLAN_CASE_MEMORY_KB) + "; ";
  const std::string script = limits + command;
  const std::string wrapped = "timeout -k 5 " + std::to_string(kCaseTimeoutSeconds) + " sh -c " +
                              shell_quote(script) + " 2>&1";
  CommandResult result;
  FILE* pipe = popen(wrapped.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  if (status != -1 && WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  return result;
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

std::string expand(const std::string& arguments, const std::filesystem::path& out) {
  std::string s =
      replace_all(arguments, "{cases}", shell_quote(source_path("tests/reliability/cases")));
  s = replace_all(s, "{bad}", shell_quote(source_path("tests/scene/bad")));
  s = replace_all(s, "{scenes}", shell_quote(source_path("scenes")));
  return replace_all(s, "{out}", shell_quote(out.string()));
}

// "a.b.0.c" into the JSON (a number indexes an array); nullptr when a member is missing.
const nlohmann::json* lookup(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* at = &j;
  std::stringstream keys(dotted);
  std::string key;
  while (std::getline(keys, key, '.')) {
    if (at->is_array() && !key.empty() &&
        key.find_first_not_of("0123456789") == std::string::npos) {
      const std::size_t index = std::stoul(key);
      if (index >= at->size()) return nullptr;
      at = &(*at)[index];
    } else if (at->is_object() && at->contains(key)) {
      at = &(*at)[key];
    } else {
      return nullptr;
    }
  }
  return at;
}

std::string as_text(const nlohmann::json& j) {
  return j.is_string() ? j.get<std::string>() : j.dump();
}

// Applies one CHECK of the manifest; returns "" when it holds, otherwise what is wrong.
std::string apply_check(const std::string& check, const std::filesystem::path& out) {
  if (check[0] == '!') {
    return std::filesystem::exists(out / check.substr(1)) ? check.substr(1) + " exists" : "";
  }
  if (check[0] == '?') {
    return std::filesystem::exists(out / check.substr(1)) ? "" : check.substr(1) + " is missing";
  }
  std::string file = "report.json";
  std::string expression = check;
  if (const auto colon = check.find(':'); colon != std::string::npos) {
    file = check.substr(0, colon);
    expression = check.substr(colon + 1);
  }
  const auto equals = expression.find('=');
  if (equals == std::string::npos) return "malformed check `" + check + "`";
  const std::string key = expression.substr(0, equals);
  const std::string expected = expression.substr(equals + 1);
  if (!std::filesystem::exists(out / file)) return file + " was not written";
  const nlohmann::json j = read_json(out / file);
  if (j.is_discarded()) return file + " is not valid JSON";
  const nlohmann::json* value = lookup(j, key);
  if (expected == "null") {
    return value != nullptr && value->is_null() ? ""
                                                : file + ": " + key + " is missing or not null";
  }
  if (value == nullptr || value->is_null()) return file + ": " + key + " is missing or null";
  if (expected != "*" && as_text(*value) != expected) {
    return file + ": " + key + " is " + as_text(*value) + ", expected " + expected;
  }
  return "";
}

// Every report with status "unstable" under `out` names where it happened.
void check_unstable_reports_are_located(const std::filesystem::path& out) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(out, ec)) {
    if (entry.path().filename() != "report.json") continue;
    const nlohmann::json j = read_json(entry.path());
    if (j.is_discarded() || !j.contains("status") || j["status"] != "unstable") continue;
    ASSERT_TRUE(j.contains("instability") && j["instability"].is_object()) << entry.path();
    const nlohmann::json& u = j["instability"];
    EXPECT_TRUE(u.contains("step") && u["step"].is_number_integer() && u["step"] >= 1) << u;
    EXPECT_TRUE(u.contains("node") && u["node"].is_number_integer()) << u;
    EXPECT_TRUE(u.contains("quantity") && u["quantity"].is_string() && u["quantity"] != "") << u;
    EXPECT_TRUE(u.contains("message") && u["message"].is_string() && u["message"] != "") << u;
  }
}

// gtest prints the case as its command line rather than as bytes.
void PrintTo(const RunCase& c, std::ostream* os) { *os << c.arguments; }

class RunCases : public ::testing::TestWithParam<RunCase> {};

TEST_P(RunCases, ExitCodeMessageAndOutputs) {
  const RunCase& c = GetParam();
  ASSERT_GE(c.exit_code, 0) << c.arguments;
  // The manifest in the name: cases of two manifests on the same line run side by side.
  const std::filesystem::path out = fresh_out_dir(
      "case-" + c.manifest.substr(0, c.manifest.find('.')) + std::to_string(c.manifest_line));
  const std::string arguments = expand(c.arguments, out);
  const CommandResult r = run_case(arguments);
  EXPECT_NE(r.exit_code, 124) << "hung (killed after " << kCaseTimeoutSeconds
                              << " s): " << arguments;
  EXPECT_EQ(r.exit_code, c.exit_code)
      << c.manifest << ":" << c.manifest_line << ": softplan " << arguments << "\n"
      << r.output;
  EXPECT_NE(r.output.find(c.fragment), std::string::npos)
      << "expected fragment: " << c.fragment << "\ngot:\n"
      << r.output;
  for (const std::string& check : c.checks) {
    EXPECT_EQ(apply_check(check, out), "") << "check " << check << " of line " << c.manifest_line;
  }
  std::vector<std::string> problems;
  check_run_outputs(out, problems);
  EXPECT_TRUE(problems.empty()) << ::testing::PrintToString(problems);
  if (has_json_outputs(out)) {
    EXPECT_EQ(test_support::json_schema_errors(out.string()), "");
  }
  check_unstable_reports_are_located(out);
  std::error_code ec;
  std::filesystem::remove_all(out, ec);
}

INSTANTIATE_TEST_SUITE_P(Manifest, RunCases, ::testing::ValuesIn(read_run_cases()),
                         [](const ::testing::TestParamInfo<RunCase>& param_info) {
                           // The manifest's stem keeps names unique across manifests.
                           const std::string& manifest = param_info.param.manifest;
                           std::string name = manifest == "run_cases.txt"
                                                  ? std::string("line")
                                                  : manifest.substr(0, manifest.find('.'));
                           name += std::to_string(param_info.param.manifest_line) + "_";
                           const std::string& a = param_info.param.arguments;
                           for (std::size_t i = 0; i < a.size() && i < 40; ++i) {
                             const char ch = a[i];
                             if (std::isalnum(static_cast<unsigned char>(ch)) != 0) name += ch;
                           }
                           return name;
                         });

// The manifest covers every failure exit code of a run (not only the easy ones).
TEST(RunCasesManifest, CoversEveryExitCodeOfARun) {
  std::set<int> codes;
  for (const RunCase& c : read_run_cases()) codes.insert(c.exit_code);
  // 130 and 143 (a signal) cannot be sent from a manifest line: run_cli_test.cpp checks them.
  for (const int code : {0, 1, 2, 3, 4, 5, 6, 7, 8}) {
    EXPECT_EQ(codes.count(code), 1u) << "no case exits " << code;
  }
}

// The output checks themselves find what they look for (a checker that cannot fail proves
// nothing about the runs above).
TEST(OutputChecks, FindHiddenNanInReportsAndTrajectories) {
  const std::filesystem::path dir = fresh_out_dir("scanner");
  {
    std::ofstream(dir / "report.json") << R"({"status": "ok", "instability": null,
        "final_centroid": [0.0, null, 1.0], "final_volume_ratio": null})";
    std::ofstream(dir / "trajectory.csv")
        << "time,cx,cy,cz,v,s,c,k,extra\n0,0,0,0,1,0,0,0,\n0.1,0,nan,0,1,0,0,0,\n"
           "0.2,0,0,0,,0,0,0,1\n0.3,0,0,0,1,0,0,-inf,1\n";
  }
  std::vector<std::string> problems;
  EXPECT_EQ(check_run_outputs(dir, problems), 2);
  // centroid[1], final_volume_ratio, the nan, the empty core cell, the -inf; not the allowed
  // null instability nor the empty extra column.
  EXPECT_EQ(problems.size(), 5u) << ::testing::PrintToString(problems);

  std::ofstream(dir / "report.json") << R"({"status": "ok", "instability": null, "v": [1, 2]})";
  std::ofstream(dir / "trajectory.csv") << "time,cx,cy,cz,v,s,c,k\n0,0,0,0,1,0,0,0\n";
  problems.clear();
  EXPECT_EQ(check_run_outputs(dir, problems), 2);
  EXPECT_TRUE(problems.empty()) << ::testing::PrintToString(problems);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

// The schema check fails on a report that breaks its schema (an extra key, a wrong type, a
// planning key in a free run's report), and names the key.
TEST(OutputChecks, SchemaRejectsWhatTheSchemaDoesNotDescribe) {
  const std::filesystem::path dir = fresh_out_dir("schema");
  std::ofstream(dir / "report.json") << R"({"schema_version": 1, "max_strain": 0.1})";
  const std::string errors = test_support::json_schema_errors(dir.string());
  EXPECT_NE(errors.find("'max_strain' was unexpected"), std::string::npos) << errors;
  EXPECT_NE(errors.find("'softplan_version' is a required property"), std::string::npos) << errors;
  std::ofstream(dir / "compare.json") << R"({"schema_version": 1, "backends": []})";
  EXPECT_NE(test_support::json_schema_errors((dir / "compare.json").string()).find("backends"),
            std::string::npos);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

// code -> meaning, from `  N  meaning` lines (--help: indented, a single digit, two spaces) or
// `| N | meaning |` rows (README). (No std::regex: GCC 12 warns inside it under ASan.)
std::map<int, std::string> help_exit_codes(const std::string& text) {
  std::map<int, std::string> table;
  std::stringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const auto digit = line.find_first_not_of(' ');
    if (digit == 0 || digit == std::string::npos) continue;
    const auto end = line.find_first_not_of("0123456789", digit);
    if (end == digit || end == std::string::npos || end - digit > 3) continue;
    if (line.compare(end, 2, "  ") != 0) continue;
    table[std::stoi(line.substr(digit, end - digit))] = trim(line.substr(end + 2));
  }
  return table;
}

std::map<int, std::string> readme_exit_codes(const std::string& text) {
  std::map<int, std::string> table;
  std::stringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("| ", 0) != 0) continue;
    const auto bar = line.find('|', 2);
    if (bar == std::string::npos || line.back() != '|') continue;
    const std::string code = trim(line.substr(1, bar - 1));
    if (code.empty() || code.size() > 3 ||
        code.find_first_not_of("0123456789") != std::string::npos)
      continue;
    table[std::stoi(code)] = trim(line.substr(bar + 1, line.size() - bar - 2));
  }
  return table;
}

// The values of `kName = N,` enumerators.
std::set<int> enumerator_values(const std::string& text) {
  std::set<int> values;
  std::stringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const std::string t = trim(line);
    const auto equals = t.find(" = ");
    if (t.empty() || t[0] != 'k' || equals == std::string::npos) continue;
    const auto comma = t.find(',', equals);
    if (comma == std::string::npos) continue;
    const std::string number = t.substr(equals + 3, comma - equals - 3);
    if (!number.empty() && number.find_first_not_of("0123456789") == std::string::npos) {
      values.insert(std::stoi(number));
    }
  }
  return values;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::string text;
  std::string line;
  while (std::getline(in, line)) text += line + "\n";
  return text;
}

TEST(ExitCodes, HelpAndReadmeAgreeWithTheEnum) {
  const std::string header = read_text(source_path("include/softplan/base/exit_codes.hpp"));
  const std::set<int> enumerated = enumerator_values(header);
  ASSERT_EQ(enumerated.size(), 11u) << header;

  const CommandResult help = run_cli("--help");
  EXPECT_EQ(help.exit_code, 0) << help.output;
  const auto help_table = help_exit_codes(help.output);
  const std::string readme = read_text(source_path("README.md"));
  const auto readme_table = readme_exit_codes(readme);
  for (const int code : enumerated) {
    ASSERT_EQ(help_table.count(code), 1u) << "--help lacks exit code " << code << "\n"
                                          << help.output;
    ASSERT_EQ(readme_table.count(code), 1u) << "README lacks exit code " << code;
    EXPECT_EQ(help_table.at(code), readme_table.at(code)) << "exit code " << code;
  }
  EXPECT_EQ(help_table.size(), enumerated.size());
  EXPECT_EQ(readme_table.size(), enumerated.size());
}

}  // namespace
}  // namespace softplan::reliability
