// A choice table (common/choice.h) names exactly the choices the schema admits for its key, in
// the same order, so that no value a scene may hold falls outside the table.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/choice.h"
#include "common/scene_schema.h"

namespace fbmr::testing {

template <class Enum, std::size_t N>
void expectSchemaChoices(const ChoiceTable<Enum, N>& table, const std::string& key) {
  const KeySpec* spec = findKeySpec(key);
  ASSERT_NE(spec, nullptr) << key;
  std::vector<std::string> names;
  for (const auto& c : table) names.emplace_back(c.name);
  EXPECT_EQ(names, spec->choices) << key;
}

}  // namespace fbmr::testing
