// The one place that maps a drag-law name to its function (drag_registry.h).
#include "common/errors.h"
#include "common/scene.h"
#include "simulate/fluid/drag/drag_registry.h"

namespace fbmr::fluid {

const DragLawRegistry& dragLaws() {
  static const DragLawRegistry laws = {
      {"beetstra",
       {"beetstra", &beetstraDrag, "Beetstra, van der Hoef & Kuipers (2007), monodisperse; docs/physics.md 4.1"}},
      {"wen_yu", {"wen_yu", &wenYuDrag, "Wen & Yu (1966) as in Gidaspow (1994); docs/physics.md 4.2"}},
      {"ergun_wen_yu",
       {"ergun_wen_yu", &gidaspowBlendedDrag,
        "Gidaspow (1994) Ergun / Wen-Yu, smoothstep blend over eps in [0.78, 0.82]; docs/physics.md 4.2"}},
  };
  return laws;
}

const DragLaw& findDragLaw(std::string_view name) {
  const DragLawRegistry& laws = dragLaws();
  const auto it = laws.find(name);
  if (it != laws.end()) return it->second;
  std::string known;
  for (const auto& [key, law] : laws) known += (known.empty() ? "" : ", ") + key;
  throw InputError("unknown drag law '" + std::string(name) + "' (known: " + known + ")");
}

const DragLaw& dragLawFromScene(const Scene& scene) {
  const std::string name = scene.getString("fluid.drag");
  try {
    return findDragLaw(name);
  } catch (const InputError& e) {
    throw InputError(scene.where("fluid.drag") + ": " + e.what());
  }
}

}  // namespace fbmr::fluid
