// The contact laws a scene can name (contact.model), in one list (docs/style.md practice 4). The
// pair and wall kernels are compiled once per law (withContactLaw picks the instance), so a law
// costs nothing where it is not chosen. To add a law: write it in its own header with the
// interface of contact_law.h, add it to ContactLawList, add its name to contact.model's choices in
// common/scene_schema.cpp, and test its binary collision against its closed form in
// tests/simulate/dem/.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "simulate/dem/contact/hertz_mindlin_tsuji_law.h"
#include "simulate/dem/contact/linear_spring_dashpot.h"
#include "simulate/dem/dem_config.h"

namespace fbmr::dem {

// Index 0 is the default (ContactLawId{}).
using ContactLawList = std::tuple<HertzMindlinTsujiLaw, LinearSpringDashpotLaw>;
inline constexpr std::size_t c_contactLawCount = std::tuple_size_v<ContactLawList>;

// Calls f(Law{}) with the law of that id and returns what it returns.
template <std::size_t I = 0, class F>
[[gnu::always_inline]] inline auto withContactLaw(ContactLawId id, F&& f) {
  using Law = std::tuple_element_t<I, ContactLawList>;
  if constexpr (I + 1 == c_contactLawCount) {
    return f(Law{});
  } else {
    if (id.index == I) return f(Law{});
    return withContactLaw<I + 1>(id, static_cast<F&&>(f));
  }
}

// The registered names, in list order.
std::vector<std::string_view> contactLawNames();
// The law of that name; an unknown name is an InputError naming `where` and listing the choices.
ContactLawId findContactLaw(std::string_view name, const std::string& where);
std::string_view contactLawName(ContactLawId id);
// The restitution the law's parameters imply, and its one-line description, for the log.
inline double impliedRestitution(const ContactMaterial& m) {
  return withContactLaw(m.law, [&](auto law) { return decltype(law)::restitution(m); });
}
inline std::string_view contactLawSummary(ContactLawId id) {
  return withContactLaw(id, [](auto law) { return std::string_view(decltype(law)::summary); });
}
// contact.model and the keys of that law (its readScene) into m; a key of another law set in the
// scene is an InputError (it would choose nothing).
void readContactLaw(const Scene& scene, ContactMaterial& m);

}  // namespace fbmr::dem
