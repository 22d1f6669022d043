// Scene loading and validation against the key registry (common/scene_schema.cpp).
#include "common/scene.h"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/errors.h"
#include "common/scene_schema.h"

namespace fbmr {

struct Scene::Impl {
  std::string source;
  std::map<std::string, SceneValue, std::less<>> given;    // keys present in file or --set
  std::map<std::string, std::string, std::less<>> origin;  // of each given key: the file, or "--set"
  std::set<std::string, std::less<>> tables;               // tables present (dotted paths)
  // Keys read through the typed getters; shared by copies, which read on behalf of the original.
  std::shared_ptr<std::set<std::string, std::less<>>> read = std::make_shared<std::set<std::string, std::less<>>>();
  // Keys whose presence isSet asked for, and tables whose presence hasTable asked for; shared
  // by copies like `read` (Scene::consulted).
  std::shared_ptr<std::set<std::string, std::less<>>> presenceAsked =
      std::make_shared<std::set<std::string, std::less<>>>();
  std::shared_ptr<std::set<std::string, std::less<>>> tablesAsked =
      std::make_shared<std::set<std::string, std::less<>>>();
};

namespace {

std::string formatValue(const SceneValue& v) {
  struct Formatter {
    std::string operator()(double d) const {
      // The shortest text that reads back as exactly d: 0.7 stays "0.7" (not %.17g's
      // "0.69999999999999996") in messages and in the effective scene, and still round-trips.
      char buf[40];
      const auto res = std::to_chars(buf, buf + sizeof buf, d);
      std::string s(buf, res.ptr);
      if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a TOML float
      return s;
    }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    // A TOML basic string: quotes and backslashes escaped, and every control character (which
    // TOML forbids raw in a string) as \uXXXX, so that the effective scene always reads back.
    std::string operator()(const std::string& s) const {
      std::string out = "\"";
      for (char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') out += '\\';
        if (u < 0x20 || u == 0x7f) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04X", u);
          out += escaped;
          continue;
        }
        out += c;
      }
      return out + "\"";
    }
  };
  return std::visit(Formatter{}, v);
}

std::string tableOf(std::string_view key) {
  auto dot = key.rfind('.');
  return dot == std::string_view::npos ? std::string() : std::string(key.substr(0, dot));
}

// Adds a table and all its parents ("output.frames" -> "output", "output.frames").
void addTableWithParents(std::set<std::string, std::less<>>& tables, std::string_view table) {
  for (size_t pos = table.find('.'); pos != std::string_view::npos; pos = table.find('.', pos + 1))
    tables.insert(std::string(table.substr(0, pos)));
  if (!table.empty()) tables.insert(std::string(table));
}

std::string keysOfTable(std::string_view table) {
  std::string list;
  const std::string prefix = std::string(table) + ".";
  for (const auto& s : sceneSchema()) {
    if (s.key.compare(0, prefix.size(), prefix) != 0) continue;
    std::string_view rest = std::string_view(s.key).substr(prefix.size());
    if (rest.find('.') != std::string_view::npos) continue;
    list += (list.empty() ? "" : ", ") + std::string(rest);
  }
  return list;
}

// Optimal-string-alignment distance: insertions, deletions, substitutions and transpositions of
// neighbours each count one, so "frcition" is one from "friction".
std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// " (did you mean 'x'?)" for the nearest of `candidates` within a third of the name's length
// (at most 3 edits), or "" when none is that close.
std::string didYouMean(std::string_view name, const std::vector<std::string>& candidates) {
  const std::size_t limit = std::min<std::size_t>(3, std::max<std::size_t>(1, name.size() / 3));
  const std::string* best = nullptr;
  std::size_t bestDistance = limit + 1;
  for (const auto& c : candidates) {
    const std::size_t distance = editDistance(name, c);
    if (distance < bestDistance) bestDistance = distance, best = &c;
  }
  return best ? " (did you mean '" + *best + "'?)" : "";
}

std::vector<std::string> declaredKeys() {
  std::vector<std::string> keys;
  for (const auto& s : sceneSchema()) keys.push_back(s.key);
  return keys;
}

std::vector<std::string> declaredTables() {
  std::set<std::string, std::less<>> tables;
  for (const auto& s : sceneSchema()) addTableWithParents(tables, tableOf(s.key));
  return {tables.begin(), tables.end()};
}

[[noreturn]] void unknownKey(const std::string& source, const std::string& key) {
  if (const RetiredKey* retired = findRetiredKey(key))
    throw InputError(source + ": " + key + " was renamed: set " + std::string(retired->replacement) +
                     " instead (docs/scenes.md)");
  std::string table = tableOf(key);
  std::string hint;
  if (!table.empty() && isDeclaredTable(table)) hint = " (keys of [" + table + "]: " + keysOfTable(table) + ")";
  throw InputError(source + ": unknown key '" + key + "'" + didYouMean(key, declaredKeys()) + hint);
}

// Checks type-converted value against the spec's range and choices.
void checkValue(const std::string& source, const KeySpec& spec, const SceneValue& value) {
  auto fail = [&](const std::string& what) {
    throw InputError(source + ": " + spec.key + " = " + formatValue(value) + ": " + what);
  };
  if (spec.type == ValueType::real || spec.type == ValueType::integer) {
    const double v =
        spec.type == ValueType::real ? std::get<double>(value) : static_cast<double>(std::get<std::int64_t>(value));
    if (std::isnan(v)) fail("must be a number, not nan");
    if (!spec.range.contains(v)) fail("must be in " + spec.range.describe());
  }
  if (spec.type == ValueType::text && !spec.choices.empty()) {
    const auto& s = std::get<std::string>(value);
    bool ok = false;
    std::string list;
    for (const auto& c : spec.choices) {
      ok = ok || c == s;
      list += (list.empty() ? "" : ", ") + c;
    }
    if (!ok) fail("must be one of " + list);
  }
}

SceneValue fromToml(const std::string& source, const KeySpec& spec, const toml::node& node) {
  auto wrongType = [&]() -> SceneValue {
    std::string shown;
    if (auto text = node.value_exact<std::string>())
      shown = "\"" + *text + "\"";
    else if (auto i = node.value_exact<std::int64_t>())
      shown = std::to_string(*i);
    else if (auto d = node.value_exact<double>())
      shown = formatValue(*d);
    else if (auto b = node.value_exact<bool>())
      shown = *b ? "true" : "false";
    else
      shown = node.is_array()
                  ? "[...]"
                  : "<" + std::string(toml::impl::node_type_friendly_names[static_cast<int>(node.type())]) + ">";
    throw InputError(source + ": " + spec.key + " = " + shown + ": must be " + std::string(typeName(spec.type)));
  };
  switch (spec.type) {
    case ValueType::real:
      if (auto d = node.value_exact<double>()) return *d;
      if (auto i = node.value_exact<std::int64_t>()) return static_cast<double>(*i);
      return wrongType();
    case ValueType::integer:
      if (auto i = node.value_exact<std::int64_t>()) return *i;
      return wrongType();
    case ValueType::boolean:
      if (auto b = node.value_exact<bool>()) return *b;
      return wrongType();
    case ValueType::text:
      if (auto s = node.value_exact<std::string>()) return *s;
      return wrongType();
  }
  return wrongType();
}

SceneValue fromText(const std::string& where, const KeySpec& spec, std::string_view text) {
  auto fail = [&]() -> SceneValue {
    throw InputError(where + ": " + spec.key + " = '" + std::string(text) + "': must be " +
                     std::string(typeName(spec.type)));
  };
  const char* first = text.data();
  const char* last = text.data() + text.size();
  switch (spec.type) {
    case ValueType::real: {
      double d = 0;
      auto [p, ec] = std::from_chars(first, last, d);
      if (ec != std::errc() || p != last || text.empty()) return fail();
      return d;
    }
    case ValueType::integer: {
      std::int64_t i = 0;
      auto [p, ec] = std::from_chars(first, last, i);
      if (ec != std::errc() || p != last || text.empty()) return fail();
      return i;
    }
    case ValueType::boolean:
      if (text == "true") return true;
      if (text == "false") return false;
      return fail();
    case ValueType::text:
      if (text.size() >= 2 && text.front() == '"' && text.back() == '"')
        return std::string(text.substr(1, text.size() - 2));
      return std::string(text);
  }
  return fail();
}

// Adds the keys of one TOML document; `source` (the scene or a preset file) names it in errors.
void walk(Scene::Impl& impl, const toml::table& table, const std::string& prefix, const std::string& source) {
  for (const auto& [k, node] : table) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = node.as_table()) {
      if (!isDeclaredTable(key) && !isRetiredTable(key))
        throw InputError(source + ": unknown table [" + key + "]" + didYouMean(key, declaredTables()));
      addTableWithParents(impl.tables, key);
      walk(impl, *sub, key, source);
      continue;
    }
    const KeySpec* spec = findKeySpec(key);
    if (!spec) unknownKey(source, key);
    SceneValue value = fromToml(source, *spec, node);
    checkValue(source, *spec, value);
    impl.given[key] = std::move(value);
    impl.origin[key] = source;
    addTableWithParents(impl.tables, tableOf(key));
  }
}

