#pragma once
// Strict reading of yaml-cpp nodes: every problem becomes a located Diagnostic (file, 1-based line
// and column, dotted key) appended to one list, and reading goes on so that all of a file's
// errors are reported together. Internal to the scene layer: yaml-cpp stays out of the public
// headers.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scene/did_you_mean.hpp"
#include "scene/enum_table.hpp"
#include "softplan/base/diagnostic.hpp"
#include "softplan/base/result.hpp"
#include "softplan/geometry/vec3.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::scene_detail {

// Where diagnostics go, and the file they are about.
class DiagnosticSink {
 public:
  DiagnosticSink(std::string file, std::vector<Diagnostic>& diagnostics)
      : file_(std::move(file)), diagnostics_(diagnostics) {}

  [[nodiscard]] const std::string& file() const { return file_; }
  // yaml-cpp marks are 0-based; a null mark (a node that is not in the file) gives 0:0.
  [[nodiscard]] SourceLocation at(const YAML::Mark& mark) const;
  [[nodiscard]] SourceLocation at(const YAML::Node& node) const;
  void error(SourceLocation where, std::string key, std::string message);
  void notice(SourceLocation where, std::string key, std::string message);
  void add(Diagnostic diagnostic) { diagnostics_.push_back(std::move(diagnostic)); }
  [[nodiscard]] std::size_t error_count() const { return errors_; }

 private:
  std::string file_;
  std::vector<Diagnostic>& diagnostics_;
  std::size_t errors_ = 0;
};

// An allowed interval for a number; the message names it ("a number > 0").
struct NumberRule {
  double min = -1e308;
  double max = 1e308;
  bool min_inclusive = true;
  bool max_inclusive = true;
  bool has_min = false;
  bool has_max = false;

  static NumberRule any() { return {}; }
  static NumberRule positive() { return {0.0, 0.0, false, true, true, false}; }
  static NumberRule non_negative() { return {0.0, 0.0, true, true, true, false}; }
  static NumberRule greater_than(double lo) { return {lo, 0.0, false, true, true, false}; }
  static NumberRule closed(double lo, double hi) { return {lo, hi, true, true, true, true}; }
  static NumberRule open_closed(double lo, double hi) { return {lo, hi, false, true, true, true}; }
  static NumberRule open(double lo, double hi) { return {lo, hi, false, false, true, true}; }

  [[nodiscard]] bool accepts(double v) const;
  [[nodiscard]] std::string describe() const;  // "a number > 0", "a number in [0, 1]"
};

// File order reads best: diagnostics by line, then column; those without a line (about the
// whole file) first. Stable, so that one place's messages keep the order they were found in.
void sort_in_file_order(std::vector<Diagnostic>& diagnostics);

// A short description of what a node holds, for "got ..." in messages.
std::string describe_node(const YAML::Node& node);
// Formats a double the way a user wrote it, without trailing zeros ("-3", "0.5", "1e-05").
std::string format_number(double v);

// Scalar conversions. Quoted scalars ("5") and `!!str 5` are strings, never numbers or booleans;
// a number may carry !!int (or !!float, where any number is allowed), a boolean !!bool, and any
// other tag makes the scalar something else. Integers are 64-bit: a longer one does not parse.
// YAML's .inf/.nan and C's inf/nan parse but are reported as non-finite by the readers.
bool parse_double(const YAML::Node& node, double& out);
bool parse_integer(const YAML::Node& node, std::int64_t& out);
bool parse_bool(const YAML::Node& node, bool& out);

// One YAML map read strictly: it must be a map (or absent, when it is optional), its keys unique
// plain scalars from `allowed`. Unknown keys are reported at construction, with the nearest
// allowed key as a suggestion. `misplaced` are keys that exist elsewhere in the same construct
// (e.g. `radius` on a box obstacle): those get `misplaced_note` instead of a suggestion.
class MapReader {
 public:
  struct Entry {
    std::string name;
    YAML::Node key;
    YAML::Node value;
  };

