#include "simulate/simulate_stage.h"

#include <iostream>

#include "common/errors.h"
#include "common/transport.h"
#include "simulate/consulted_keys.h"
#include "simulate/run_dem.h"
#include "simulate/run_kinematic.h"
#include "simulate/stage_outputs.h"

namespace fbmr {

namespace {

void addOptions(cxxopts::Options& o) {
  addOutputOptions(o);
  addDemOptions(o);
  addListReadKeysOption(o);
}

enum class MotionKind { dem, kinematic };
constexpr ChoiceTable<MotionKind, 2> c_motionKindNames{
    {{"dem", MotionKind::dem}, {"kinematic", MotionKind::kinematic}}};

void run(StageEnv& env) {
  if (env.args().count("make-keys")) {
    const std::string dir = env.args()["make-keys"].as<std::string>();
    makeStreamKeys(dir);
    std::cout << "simulate: made the stream keys in " << dir << " (copy the directory to every host of the study; "
              << "give --keys " << dir << " to simulate, mrsim and average)" << std::endl;
    return;
  }
  refuseOutputsWithListReadKeys(env);
  const Scene scene = env.loadScene();
  const MotionKind kind = scene.getChoice("motion.kind", c_motionKindNames);
  if (env.args().count("pack")) {
    if (kind != MotionKind::dem) throw InputError(scene.where("motion.kind") + ": --pack needs a dem scene");
    runPacking(env, scene, env.args()["pack"].as<std::string>());
    return;
  }
  if (kind == MotionKind::kinematic) {
    runKinematic(env, scene);
    return;
  }
  runDem(env, scene);
}

}  // namespace

StageDefinition simulateStage() {
  StageDefinition d;
  d.name = "simulate";
  d.description = "DEM-CFD or prescribed-motion simulation of the bed; publishes and records snapshots";
  d.addOptions = addOptions;
  d.run = run;
  d.usesThreads = true;
  d.inputFileOptions = {"restart"};
  return d;
}

}  // namespace fbmr
