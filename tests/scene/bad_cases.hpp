#pragma once
// The manifest of broken scenes (tests/scene/bad/cases.txt), shared by the loader test and the
// CLI test: each line is `FILE | EXIT CODE | FRAGMENT`, '#' starts a comment line.

#include <cctype>
#include <fstream>
#include <string>
#include <vector>

namespace softplan::testing {

struct BadCase {
  std::string file;      // relative to tests/scene/bad/
  int exit_code = -1;    // of `softplan validate FILE`; 0 = valid (with a notice)
  std::string fragment;  // must appear in one diagnostic
  int manifest_line = 0;
};

inline std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

inline std::string bad_scene_dir() { return std::string(SOFTPLAN_SOURCE_DIR) + "/tests/scene/bad"; }

// A malformed manifest line becomes a case with exit_code -1, which every test rejects.
inline std::vector<BadCase> read_bad_cases() {
  std::vector<BadCase> cases;
  std::ifstream in(bad_scene_dir() + "/cases.txt");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    BadCase c;
    c.manifest_line = number;
    const auto bar1 = line.find(" | ");
    const auto bar2 = bar1 == std::string::npos ? bar1 : line.find(" | ", bar1 + 3);
    if (bar2 != std::string::npos) {
      c.file = trim(line.substr(0, bar1));
      const std::string code = trim(line.substr(bar1 + 3, bar2 - bar1 - 3));
      if (code == "0" || code == "2") c.exit_code = std::stoi(code);
      c.fragment = trim(line.substr(bar2 + 3));
    } else {
      c.file = "malformed manifest line " + std::to_string(number);
    }
    cases.push_back(c);
  }
  return cases;
}

// A gtest-safe name: "line12_unknown_key_suggestion".
inline std::string case_name(const BadCase& c) {
  std::string name = "line" + std::to_string(c.manifest_line) + "_";
  for (const char ch : c.file) {
    if (ch == '.') break;
    name += (std::isalnum(static_cast<unsigned char>(ch)) != 0) ? ch : '_';
  }
  return name;
}

}  // namespace softplan::testing
