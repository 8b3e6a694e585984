#include "softplan/base/diagnostic.hpp"

#include <algorithm>

namespace softplan {

std::string Diagnostic::to_string() const {
  std::string out;
  if (!where.file.empty()) {
    out += where.file;
    if (where.line > 0) {
      out += ":" + std::to_string(where.line);
      if (where.column > 0) out += ":" + std::to_string(where.column);
    }
    out += ": ";
  }
  switch (severity) {
    case Severity::kError:
      out += "error: ";
      break;
    case Severity::kNotice:
      out += "notice: ";
      break;
    case Severity::kWarning:
      out += "warning: ";
      break;
  }
  if (!key.empty()) out += key + ": ";
  out += message;
  return out;
}

Diagnostic make_error(SourceLocation where, std::string key, std::string message) {
  return Diagnostic{Severity::kError, std::move(where), std::move(key), std::move(message)};
}

Diagnostic make_notice(SourceLocation where, std::string key, std::string message) {
  return Diagnostic{Severity::kNotice, std::move(where), std::move(key), std::move(message)};
}

Diagnostic make_warning(SourceLocation where, std::string key, std::string message) {
  return Diagnostic{Severity::kWarning, std::move(where), std::move(key), std::move(message)};
}

bool has_errors(const std::vector<Diagnostic>& diagnostics) {
  return std::any_of(diagnostics.begin(), diagnostics.end(),
                     [](const Diagnostic& d) { return d.severity == Severity::kError; });
}

}  // namespace softplan
