#include "scene/yaml_reader.hpp"

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/emitterstyle.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <system_error>

namespace softplan::scene_detail {
namespace {

// Counts documents without building nodes, stopping at the second; records where it starts.
class DocumentCounter final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents == 2) second = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

  int documents = 0;
  YAML::Mark second;
};

}  // namespace

Result<YAML::Node> load_one_document(const std::string& text, const std::string& source_name) {
  std::vector<Diagnostic> diagnostics;
  DiagnosticSink sink(source_name, diagnostics);
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentCounter counter;
    while (counter.documents < 2 && parser.HandleNextDocument(counter)) {
    }
    if (counter.documents == 0) return YAML::Node();
    if (counter.documents == 1) return YAML::Load(text);
    sink.error(sink.at(counter.second), "", "expected one YAML document, found 2 or more");
  } catch (const YAML::Exception& e) {
    sink.error(sink.at(e.mark), "", "YAML syntax error: " + e.msg);
  }
  return Result<YAML::Node>::failure(std::move(diagnostics));
}

SourceLocation DiagnosticSink::at(const YAML::Mark& mark) const {
  if (mark.is_null()) return SourceLocation{file_, 0, 0};
  return SourceLocation{file_, mark.line + 1, mark.column + 1};
}

SourceLocation DiagnosticSink::at(const YAML::Node& node) const { return at(node.Mark()); }

void DiagnosticSink::error(SourceLocation where, std::string key, std::string message) {
  diagnostics_.push_back(make_error(std::move(where), std::move(key), std::move(message)));
  ++errors_;
}

void DiagnosticSink::notice(SourceLocation where, std::string key, std::string message) {
  diagnostics_.push_back(make_notice(std::move(where), std::move(key), std::move(message)));
}

bool NumberRule::accepts(double v) const {
  if (has_min && (min_inclusive ? v < min : v <= min)) return false;
  if (has_max && (max_inclusive ? v > max : v >= max)) return false;
  return true;
}

std::string NumberRule::describe() const {
  if (has_min && has_max) {
    return "a number in " + std::string(min_inclusive ? "[" : "(") + format_number(min) + ", " +
           format_number(max) + (max_inclusive ? "]" : ")");
  }
  if (has_min) return "a number " + std::string(min_inclusive ? ">= " : "> ") + format_number(min);
  if (has_max) return "a number " + std::string(max_inclusive ? "<= " : "< ") + format_number(max);
  return "a finite number";
}

std::string format_number(double v) {
  std::array<char, 64> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.10g", v);
  return std::string(buffer.data());
}

namespace {

// yaml-cpp tags plain scalars "?" and quoted ones "!"; an explicit tag is kept as written
// (`!!str 5` has the tag "tag:yaml.org,2002:str"). A quoted "5" and a `!!str 5` are strings.
constexpr std::string_view kCoreTagPrefix = "tag:yaml.org,2002:";
constexpr std::string_view kStrTag = "tag:yaml.org,2002:str";
constexpr std::string_view kIntTag = "tag:yaml.org,2002:int";
constexpr std::string_view kFloatTag = "tag:yaml.org,2002:float";
constexpr std::string_view kBoolTag = "tag:yaml.org,2002:bool";

bool is_string(const YAML::Node& node) { return node.Tag() == "!" || node.Tag() == kStrTag; }

// A scalar that may be read as a number (or boolean): untagged plain, or tagged with one of
// `allowed` (!!int for an integer; !!int or !!float for a number; !!bool for a boolean).
bool is_plain_scalar(const YAML::Node& node, std::initializer_list<std::string_view> allowed) {
  if (!node.IsScalar()) return false;
  const std::string& tag = node.Tag();
  if (tag == "?" || tag.empty()) return true;  // untagged (empty: a node built in code)
  return std::find(allowed.begin(), allowed.end(), tag) != allowed.end();
}

// "!!bool" for a core-schema tag, else the tag as written.
std::string short_tag(const std::string& tag) {
  if (tag.rfind(kCoreTagPrefix, 0) == 0) return "!!" + tag.substr(kCoreTagPrefix.size());
  return tag;
}

std::string where_in(const std::string& path) {
  return path.empty() ? std::string("at the top level") : "in " + path;
}

}  // namespace

void sort_in_file_order(std::vector<Diagnostic>& diagnostics) {
  std::stable_sort(diagnostics.begin(), diagnostics.end(),
                   [](const Diagnostic& a, const Diagnostic& b) {
                     if (a.where.line != b.where.line) return a.where.line < b.where.line;
                     return a.where.column < b.where.column;
                   });
}

std::string describe_node(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      return "nothing (an empty value)";
    case YAML::NodeType::Scalar:
      if (is_string(node)) return "the string \"" + node.Scalar() + "\"";
      if (node.Tag() != "?" && !node.Tag().empty()) {
        return short_tag(node.Tag()) + " " + node.Scalar();
      }
      return node.Scalar();
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(node.size()) + (node.size() == 1 ? " item" : " items");
    case YAML::NodeType::Map:
      return "a map";
  }
  return "an unknown node";
}