  MapReader(DiagnosticSink& sink, const YAML::Node& node, std::string path,
            std::span<const std::string_view> allowed,
            std::span<const std::string_view> misplaced = {},
            const std::string& misplaced_note = {}, const SourceLocation& empty_value_at = {});

  // The map under `key` (absent = an absent optional section), path "<path>.<key>".
  [[nodiscard]] MapReader child(std::string_view key, std::span<const std::string_view> allowed,
                                std::span<const std::string_view> misplaced = {},
                                const std::string& misplaced_note = {}) const;

  // True when the node is a map (possibly empty); false when absent or not a map (reported).
  [[nodiscard]] bool is_map() const { return is_map_; }
  [[nodiscard]] bool has(std::string_view key) const { return find(key) != nullptr; }
  [[nodiscard]] YAML::Node value(std::string_view key) const;
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::string key_path(std::string_view key) const;
  [[nodiscard]] SourceLocation location() const { return sink_.at(node_); }
  // The value's location when the key is present (the key's when the value is empty), else the
  // map's.
  [[nodiscard]] SourceLocation location_of(std::string_view key) const;
  [[nodiscard]] SourceLocation key_location_of(std::string_view key) const;
  [[nodiscard]] DiagnosticSink& sink() const { return sink_; }
  void error(std::string_view key, std::string message) const;

  // Reports a missing key; true when present.
  bool require(std::string_view key) const;

  // Each reader leaves `out` untouched and returns false when the key is absent or its value is
  // invalid (reported); returns true after storing a valid value.
  bool read_number(std::string_view key, double& out, NumberRule rule) const;
  bool read_integer(std::string_view key, std::int64_t& out, std::int64_t min,
                    std::int64_t max) const;
  bool read_int(std::string_view key, int& out, int min, int max) const;
  bool read_unsigned(std::string_view key, unsigned& out) const;
  bool read_bool(std::string_view key, bool& out) const;
  bool read_string(std::string_view key, std::string& out) const;  // non-empty
  bool read_vec3(std::string_view key, Vec3& out) const;
  template <class E>
  bool read_enum(std::string_view key, E& out, const EnumTable<E>& table) const {
    std::size_t index = 0;
    if (!read_choice(key, table.names(), index)) return false;
    out = table.entries()[index].value;
    return true;
  }
  bool read_choice(std::string_view key, std::span<const std::string_view> names,
                   std::size_t& index) const;

 private:
  [[nodiscard]] const Entry* find(std::string_view key) const;

  DiagnosticSink& sink_;
  YAML::Node node_;
  std::string path_;
  bool is_map_ = false;
  std::vector<Entry> entries_;
};

// The one way softplan parses YAML text (scenes, sweep specs, `--set` values): the document of
// `text`, never more than one. yaml-cpp 0.7's LoadAll can loop forever on malformed input (found
// by fuzz_scene_loader), so documents are first counted with the event parser, stopping at the
// second, and only a text of exactly one document is loaded. A text with no document (or only an
// empty one) gives a null node; two or more documents, or a syntax error, a Diagnostic located in
// `source_name` (at the second document, or where the parser stopped).
Result<YAML::Node> load_one_document(const std::string& text, const std::string& source_name);

// Reads a 3-vector from a node (a sequence of three finite numbers); reports under `key`.
bool read_vec3_node(DiagnosticSink& sink, const YAML::Node& node, const std::string& key,
                    Vec3& out);

// The loader behind load_scene_from_string (scene_loader.cpp), with a hook for the overrides
// (scene_overrides.cpp): `edit` may change the parsed tree before it is read, and the problems it
// reports stop the load. The tree is read as parsed, never written back out as text and parsed
// again (that would lose which scalars were quoted, and the locations of the file's values).
using TreeEdit = std::function<void(YAML::Node& root, std::vector<Diagnostic>& problems)>;
Result<Scene> load_scene_tree(const std::string& yaml_text, const std::string& source_name,
                              const TreeEdit& edit, const LoadOptions& options = {});

}  // namespace softplan::scene_detail
