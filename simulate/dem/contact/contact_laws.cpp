#include "simulate/dem/contact/contact_laws.h"

#include <utility>

#include "common/errors.h"
#include "common/scene.h"

namespace fbmr::dem {

std::vector<std::string_view> contactLawNames() {
  return [&]<std::size_t... I>(std::index_sequence<I...>) {
    return std::vector<std::string_view>{std::tuple_element_t<I, ContactLawList>::name...};
  }
  (std::make_index_sequence<c_contactLawCount>{});
}

ContactLawId findContactLaw(std::string_view name, const std::string& where) {
  const std::vector<std::string_view> names = contactLawNames();
  std::string known;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return ContactLawId{static_cast<std::uint8_t>(i)};
    known += (known.empty() ? "\"" : ", \"") + std::string(names[i]) + "\"";
  }
  throw InputError(where + " = '" + std::string(name) + "': unknown contact law (choices: " + known + ")");
}

std::string_view contactLawName(ContactLawId id) { return contactLawNames().at(id.index); }

void readContactLaw(const Scene& scene, ContactMaterial& m) {
  m.law = findContactLaw(scene.getString("contact.model"), scene.where("contact.model"));
  const std::string_view chosen = contactLawName(m.law);
  auto refuseKeysOf = [&](auto law) {
    using Law = decltype(law);
    if (chosen == Law::name) return;
    for (const char* key : Law::exclusiveSceneKeys)
      if (scene.isSet(key))
        throw InputError(scene.where(key) + ": a parameter of contact.model = \"" + Law::name +
                         "\", not of the chosen \"" + std::string(chosen) + "\"");
  };
  [&]<std::size_t... I>(std::index_sequence<I...>) { (refuseKeysOf(std::tuple_element_t<I, ContactLawList>{}), ...); }
  (std::make_index_sequence<c_contactLawCount>{});
  withContactLaw(m.law, [&](auto law) { decltype(law)::readScene(scene, m); });
}

}  // namespace fbmr::dem
