// The time loop of a DEM run (simulate/run_dem.cpp sets it up): steps, scheduled events, frame
// diagnostics, checkpoints and progress lines.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/progress.h"
#include "common/stage.h"
#include "simulate/coupling/fluid_coupling.h"
#include "simulate/dem/checkpoint_part.h"
#include "simulate/dem/dem_system.h"
#include "simulate/frame_fields.h"
#include "simulate/output/frame_diagnostics.h"
#include "simulate/output/output_schedule.h"
#include "simulate/output/step_trigger.h"
#include "simulate/stage_outputs.h"

namespace fbmr {

// The steps of a run and when it checkpoints, from the scene, the schedule and the command line.
struct DemRunPlan {
  std::uint64_t firstStep = 0, lastStep = 0;
  std::string checkpointPath;   // --checkpoint; empty: none
  StepTrigger checkpointEvery;  // --checkpoint-interval-s in steps (at least 1); never without it
  double settle_s = 0.0;        // run.settle_s: the summary's means start there
};

// Running means of the gas diagnostics over the output period (for the end-of-run summary).
struct GasAverages {
  double pressureDrop_pa = 0.0, inletMassFlow_kg_s = 0.0;
  std::uint64_t samples = 0;
  AxialForceSums forces;
  void add(const coupling::FluidCoupling& c, const dem::ParticleForceTotals& f) {
    pressureDrop_pa += c.diagnostics().bedPressureDrop_pa;
    inletMassFlow_kg_s += c.gas().diagnostics().inletMassFlow_kg_s;
    forces.add(f);
    ++samples;
  }
};

// The time loop of one DEM run: steps to each scheduled event and emits it; at a frame, its
// fields and its /diagnostics row. Checkpoints and progress lines fall on the steps their
// triggers name; a checkpoint at step k precedes the events of step k, as a restart expects.
// As a CheckpointPart it saves and restores its sums between outputs (the means of the frame under
// way and of the end-of-run summary), so that a restart between two frames records the frame an
// uninterrupted run records.
class DemRunLoop final : public dem::CheckpointPart {
 public:
  using SaveCheckpoint = std::function<void(const StreamPosition&)>;
  DemRunLoop(StageEnv& env, dem::DemSystem& sys, coupling::FluidCoupling* gas, StageOutputs& out,
             FrameFieldRecorder* frameFields, const DemRunPlan& plan, double bedRadius_m, SaveCheckpoint save);

  // Throws what a step or an output throws; the caller aborts the outputs.
  void run(OutputSchedule& schedule, ResumedStream& resumed);
  // The stream position the final checkpoint holds: before the events of the last step where
  // those were sent (a restart at step k sends them again), else the stream's end.
  StreamPosition finalCheckpointPosition() const {
    return firstEventStep_ == sys_.state().step ? beforeStepEvents_ : out_.stream.position();
  }
  ProgressReporter& progress() noexcept { return progress_; }
  const GasAverages& gasAverages() const noexcept { return averages_; }
  void saveCheckpoint(hid_t group) const override;
  void restoreCheckpoint(hid_t group, const std::string& file) override;

 private:
  void advanceTo(std::uint64_t target);
  void afterStep();
  void reportProgress();
  void emit(const OutputEvent& e, const OutputSchedule& schedule, std::uint64_t step);
  void recordDiagnostics();

  StageEnv& env_;
  dem::DemSystem& sys_;
  coupling::FluidCoupling* gas_;
  StageOutputs& out_;
  FrameFieldRecorder* frameFields_;
  const DemRunPlan& plan_;
  double bedRadius_m_;
  SaveCheckpoint save_;
  DeferredStepTrigger checkpoints_;
  StepTrigger progressLines_;
  ProgressReporter progress_;
  GasAverages averages_;
  AxialForceSums frameForces_;  // since the previous frame
  std::vector<double> position_, velocity_, radius_;
  std::uint64_t firstEventStep_ = ~std::uint64_t{0};  // the step whose events were sent last
  StreamPosition beforeStepEvents_;                   // the stream's position before them
};

}  // namespace fbmr
