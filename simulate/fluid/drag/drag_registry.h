// The drag laws a scene can name (fluid.drag), in one visible map filled in
// register_drag_laws.cpp (docs/style.md practice 4). To add a law: write its F(eps, Re) in
// drag_laws.h/.cpp, add one line to the map, and add the name to fluid.drag's choices in
// common/scene_schema.cpp.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <string_view>

#include "simulate/fluid/drag/drag_laws.h"

namespace fbmr {
class Scene;
}

namespace fbmr::fluid {

struct DragLaw {
  std::string_view name;          // the scene value of fluid.drag
  DragCoefficientFn coefficient;  // F(eps, Re), docs/physics.md 4.1 normalisation
  std::string_view reference;     // equation and source, for logs and output attributes
};

using DragLawRegistry = std::map<std::string, DragLaw, std::less<>>;

// Every registered law, keyed by name.
const DragLawRegistry& dragLaws();
// The law of that name; an unknown name is an InputError listing the known ones.
const DragLaw& findDragLaw(std::string_view name);
// The law named by the scene key fluid.drag.
const DragLaw& dragLawFromScene(const Scene& scene);

}  // namespace fbmr::fluid
