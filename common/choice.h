// Names that choose a value of an enum (a scene key's choices, a method name): one table per enum
// serves both directions, so the text a scene holds and the name a file or log line prints are
// the same strings. An unknown name is an InputError naming where it came from, the name and
// every allowed one; there is no fall-back to a default.
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include "common/errors.h"

namespace fbmr {

template <class Enum>
struct NamedChoice {
  std::string_view name;
  Enum value;
};

template <class Enum, std::size_t N>
using ChoiceTable = std::array<NamedChoice<Enum>, N>;

// "a, b, c": the allowed names, for messages.
template <class Enum, std::size_t N>
std::string choiceNames(const ChoiceTable<Enum, N>& table) {
  std::string names;
  for (const auto& c : table) names += (names.empty() ? "" : ", ") + std::string(c.name);
  return names;
}

// The value named `name`; `where` says what named it ("scene.toml: mr.slice", "--method").
template <class Enum, std::size_t N>
Enum choiceOf(const ChoiceTable<Enum, N>& table, std::string_view name, const std::string& where) {
  for (const auto& c : table)
    if (c.name == name) return c.value;
  throw InputError(where + " = \"" + std::string(name) + "\": must be one of " + choiceNames(table));
}

// The name of `value`; every value of the enum must be in the table (a logic_error otherwise).
template <class Enum, std::size_t N>
std::string nameOf(const ChoiceTable<Enum, N>& table, Enum value) {
  for (const auto& c : table)
    if (c.value == value) return std::string(c.name);
  throw std::logic_error("enum value missing from its choice table");
}

}  // namespace fbmr
