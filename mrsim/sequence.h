// The MR pulse sequence in effective form (docs/mr-sequence.md, "Default timeline"; paper eq 7-8).
//
// Times run from the excitation (t = 0). Gradients are *effective*: the 180° refocusing pulse is
// already folded in, so every value here enters the phase integral phi = gamma * int G . r dt
// with the sign written. Three independent gradient components drive the phase:
//   x     : read prephase (-G_read * (t_echo - t_read) / T_pe on the phase-encode interval) and
//           the readout (+G_read from t_read to the end of the window);
//   pe    : the phase-encode lobe on z for line index n = +1 (the lobe for line n is n times it);
//   flow  : the two sinusoidal flow lobes on z for G_flow = +1 T/m (shape only, unit amplitude).
// All lengths in m, times in s, gradients in T/m, phases in rad.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/choice.h"
#include "common/map_grid.h"
#include "common/slice_config.h"
#include "common/study.h"

namespace fbmr {
class Scene;
}

namespace fbmr::mr {

enum class SliceShape { gaussian, tophat };
enum class PhaseOrder { randomPermutation, randomUniform, sequential };
enum class Motion { integrated, frozen };  // mr.motion_during_sequence on / off

// The names of mr.slice and mr.phase_order (the schema's choices), also written into mrsim outputs.
inline constexpr ChoiceTable<SliceShape, 2> c_sliceShapeNames{
    {{"gaussian", SliceShape::gaussian}, {"tophat", SliceShape::tophat}}};
inline constexpr ChoiceTable<PhaseOrder, 3> c_phaseOrderNames{{{"random_permutation", PhaseOrder::randomPermutation},
                                                               {"random_uniform", PhaseOrder::randomUniform},
                                                               {"sequential", PhaseOrder::sequential}}};

// Every sequence and reconstruction parameter, read from the scene and validated once.
struct SequenceParams {
  MapGrid grid;  // nx readout samples, nz phase-encode lines
  double gamma_rad_s_T = 0.0;
  double window_s = 0.0, sampleInterval_s = 0.0, excitationInterval_s = 0.0;
  int averages = 0;
  PhaseOrder order = PhaseOrder::randomPermutation;
  std::uint64_t seed = 0;
  StudyMember study;  // which block of the averages * nz schedule is acquired
  SliceShape slice = SliceShape::gaussian;
  SliceConfig sliceGeometry;  // its centre and size ([slice], the same as average's)
  double slicePulse_s = 0.0;
  Motion motion = Motion::integrated;
  bool t2star = true;
  double t2star_s = 0.0;
  double flowGradient_T_m = 0.0;  // G_flow,max
  double flowLobe1Start_s = 0.0;
  double flowLobeDuration_s = 0.0;  // delta
  double flowSeparation_s = 0.0;    // Delta
  double phaseEncodeStart_s = 0.0, phaseEncodeDuration_s = 0.0;
  double readoutStart_s = 0.0, echoTime_s = 0.0, dwell_s = 0.0;
  double maskThreshold = 0.0, encodingWarnFraction = 0.0;
  double isocentreX_m = 0.0, isocentreZ_m = 0.0;
  double coilZMin_m = 0.0, coilZMax_m = 0.0;
  double jumpSpeed_m_s = 0.0;

  // Reads every mr.* key (and map.*, study.*); InputError naming the key for inconsistent timings.
  static SequenceParams fromScene(const Scene& scene);

