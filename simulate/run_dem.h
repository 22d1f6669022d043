// simulate on a DEM scene (simulate/dem/): the packing command and the time loop with outputs,
// diagnostics, checkpoints and restarts.
#pragma once

#include "common/scene.h"
#include "common/stage.h"

namespace fbmr {

void addDemOptions(cxxopts::Options& options);
void runDem(StageEnv& env, const Scene& scene);
void runPacking(StageEnv& env, const Scene& scene, const std::string& outPath);

}  // namespace fbmr
