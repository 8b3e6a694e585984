#pragma once
/// @file
/// A located message about the input: what the user must fix, and where. Produced by loaders and
/// validators, returned inside a Result, printed by the CLI. Never thrown.

#include <string>
#include <vector>

namespace softplan {

/// How serious a Diagnostic is.
/// kWarning: the input is valid but will be carried out only approximately (a backend cannot do
/// what it asks); reports list warnings and `--strict` turns them into exit 2.
enum class Severity { kError, kNotice, kWarning };
/// @var Severity::kError
/// The input is invalid and must be fixed: the load or check fails (has_errors, exit 2).
//
/// @var Severity::kNotice
/// Information only: the input is valid and was used, perhaps after a change the user should
/// know of (a repaired or flipped mesh, a key that has no effect).
//
/// @var Severity::kWarning
/// The input is valid but is carried out only approximately (see Severity).

/// 1-based line and column; 0 means "not known" (e.g. an error about a whole file).
/// Where in the input a Diagnostic points.
struct SourceLocation {
  std::string file;  ///< the scene or mesh file's path as given; empty when not known
  int line = 0;      ///< 1-based line; 0: not known
  int column = 0;    ///< 1-based column; 0: not known
};

/// A located message about the input: an error, a notice or a warning, with the file position
/// and the dotted scene key it concerns.
struct Diagnostic {
  Severity severity = Severity::kError;  ///< error (the input is refused), notice or warning
  SourceLocation where;                  ///< the offending value's file, line and column
  std::string key;      ///< dotted path of the offending key ("body.stiffness"), may be empty
  std::string message;  ///< what was expected / what is wrong

  /// "file:line:col: error: key: message" (parts that are unknown are left out).
  [[nodiscard]] std::string to_string() const;
};

/// A Diagnostic of Severity::kError at `where` about `key` (a dotted scene key, may be empty).
Diagnostic make_error(SourceLocation where, std::string key, std::string message);
/// A Diagnostic of Severity::kNotice at `where` about `key` (a dotted scene key, may be empty).
Diagnostic make_notice(SourceLocation where, std::string key, std::string message);
/// A Diagnostic of Severity::kWarning at `where` about `key` (a dotted scene key, may be empty).
Diagnostic make_warning(SourceLocation where, std::string key, std::string message);

/// Whether any of `diagnostics` is an error (Severity::kError); notices and warnings are not.
[[nodiscard]] bool has_errors(const std::vector<Diagnostic>& diagnostics);

}  // namespace softplan
