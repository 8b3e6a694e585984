#pragma once
/// @file
/// A located message about the input: what the user must fix, and where. Produced by loaders and
/// validators, returned inside a Result, printed by the CLI. Never thrown.

#include <string>
#include <vector>

namespace softplan {

/// kWarning: the input is valid but will be carried out only approximately (a backend cannot do
/// what it asks); reports list warnings and `--strict` turns them into exit 2.
enum class Severity { kError, kNotice, kWarning };

/// 1-based line and column; 0 means "not known" (e.g. an error about a whole file).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

struct Diagnostic {
  Severity severity = Severity::kError;
  SourceLocation where;
  std::string key;      ///< dotted path of the offending key ("body.stiffness"), may be empty
  std::string message;  ///< what was expected / what is wrong

  /// "file:line:col: error: key: message" (parts that are unknown are left out).
  [[nodiscard]] std::string to_string() const;
};

Diagnostic make_error(SourceLocation where, std::string key, std::string message);
Diagnostic make_notice(SourceLocation where, std::string key, std::string message);
Diagnostic make_warning(SourceLocation where, std::string key, std::string message);

[[nodiscard]] bool has_errors(const std::vector<Diagnostic>& diagnostics);

}  // namespace softplan