toml::table parseToml(std::string_view text, const std::string& sourceName) {
  try {
    return toml::parse(text, sourceName);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(sourceName + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) + ": " +
                     std::string(e.description()));
  }
}

std::string readSceneText(const std::string& path, const char* what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a " + what);
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path + ": cannot open " + what);
  std::string text;
  char buf[65536];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  std::fclose(f);
  return text;
}

void applyOverride(Scene::Impl& impl, const std::string& assignment) {
  const std::string where = "--set " + assignment;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(where + ": expected table.key=value");
  const std::string key = assignment.substr(0, eq);
  const KeySpec* spec = findKeySpec(key);
  if (!spec) unknownKey("--set", key);
  SceneValue value = fromText("--set", *spec, std::string_view(assignment).substr(eq + 1));
  checkValue("--set", *spec, value);
  impl.given[key] = std::move(value);
  impl.origin[key] = "--set";
  addTableWithParents(impl.tables, tableOf(key));
}

void checkRequired(const Scene::Impl& impl) {
  for (const auto& spec : sceneSchema()) {
    if (spec.fallback) continue;
    if (impl.tables.count(tableOf(spec.key)) && !impl.given.count(spec.key) && spec.type != ValueType::text)
      throw InputError(impl.source + ": missing required key " + spec.key + " (" + spec.doc + ")");
  }
}

}  // namespace

