#pragma once
/// @file
/// Result<T>: a value, or the errors that prevented it; notices may accompany either. The MuJoCo /
/// Jolt style of reporting input problems as values rather than exceptions.

#include <optional>
#include <utility>
#include <vector>

#include "softplan/base/diagnostic.hpp"

/// The softplan library: soft pressurised bodies, their scenes, simulators, planners and runs.
/// Input problems come back as values (Result, Diagnostic), never as exceptions.
namespace softplan {

/// A value of type T, or the errors that prevented it; notices (and warnings) may accompany
/// either. ok() says which; value() and operator-> may be used only when ok().
template <class T>
class Result {
 public:
  /// A success holding `value`, with no diagnostics.
  Result(T value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  /// A success holding `value`, accompanied by `notices` (notices or warnings, no errors).
  Result(T value, std::vector<Diagnostic> notices)
      : value_(std::move(value)), diagnostics_(std::move(notices)) {}
  /// A failure with the one diagnostic `error` (which should be of Severity::kError).
  Result(Diagnostic error) { diagnostics_.push_back(std::move(error)); }  // NOLINT
  /// A failure with all of `diagnostics` (errors, and any notices found on the way).
  static Result failure(std::vector<Diagnostic> diagnostics) {
    return Result(FailureTag{}, std::move(diagnostics));
  }

  /// Whether the result holds a value (it succeeded); false: diagnostics() holds the errors.
  [[nodiscard]] bool ok() const { return value_.has_value(); }
  /// ok().
  explicit operator bool() const { return ok(); }
  /// The value; only when ok() (undefined behaviour otherwise).
  T& value() & { return *value_; }
  /// The value; only when ok() (undefined behaviour otherwise).
  const T& value() const& { return *value_; }
  /// The value, moved out of an rvalue result; only when ok().
  T&& value() && { return std::move(*value_); }
  /// Member access to the value; only when ok().
  T* operator->() { return &*value_; }
  /// Member access to the value; only when ok().
  const T* operator->() const { return &*value_; }

  /// All diagnostics: errors (when !ok()) and notices.
  [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  /// All diagnostics, modifiable (a caller adds its own notices or moves them out).
  std::vector<Diagnostic>& diagnostics() { return diagnostics_; }

 private:
  struct FailureTag {};
  Result(FailureTag /*tag*/, std::vector<Diagnostic> diagnostics)
      : diagnostics_(std::move(diagnostics)) {}
  std::optional<T> value_;
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace softplan
