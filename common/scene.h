// Scene files: one TOML file says what to simulate and which effects to include (docs/scenes.md).
//
// Every key a scene may hold is declared once, with its type, default and allowed range, in the
// registry of common/scene_schema.cpp. Loading a scene checks every key against it: an unknown
// key, a wrong type or an out-of-range value is an InputError naming the file, the key, the value
// and the allowed range. `--set table.key=value` overrides go through the same checks.
//
// Presence of a table switches an effect on ("simulate only the effects a scene calls for"):
// hasTable("fluid"), hasTable("mr"), hasTable("gravity"), ...
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/choice.h"

namespace fbmr {

class Scene {
 public:
  // Reads and validates a scene file, then the preset files in order (TOML overlays of scene
  // keys: each key given there replaces the scene's), then applies `table.key=value` overrides.
  static Scene load(const std::string& path, const std::vector<std::string>& overrides = {},
                    const std::vector<std::string>& presetPaths = {});
  // Same from TOML text; sourceName stands for the file in error messages.
  static Scene fromString(std::string_view tomlText, const std::string& sourceName,
                          const std::vector<std::string>& overrides = {},
                          const std::vector<std::string>& presetPaths = {});

  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;
  Scene(const Scene&);
  ~Scene();

  // True if the table (dotted path, e.g. "output.frames") is present in the scene.
  bool hasTable(std::string_view tablePath) const;
  // True if the key was given in the file or by --set (not just defaulted).
  bool isSet(std::string_view key) const;

  // Typed access to a declared key: the given value, else the schema default. A key with no
  // default that is missing is an InputError naming it. Asking for an undeclared key, or with
  // the wrong type, is a programming error (std::logic_error).
  double getDouble(std::string_view key) const;
  std::int64_t getInt(std::string_view key) const;
  bool getBool(std::string_view key) const;
  std::string getString(std::string_view key) const;
  // A text key with choices as an enum, through its table (common/choice.h): a name missing from
  // the table is an InputError naming the key, the value and the table's names.
  template <class Enum, std::size_t N>
  Enum getChoice(std::string_view key, const ChoiceTable<Enum, N>& table) const {
    return choiceOf(table, getString(key), where(key));
  }

  // The effective scene (file + overrides) as TOML text, stored in every output file.
  std::string effectiveToml() const;
  // Where the scene came from (file path or sourceName).
  const std::string& source() const;

  // "FILE: table.key" for every key in `tables` (dotted paths: "output" covers "output.frames"),
  // `exempt` aside, that the scene sets (file, preset or --set; FILE is "--set" then) and no
  // getter has read yet, by this scene or a copy of it: what a stage that owns those tables
  // warns about once it has read its setup.
  std::vector<std::string> unreadKeys(const std::vector<std::string>& tables,
                                      const std::vector<std::string>& exempt = {}) const;

  // Everything the scene has answered so far, by this scene or a copy of it, sorted: "key K" for
  // every key whose value (a getter) or presence (isSet) was asked for, "table T present" or
  // "table T absent" for every table whose presence was asked for (hasTable). A run that asks
  // the same questions and gets the same answers from another scene behaves the same.
  std::vector<std::string> consulted() const;

  // An InputError message prefix naming the source and key: "scene.toml: mr.averages".
  std::string where(std::string_view key) const;

 public:
  struct Impl;  // implementation detail (scene.cpp)

 private:
  explicit Scene(std::unique_ptr<Impl> impl);
  // A file's scene must hold something: an empty file would silently run on defaults.
  static std::unique_ptr<Impl> parse(std::string_view tomlText, const std::string& sourceName,
                                     const std::vector<std::string>& overrides,
                                     const std::vector<std::string>& presetPaths, bool refuseEmpty);
  std::unique_ptr<Impl> impl_;
};

}  // namespace fbmr
