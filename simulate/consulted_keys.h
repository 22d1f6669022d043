// simulate --list-read-keys (docs/stream.md, "Analyses that share a stream"): sets the run up
// exactly as it would run (scene, state file, --restart, gas), then prints what it asked the
// scene, one line each (Scene::consulted), and exits without a step or an output. Every scene
// read of a run happens in this setup: the time loops get no Scene (run_dem_loop, the kinematic
// loop only stores the effective scene in checkpoints), so the list is all the run depends on.
// Two scenes that give the same answers to those questions make the same stream.
#pragma once

#include <cxxopts.hpp>

#include "common/scene.h"
#include "common/stage.h"

namespace fbmr {

void addListReadKeysOption(cxxopts::Options& options);
// InputError if --list-read-keys comes with an option that writes (--publish, --record,
// --checkpoint, --pack): the listing runs nothing and writes nothing.
void refuseOutputsWithListReadKeys(const StageEnv& env);
// With --list-read-keys: prints the scene's consulted questions on stdout and returns true (the
// caller returns before its time loop); otherwise false.
bool listReadKeysInstead(const StageEnv& env, const Scene& scene);

}  // namespace fbmr
