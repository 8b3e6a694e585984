#pragma once
// Validating what the CLI wrote against docs/schemas/ (report.schema.json, compare.schema.json)
// with python3-jsonschema, through tests/support/check_json_schema.py, run by the interpreter
// SOFTPLAN_PYTHON (Debian's, which the setup gives the package).

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include "support/cli.hpp"

namespace softplan::test_support {

// "" when every report.json and compare.json under `path` (a file or a folder) matches its
// schema; otherwise the validator's lines (one per violation), or why nothing was checked. A
// folder without any such file passes only with `allow_none`.
inline std::string json_schema_errors(const std::string& path, bool allow_none = false) {
  const std::string command =
      shell_quote(SOFTPLAN_PYTHON) + " " +
      shell_quote(std::string(SOFTPLAN_SOURCE_DIR) + "/tests/support/check_json_schema.py") +
      (allow_none ? " --allow-none " : " ") + shell_quote(path) + " 2>&1";
  std::string output;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return "cannot run " + std::string(SOFTPLAN_PYTHON);
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    output.append(buffer.data(), n);
  const int status = pclose(pipe);
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return output.empty() ? "schema check failed" : output;
  return "";
}

}  // namespace softplan::test_support
