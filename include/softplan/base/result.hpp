#pragma once
/// @file
/// Result<T>: a value, or the errors that prevented it; notices may accompany either. The MuJoCo /
/// Jolt style of reporting input problems as values rather than exceptions.

#include <optional>
#include <utility>
#include <vector>

#include "softplan/base/diagnostic.hpp"

namespace softplan {

template <class T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(T value, std::vector<Diagnostic> notices)
      : value_(std::move(value)), diagnostics_(std::move(notices)) {}
  Result(Diagnostic error) { diagnostics_.push_back(std::move(error)); }  // NOLINT
  static Result failure(std::vector<Diagnostic> diagnostics) {
    return Result(FailureTag{}, std::move(diagnostics));
  }

  [[nodiscard]] bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }

  /// All diagnostics: errors (when !ok()) and notices.
  [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  std::vector<Diagnostic>& diagnostics() { return diagnostics_; }

 private:
  struct FailureTag {};
  Result(FailureTag /*tag*/, std::vector<Diagnostic> diagnostics)
      : diagnostics_(std::move(diagnostics)) {}
  std::optional<T> value_;
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace softplan