  int samplesPerWindow() const noexcept;  // round(window / h) + 1
  // The study's whole schedule, averages * nz excitations, and this member's block of it.
  std::uint64_t scheduledExcitations() const noexcept {
    return static_cast<std::uint64_t>(averages) * static_cast<std::uint64_t>(grid.nz);
  }
  ScheduleShare share() const { return shareOf(scheduledExcitations(), study); }
  int echoIndex() const noexcept { return grid.nx / 2; }
  double fovX_m() const noexcept { return grid.nx * grid.pixelX_m; }
  double fovZ_m() const noexcept { return grid.nz * grid.pixelZ_m; }
  // t_j = t_echo + (j - nx/2) * t_d, s
  double readoutTime_s(int j) const noexcept { return echoTime_s + (j - echoIndex()) * dwell_s; }
  // G_read = 2 pi / (gamma t_d FOV_x), T/m: one dwell moves k_x by 1 / FOV_x
  double readGradient_T_m() const noexcept;
  // dG_pe = 2 pi / (gamma T_pe FOV_z), T/m: one line moves k_z by 1 / FOV_z
  double phaseEncodeStep_T_m() const noexcept;
  // -G_read (t_echo - t_read) / T_pe, T/m: puts k_x = 0 at the echo
  double prephaseGradient_T_m() const noexcept;
  double flowLobe2Start_s() const noexcept { return flowLobe1Start_s + flowSeparation_s; }
  // |v| at which the flow phase at G_flow,max reaches pi: pi^2 / (2 gamma G Delta delta), m/s
  double encodingLimit_m_s() const noexcept;
};

std::string phaseOrderName(PhaseOrder o);
std::string sliceShapeName(SliceShape s);

// Zeroth and first moments of a gradient over one interval [a, b]:
// i0 = int_a^b G dt (T s / m), i1 = int_a^b G(t) (t - a) dt (T s^2 / m).
struct Moments {
  double i0 = 0.0;
  double i1 = 0.0;
};

// A rectangular lobe of amplitude g_T_m on [t0, t1], moments over [a, b].
Moments rectMoments(double g_T_m, double t0_s, double t1_s, double a_s, double b_s) noexcept;
// A sine lobe g sin(pi (t - t0) / delta) on [t0, t0 + delta], moments over [a, b].
Moments sineLobeMoments(double g_T_m, double t0_s, double delta_s, double a_s, double b_s) noexcept;

// The three effective gradient components, moments over [a, b] (see the file comment).
Moments readMoments(const SequenceParams& p, double a_s, double b_s) noexcept;
Moments phaseEncodeMoments(const SequenceParams& p, double a_s, double b_s) noexcept;
Moments flowMoments(const SequenceParams& p, double a_s, double b_s) noexcept;

// Phase weights of one interval for one component: for a coordinate linear between the samples,
// r(t) = r_a + (r_b - r_a)(t - a)/h, the interval adds gamma * (r_a * I0 + (r_b - r_a) * I1/h)
// = r_a * alpha + r_b * beta (docs/mr-sequence.md, "Integrating the phase"), in rad/m.
struct PhaseWeights {
  double alpha = 0.0;
  double beta = 0.0;
};
PhaseWeights phaseWeights(const Moments& m, double gamma_rad_s_T, double h_s) noexcept;

// Everything a window needs, precomputed once per (sequence, sample layout).
struct WindowLayout {
  int samples = 0;  // instants per window, t = s * h, s = 0..samples-1
  double h_s = 0.0;
  // Per interval k (samples k -> k+1), k = 0..samples-2, rad/m (pe: per line index; flow: for +G)
  std::vector<PhaseWeights> x, pe, flow;
  std::vector<bool> active;  // any component non-zero in interval k
  // Readout sample j lies in interval readInterval[j]; readPartial[j] are the x weights of the
  // part of that interval before t_j (the whole interval when t_j is its end).
  std::vector<int> readInterval;
  std::vector<PhaseWeights> readPartial;
  int sliceInterval = 0;       // interval holding the 180° pulse
  double sliceFraction = 0.0;  // (t_pulse - t_k) / h, in [0, 1]
  // For frozen motion (phase of a particle at r0 moving at v): rad/m and rad s/m.
  std::vector<double> readPhasePerX;  // gamma int_0^{t_j} G_x dt, per readout sample
  double pePhasePerZ = 0.0;           // gamma int pe dt
  double flowPhasePerZ = 0.0;         // gamma G_flow int flow dt (= 0 for balanced lobes)
  double flowPhasePerVz = 0.0;        // gamma G_flow int flow * t dt

  static WindowLayout build(const SequenceParams& p);
};

}  // namespace fbmr::mr
