#pragma once
/// @file
/// EnumTable: the one list of an enumeration's names (name <-> value). The scene loader reads
/// with it, the reports write with it, the CLI offers its names, and the docs are checked
/// against it (tests/scene/enum_tables_test.cpp), so a name is written exactly once.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace softplan {

/// One row of an EnumTable: a value of the enumeration E and its scene-file spelling.
template <class E>
struct EnumName {
  std::string_view name;  ///< lower-case snake_case spelling, as in scene files and reports
  E value;                ///< the value it names
};

/// The names of the enumeration E (name <-> value), over a static array of EnumName rows.
template <class E>
class EnumTable {
 public:
  /// A table over `entries` (a static array, which must outlive the table; it is not copied).
  constexpr explicit EnumTable(std::span<const EnumName<E>> entries) : entries_(entries) {}

  /// The value's name; every value of E is in its table (checked by the tests).
  [[nodiscard]] constexpr std::string_view name(E value) const {
    for (const EnumName<E>& e : entries_)
      if (e.value == value) return e.name;
    return "unknown";
  }
  /// The value spelled `name` (exact, case-sensitive match); empty for an unknown name.
  [[nodiscard]] constexpr std::optional<E> parse(std::string_view name) const {
    for (const EnumName<E>& e : entries_)
      if (e.name == name) return e.value;
    return std::nullopt;
  }
  /// Every row, in the table's order.
  [[nodiscard]] constexpr std::span<const EnumName<E>> entries() const { return entries_; }
  /// Every name, in the table's order (the allowed values an error message lists).
  [[nodiscard]] std::vector<std::string_view> names() const {
    std::vector<std::string_view> out;
    for (const EnumName<E>& e : entries_) out.push_back(e.name);
    return out;
  }
  /// The names joined by `separator`, in the table's order: "a|b|c" for help texts, "a, b, c"
  /// for messages.
  [[nodiscard]] std::string joined(std::string_view separator) const {
    std::string out;
    for (const EnumName<E>& e : entries_) {
      if (!out.empty()) out += separator;
      out += e.name;
    }
    return out;
  }

 private:
  std::span<const EnumName<E>> entries_;
};

}  // namespace softplan