bool parse_double(const YAML::Node& node, double& out) {
  if (!is_plain_scalar(node, {kIntTag, kFloatTag})) return false;
  const std::string& text = node.Scalar();
  // YAML 1.2 core schema spellings of the IEEE specials.
  static constexpr std::array<std::string_view, 3> kInf{".inf", ".Inf", ".INF"};
  static constexpr std::array<std::string_view, 3> kNan{".nan", ".NaN", ".NAN"};
  std::string_view body = text;
  bool negative = false;
  if (!body.empty() && (body.front() == '+' || body.front() == '-')) {
    negative = body.front() == '-';
    body.remove_prefix(1);
  }
  if (std::find(kInf.begin(), kInf.end(), body) != kInf.end()) {
    out = negative ? -std::numeric_limits<double>::infinity()
                   : std::numeric_limits<double>::infinity();
    return true;
  }
  if (std::find(kNan.begin(), kNan.end(), body) != kNan.end()) {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  // from_chars is locale-independent and must consume the whole text ("1.5m" is not a number).
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') {
    digits.remove_prefix(1);
    if (!digits.empty() && digits.front() == '-') return false;  // "+-1"
  }
  if (digits.empty()) return false;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc{} || end != digits.data() + digits.size()) return false;
  out = value;
  return true;
}

bool parse_integer(const YAML::Node& node, std::int64_t& out) {
  if (!is_plain_scalar(node, {kIntTag})) return false;
  std::string_view digits = node.Scalar();
  if (!digits.empty() && digits.front() == '+') {
    digits.remove_prefix(1);
    if (!digits.empty() && digits.front() == '-') return false;  // "+-1"
  }
  if (digits.empty()) return false;
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc{} || end != digits.data() + digits.size()) return false;
  out = value;
  return true;
}

bool parse_bool(const YAML::Node& node, bool& out) {
  if (!is_plain_scalar(node, {kBoolTag})) return false;
  const std::string& text = node.Scalar();
  // The YAML 1.2 core schema only; yes/no/on/off are YAML 1.1 and ambiguous.
  if (text == "true" || text == "True" || text == "TRUE") {
    out = true;
    return true;
  }
  if (text == "false" || text == "False" || text == "FALSE") {
    out = false;
    return true;
  }
  return false;
}

bool read_vec3_node(DiagnosticSink& sink, const YAML::Node& node, const std::string& key,
                    Vec3& out) {
  if (!node.IsSequence() || node.size() != 3) {
    sink.error(sink.at(node), key,
               "expected a list of 3 numbers [x, y, z], got " + describe_node(node));
    return false;
  }
  Vec3 value;
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    const YAML::Node element = node[i];
    const std::string element_key = key + "[" + std::to_string(i) + "]";
    double component = 0.0;
    if (!parse_double(element, component)) {
      sink.error(sink.at(element), element_key, "expected a number, got " + describe_node(element));
      ok = false;
    } else if (!std::isfinite(component)) {
      sink.error(sink.at(element), element_key,
                 "expected a finite number, got " + element.Scalar());
      ok = false;
    } else {
      value[static_cast<int>(i)] = component;
    }
  }
  if (ok) out = value;
  return ok;
}

MapReader::MapReader(DiagnosticSink& sink, const YAML::Node& node, std::string path,
                     std::span<const std::string_view> allowed,
                     std::span<const std::string_view> misplaced, const std::string& misplaced_note,
                     const SourceLocation& empty_value_at)
    : sink_(sink), node_(node), path_(std::move(path)) {
  // A default-constructed node (no mark) stands for an absent optional section.
  if (node.IsNull() && node.Mark().is_null()) return;
  if (!node.IsMap()) {
    // An empty value's mark points past its key, often onto the next line.
    const SourceLocation where =
        node.IsNull() && empty_value_at.line > 0 ? empty_value_at : sink_.at(node);
    sink_.error(where, path_, "expected a map of keys, got " + describe_node(node));
    return;
  }
  is_map_ = true;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node key = it->first;
    const YAML::Node value = it->second;
    if (!key.IsScalar()) {
      sink_.error(sink_.at(key), path_, "keys must be plain names, got " + describe_node(key));
      continue;
    }
    const std::string& name = key.Scalar();
    const std::string dotted = key_path(name);
    if (const Entry* first = find(name); first != nullptr) {
      sink_.error(sink_.at(key), dotted,
                  "duplicate key `" + name + "` " + where_in(path_) + " (first given at line " +
                      std::to_string(sink_.at(first->key).line) + ")");
      continue;
    }
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      if (std::find(misplaced.begin(), misplaced.end(), name) != misplaced.end()) {
        sink_.error(sink_.at(key), dotted, "key `" + name + "` " + misplaced_note);
        continue;
      }
      std::string message = "unknown key `" + name + "` " + where_in(path_);
      if (const auto suggestion = nearest_candidate(name, allowed)) {
        message += " — did you mean `" + *suggestion + "`?";
      } else {
        message += "; allowed keys: " + join_names(allowed);
      }
      sink_.error(sink_.at(key), dotted, std::move(message));
      continue;
    }
    entries_.push_back(Entry{name, key, value});
  }
}