Scene::Scene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;
Scene::Scene(const Scene& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
Scene::~Scene() = default;

std::unique_ptr<Scene::Impl> Scene::parse(std::string_view tomlText, const std::string& sourceName,
                                          const std::vector<std::string>& overrides,
                                          const std::vector<std::string>& presetPaths, bool refuseEmpty) {
  auto impl = std::make_unique<Impl>();
  impl->source = sourceName;
  const toml::table root = parseToml(tomlText, sourceName);
  if (refuseEmpty && root.empty()) throw InputError(sourceName + ": the scene file holds no tables or keys");
  walk(*impl, root, "", sourceName);
  for (const auto& preset : presetPaths) {
    const toml::table overlay = parseToml(readSceneText(preset, "preset file"), preset);
    if (overlay.empty()) throw InputError(preset + ": the preset file holds no tables or keys");
    walk(*impl, overlay, "", preset);
  }
  for (const auto& o : overrides) applyOverride(*impl, o);
  checkRequired(*impl);
  return impl;
}

Scene Scene::fromString(std::string_view tomlText, const std::string& sourceName,
                        const std::vector<std::string>& overrides, const std::vector<std::string>& presetPaths) {
  return Scene(parse(tomlText, sourceName, overrides, presetPaths, false));
}

Scene Scene::load(const std::string& path, const std::vector<std::string>& overrides,
                  const std::vector<std::string>& presetPaths) {
  return Scene(parse(readSceneText(path, "scene file"), path, overrides, presetPaths, true));
}

bool Scene::hasTable(std::string_view tablePath) const {
  impl_->tablesAsked->emplace(tablePath);
  return impl_->tables.count(tablePath) > 0;
}

bool Scene::isSet(std::string_view key) const {
  impl_->presenceAsked->emplace(key);
  return impl_->given.count(key) > 0;
}

namespace {
const SceneValue& lookup(const Scene::Impl& impl, std::string_view key, ValueType want) {
  const KeySpec* spec = findKeySpec(key);
  if (!spec) throw std::logic_error("scene key not declared in scene_schema.cpp: " + std::string(key));
  if (spec->type != want) throw std::logic_error("scene key read with the wrong type: " + std::string(key));
  impl.read->insert(spec->key);
  if (auto it = impl.given.find(key); it != impl.given.end()) return it->second;
  if (!spec->fallback)
    throw InputError(impl.source + ": missing required key " + std::string(key) + " (" + spec->doc + ")");
  return *spec->fallback;
}
}  // namespace

double Scene::getDouble(std::string_view key) const { return std::get<double>(lookup(*impl_, key, ValueType::real)); }
std::int64_t Scene::getInt(std::string_view key) const {
  return std::get<std::int64_t>(lookup(*impl_, key, ValueType::integer));
}
bool Scene::getBool(std::string_view key) const { return std::get<bool>(lookup(*impl_, key, ValueType::boolean)); }
std::string Scene::getString(std::string_view key) const {
  return std::get<std::string>(lookup(*impl_, key, ValueType::text));
}

std::string Scene::effectiveToml() const {
  // Every key of every present table, given or defaulted, in schema order: the file then says
  // exactly what was used, and loading it again reproduces the run.
  std::ostringstream out;
  out << "# effective scene (source: " << impl_->source << ", after --set overrides and defaults)\n";
  std::string currentTable = "\x01";
  for (const auto& spec : sceneSchema()) {
    const std::string table = tableOf(spec.key);
    if (!impl_->tables.count(table)) continue;
    const SceneValue* v = nullptr;
    if (auto it = impl_->given.find(spec.key); it != impl_->given.end())
      v = &it->second;
    else if (spec.fallback)
      v = &*spec.fallback;
    if (table != currentTable) {
      out << "\n[" << table << "]\n";
      currentTable = table;
    }
    if (v) out << spec.key.substr(table.size() + 1) << " = " << formatValue(*v) << "\n";
  }
  return out.str();
}

const std::string& Scene::source() const { return impl_->source; }

std::vector<std::string> Scene::unreadKeys(const std::vector<std::string>& tables,
                                           const std::vector<std::string>& exempt) const {
  auto inTables = [&](const std::string& key) {
    for (const auto& t : tables)
      if (key.compare(0, t.size() + 1, t + ".") == 0) return true;
    return false;
  };
  std::vector<std::string> unread;
  for (const auto& [key, value] : impl_->given)
    if (inTables(key) && !impl_->read->count(key) && std::find(exempt.begin(), exempt.end(), key) == exempt.end())
      unread.push_back(impl_->origin.at(key) + ": " + key);
  return unread;
}

std::vector<std::string> Scene::consulted() const {
  std::set<std::string, std::less<>> keys = *impl_->read;
  keys.insert(impl_->presenceAsked->begin(), impl_->presenceAsked->end());
  std::vector<std::string> lines;
  for (const auto& key : keys) lines.push_back("key " + key);
  for (const auto& table : *impl_->tablesAsked)
    lines.push_back("table " + table + (impl_->tables.count(table) ? " present" : " absent"));
  return lines;
}

std::string Scene::where(std::string_view key) const { return impl_->source + ": " + std::string(key); }

}  // namespace fbmr
