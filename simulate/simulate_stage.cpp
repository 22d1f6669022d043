#include "simulate/simulate_stage.h"

#include <omp.h>

#include <iostream>

#include "common/errors.h"
#include "simulate/run_dem.h"
#include "simulate/run_kinematic.h"
#include "simulate/stage_outputs.h"
#include "common/transport.h"

namespace fbmr {

namespace {

void addOptions(cxxopts::Options& o) {
  addOutputOptions(o);
  addDemOptions(o);
  o.add_options()("threads", "OpenMP threads (default: all cores)", cxxopts::value<int>()->default_value("0"));
}

void run(StageEnv& env) {
  if (env.args().count("make-keys")) {
    const std::string dir = env.args()["make-keys"].as<std::string>();
    makeStreamKeys(dir);
    std::cout << "simulate: made the stream keys in " << dir << " (copy the directory to every host of the study; "
              << "give --keys " << dir << " to simulate, mrsim and average)" << std::endl;
    return;
  }
  const Scene scene = env.loadScene();
  if (const int threads = env.args()["threads"].as<int>(); threads > 0) omp_set_num_threads(threads);
  const std::string kind = scene.getString("motion.kind");
  if (env.args().count("pack")) {
    if (kind != "dem") throw InputError(scene.where("motion.kind") + ": --pack needs a dem scene");
    runPacking(env, scene, env.args()["pack"].as<std::string>());
    return;
  }
  if (kind == "kinematic") {
    runKinematic(env, scene);
    return;
  }
  runDem(env, scene);
}

}  // namespace

StageDefinition simulateStage() {
  return {"simulate", "DEM-CFD or prescribed-motion simulation of the bed; publishes and records snapshots", true,
          addOptions, run};
}

}  // namespace fbmr