MapReader MapReader::child(std::string_view key, std::span<const std::string_view> allowed,
                           std::span<const std::string_view> misplaced,
                           const std::string& misplaced_note) const {
  return MapReader(sink_, value(key), key_path(key), allowed, misplaced, misplaced_note,
                   key_location_of(key));
}

const MapReader::Entry* MapReader::find(std::string_view key) const {
  const auto it = std::find_if(entries_.begin(), entries_.end(),
                               [key](const Entry& e) { return e.name == key; });
  return it == entries_.end() ? nullptr : &*it;
}

YAML::Node MapReader::value(std::string_view key) const {
  const Entry* entry = find(key);
  return entry != nullptr ? entry->value : YAML::Node();
}

std::string MapReader::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

SourceLocation MapReader::location_of(std::string_view key) const {
  const Entry* entry = find(key);
  if (entry == nullptr) return location();
  // An empty value's mark points past the key, often onto the next line: use the key's.
  if (entry->value.IsNull()) return sink_.at(entry->key);
  return sink_.at(entry->value);
}

SourceLocation MapReader::key_location_of(std::string_view key) const {
  const Entry* entry = find(key);
  return entry == nullptr ? location() : sink_.at(entry->key);
}

void MapReader::error(std::string_view key, std::string message) const {
  sink_.error(location_of(key), key_path(key), std::move(message));
}

bool MapReader::require(std::string_view key) const {
  if (!is_map_ || has(key)) return is_map_;
  sink_.error(location(), key_path(key),
              "missing required key `" + std::string(key) + "` " + where_in(path_));
  return false;
}

bool MapReader::read_number(std::string_view key, double& out, NumberRule rule) const {
  const Entry* entry = find(key);
  if (entry == nullptr) return false;
  double value = 0.0;
  if (!parse_double(entry->value, value)) {
    error(key, "expected " + rule.describe() + ", got " + describe_node(entry->value));
    return false;
  }
  if (!std::isfinite(value)) {
    error(key, "expected " + rule.describe() + " (finite), got " + entry->value.Scalar());
    return false;
  }
  if (!rule.accepts(value)) {
    error(key, "expected " + rule.describe() + ", got " + entry->value.Scalar());
    return false;
  }
  out = value;
  return true;
}

bool MapReader::read_integer(std::string_view key, std::int64_t& out, std::int64_t min,
                             std::int64_t max) const {
  const Entry* entry = find(key);
  if (entry == nullptr) return false;
  const std::string expected =
      "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  std::int64_t value = 0;
  if (!parse_integer(entry->value, value) || value < min || value > max) {
    error(key, expected + ", got " + describe_node(entry->value));
    return false;
  }
  out = value;
  return true;
}

bool MapReader::read_int(std::string_view key, int& out, int min, int max) const {
  std::int64_t value = 0;
  if (!read_integer(key, value, min, max)) return false;
  out = static_cast<int>(value);
  return true;
}

bool MapReader::read_unsigned(std::string_view key, unsigned& out) const {
  std::int64_t value = 0;
  if (!read_integer(key, value, 0, std::numeric_limits<unsigned>::max())) return false;
  out = static_cast<unsigned>(value);
  return true;
}

bool MapReader::read_bool(std::string_view key, bool& out) const {
  const Entry* entry = find(key);
  if (entry == nullptr) return false;
  if (!parse_bool(entry->value, out)) {
    error(key, "expected true or false, got " + describe_node(entry->value));
    return false;
  }
  return true;
}

bool MapReader::read_string(std::string_view key, std::string& out) const {
  const Entry* entry = find(key);
  if (entry == nullptr) return false;
  if (!entry->value.IsScalar() || entry->value.Scalar().empty()) {
    error(key, "expected a non-empty string, got " + describe_node(entry->value));
    return false;
  }
  out = entry->value.Scalar();
  return true;
}

bool MapReader::read_vec3(std::string_view key, Vec3& out) const {
  const Entry* entry = find(key);
  if (entry == nullptr) return false;
  if (entry->value.IsNull()) {
    error(key, "expected a list of 3 numbers [x, y, z], got nothing (an empty value)");
    return false;
  }
  return read_vec3_node(sink_, entry->value, key_path(key), out);
}

bool MapReader::read_choice(std::string_view key, std::span<const std::string_view> names,
                            std::size_t& index) const {
  const Entry* entry = find(key);
  if (entry == nullptr) return false;
  const YAML::Node& value = entry->value;
  if (value.IsScalar()) {
    const auto it = std::find(names.begin(), names.end(), value.Scalar());
    if (it != names.end()) {
      index = static_cast<std::size_t>(it - names.begin());
      return true;
    }
  }
  std::string message = "expected one of " + join_names(names) + ", got " + describe_node(value);
  if (value.IsScalar()) {
    if (const auto suggestion = nearest_candidate(value.Scalar(), names)) {
      message += " — did you mean `" + *suggestion + "`?";
    }
  }
  error(key, std::move(message));
  return false;
}

}  // namespace softplan::scene_detail
