// The registry of every scene key (docs/style.md practices 4, 5 and 9; AMReX ParmParse-like).
// To add a key: add one KeySpec line to common/scene_schema.cpp; Scene checks the rest.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace fbmr {

enum class ValueType { real, integer, boolean, text };

using SceneValue = std::variant<double, std::int64_t, bool, std::string>;

// An interval with open or closed ends, for real and integer keys.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool loClosed = true;
  bool hiClosed = true;

  bool contains(double v) const noexcept { return (loClosed ? v >= lo : v > lo) && (hiClosed ? v <= hi : v < hi); }
  std::string describe() const;  // "[0, 0.5)", "(0, inf)"
};

struct KeySpec {
  std::string key;  // dotted path: "particles.diameter_m"
  ValueType type;
  std::optional<SceneValue> fallback;  // default; nullopt = required when its table is present
  Range range;                         // real and integer keys
  std::vector<std::string> choices;    // text keys: allowed values (empty = any)
  std::string doc;                     // one line, with the unit
};

// All declared keys, in the order they are documented.
const std::vector<KeySpec>& sceneSchema();
// The spec of a key, or nullptr if undeclared.
const KeySpec* findKeySpec(std::string_view key);
// True if the dotted path names a declared table ("mr", "output.frames").
bool isDeclaredTable(std::string_view tablePath);

// A key that was renamed: a scene, preset or --set that still gives it is refused with one line
// naming its replacement (Scene), never run with the value ignored.
struct RetiredKey {
  std::string_view key, replacement;
};
// The retired key `key`, or nullptr.
const RetiredKey* findRetiredKey(std::string_view key);
// True if retired keys lived in the table (so that its keys are refused by name, not as an
// unknown table).
bool isRetiredTable(std::string_view tablePath);

std::string_view typeName(ValueType t);

// The unit of a key, read from the suffix of its name ("_m" m, "_m_s" m/s, "_pa" Pa, ...): "1"
// for a real without a unit suffix, "" for integers, booleans and text.
std::string keyUnit(const KeySpec& spec);
// The key reference, generated from the schema: one Markdown table per scene table, each key with
// its type, unit, default, range or choices and meaning (`--list-keys`, docs/scenes.md).
std::string sceneKeyReference();

}  // namespace fbmr
