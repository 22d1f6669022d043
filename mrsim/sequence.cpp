#include "mrsim/sequence.h"

#include <algorithm>
#include <cmath>

#include "common/constants.h"
#include "common/errors.h"
#include "common/scene.h"

namespace fbmr::mr {

namespace {

void require(bool ok, const Scene& scene, const char* key, const std::string& what) {
  if (!ok) throw InputError(scene.where(key) + ": " + what);
}

void validate(const SequenceParams& p, const Scene& scene) {
  require(p.grid.nx % 2 == 0 && p.grid.nz % 2 == 0, scene, "map.nx",
          "map.nx and map.nz must be even (k = 0 at index n/2)");
  const double lastSample_s = (p.samplesPerWindow() - 1) * p.sampleInterval_s;
  const double firstRead_s = p.readoutTime_s(0);
  const double lastRead_s = p.readoutTime_s(p.grid.nx - 1);
  const double eps = 1e-9 * p.window_s;
  require(firstRead_s >= p.readoutStart_s - eps, scene, "mr.echo_time_s",
          "the first readout sample (echo - nx/2 * dwell) falls before mr.readout_start_s");
  require(lastRead_s <= lastSample_s + eps, scene, "mr.echo_time_s",
          "the last readout sample falls after the last position sample of the window");
  const double peEnd_s = p.phaseEncodeStart_s + p.phaseEncodeDuration_s;
  const double flowEnd_s = p.flowLobe2Start_s() + p.flowLobeDuration_s;
  require(peEnd_s <= firstRead_s + eps, scene, "mr.phase_encode_start_s",
          "the phase-encode lobe must end before the first readout sample");
  require(flowEnd_s <= firstRead_s + eps, scene, "mr.flow_separation_s",
          "flow lobe 2 must end before the first readout sample");
  require(p.flowSeparation_s >= p.flowLobeDuration_s, scene, "mr.flow_separation_s",
          "the flow lobes overlap (Delta < delta)");
  require(p.slicePulse_s <= lastSample_s, scene, "mr.slice_pulse_s", "the 180 pulse lies outside the window");
  require(p.coilZMax_m > p.coilZMin_m, scene, "mr.coil_z_max_m", "must be above mr.coil_z_min_m");
}

}  // namespace

std::string phaseOrderName(PhaseOrder o) { return nameOf(c_phaseOrderNames, o); }

std::string sliceShapeName(SliceShape s) { return nameOf(c_sliceShapeNames, s); }

SequenceParams SequenceParams::fromScene(const Scene& scene) {
  SequenceParams p;
  p.grid = MapGrid::fromScene(scene);
  p.gamma_rad_s_T = c_gyromagneticRatio_rad_s_T;
  p.window_s = scene.getDouble("mr.window_s");
  p.sampleInterval_s = scene.getDouble("mr.sample_interval_s");
  p.excitationInterval_s = scene.getDouble("mr.excitation_interval_s");
  p.averages = static_cast<int>(scene.getInt("mr.averages"));
  p.order = scene.getChoice("mr.phase_order", c_phaseOrderNames);
  p.seed = static_cast<std::uint64_t>(scene.getInt("mr.seed"));
  p.study = StudyMember::fromScene(scene);
  p.slice = scene.getChoice("mr.slice", c_sliceShapeNames);
  p.sliceGeometry = SliceConfig::fromScene(scene);
  p.slicePulse_s = scene.getDouble("mr.slice_pulse_s");
  p.motion = scene.getBool("mr.motion_during_sequence") ? Motion::integrated : Motion::frozen;
  p.t2star = scene.getBool("mr.t2star");
  p.t2star_s = scene.getDouble("mr.t2star_s");
  p.flowGradient_T_m = scene.getDouble("mr.flow_gradient_t_m");
  p.flowLobe1Start_s = scene.getDouble("mr.flow_lobe1_start_s");
  p.flowLobeDuration_s = scene.getDouble("mr.flow_lobe_duration_s");
  p.flowSeparation_s = scene.getDouble("mr.flow_separation_s");
  p.phaseEncodeStart_s = scene.getDouble("mr.phase_encode_start_s");
  p.phaseEncodeDuration_s = scene.getDouble("mr.phase_encode_duration_s");
  p.readoutStart_s = scene.getDouble("mr.readout_start_s");
  p.echoTime_s = scene.getDouble("mr.echo_time_s");
  p.dwell_s = scene.getDouble("mr.dwell_s");
  p.maskThreshold = scene.getDouble("mr.mask_threshold");
  p.encodingWarnFraction = scene.getDouble("mr.encoding_warn_fraction");
  p.isocentreX_m = scene.getDouble("mr.isocentre_x_m");
  p.isocentreZ_m = scene.getDouble("mr.isocentre_z_m");
  p.coilZMin_m = scene.getDouble("mr.coil_z_min_m");
  p.coilZMax_m = scene.getDouble("mr.coil_z_max_m");
  p.jumpSpeed_m_s = scene.getDouble("mr.jump_speed_m_s");
  validate(p, scene);
  return p;
}

int SequenceParams::samplesPerWindow() const noexcept {
  return static_cast<int>(std::lround(window_s / sampleInterval_s)) + 1;
}

double SequenceParams::readGradient_T_m() const noexcept { return 2.0 * c_pi / (gamma_rad_s_T * dwell_s * fovX_m()); }

double SequenceParams::phaseEncodeStep_T_m() const noexcept {
  return 2.0 * c_pi / (gamma_rad_s_T * phaseEncodeDuration_s * fovZ_m());
}

double SequenceParams::prephaseGradient_T_m() const noexcept {
  return -readGradient_T_m() * (echoTime_s - readoutStart_s) / phaseEncodeDuration_s;
}

double SequenceParams::encodingLimit_m_s() const noexcept {
  return c_pi * c_pi / (2.0 * gamma_rad_s_T * flowGradient_T_m * flowSeparation_s * flowLobeDuration_s);
}

Moments rectMoments(double g_T_m, double t0_s, double t1_s, double a_s, double b_s) noexcept {
  const double lo = std::max(a_s, t0_s), hi = std::min(b_s, t1_s);
  if (!(hi > lo)) return {};
  const double u = lo - a_s, w = hi - a_s;
  return {g_T_m * (hi - lo), 0.5 * g_T_m * (w - u) * (w + u)};
}

Moments sineLobeMoments(double g_T_m, double t0_s, double delta_s, double a_s, double b_s) noexcept {
  const double lo = std::max(a_s, t0_s), hi = std::min(b_s, t0_s + delta_s);
  if (!(hi > lo)) return {};
  const double omega = c_pi / delta_s;  // rad/s
  const double len = hi - lo;
  const double phi0 = omega * (lo - t0_s), phi1 = omega * (hi - t0_s), half = 0.5 * omega * len;
  // int_lo^hi sin(omega (t - t0)) dt = (cos phi0 - cos phi1) / omega, written without cancellation
  const double i0 = 2.0 * std::sin(phi0 + half) * std::sin(half) / omega;
  // int_lo^hi sin(omega (t - t0)) (t - lo) dt = -len cos(phi1)/omega + (sin phi1 - sin phi0)/omega^2
  const double i1lo = -len * std::cos(phi1) / omega + 2.0 * std::cos(phi0 + half) * std::sin(half) / (omega * omega);
  return {g_T_m * i0, g_T_m * (i1lo + (lo - a_s) * i0)};
}

namespace {
Moments operator+(Moments a, Moments b) noexcept { return {a.i0 + b.i0, a.i1 + b.i1}; }
}  // namespace

Moments readMoments(const SequenceParams& p, double a_s, double b_s) noexcept {
  const double peEnd = p.phaseEncodeStart_s + p.phaseEncodeDuration_s;
  return rectMoments(p.prephaseGradient_T_m(), p.phaseEncodeStart_s, peEnd, a_s, b_s) +
         rectMoments(p.readGradient_T_m(), p.readoutStart_s, p.window_s, a_s, b_s);
}

Moments phaseEncodeMoments(const SequenceParams& p, double a_s, double b_s) noexcept {
  return rectMoments(p.phaseEncodeStep_T_m(), p.phaseEncodeStart_s, p.phaseEncodeStart_s + p.phaseEncodeDuration_s, a_s,
                     b_s);
}

Moments flowMoments(const SequenceParams& p, double a_s, double b_s) noexcept {
  return sineLobeMoments(1.0, p.flowLobe1Start_s, p.flowLobeDuration_s, a_s, b_s) +
         sineLobeMoments(-1.0, p.flowLobe2Start_s(), p.flowLobeDuration_s, a_s, b_s);
}

PhaseWeights phaseWeights(const Moments& m, double gamma_rad_s_T, double h_s) noexcept {
  const double beta = gamma_rad_s_T * m.i1 / h_s;
  return {gamma_rad_s_T * m.i0 - beta, beta};
}

WindowLayout WindowLayout::build(const SequenceParams& p) {
  WindowLayout w;
  w.samples = p.samplesPerWindow();
  w.h_s = p.sampleInterval_s;
  const double g = p.gamma_rad_s_T, h = w.h_s;
  const int intervals = w.samples - 1;
  double readTotal = 0.0;
  std::vector<double> readCumulative(static_cast<std::size_t>(intervals) + 1, 0.0);  // int_0^{k h} G_x
  for (int k = 0; k < intervals; ++k) {
    const double a = k * h, b = (k + 1) * h;
    const Moments mx = readMoments(p, a, b), mp = phaseEncodeMoments(p, a, b), mf = flowMoments(p, a, b);
    w.x.push_back(phaseWeights(mx, g, h));
    w.pe.push_back(phaseWeights(mp, g, h));
    Moments mfg{mf.i0 * p.flowGradient_T_m, mf.i1 * p.flowGradient_T_m};
    w.flow.push_back(phaseWeights(mfg, g, h));
    w.active.push_back(mx.i0 != 0.0 || mx.i1 != 0.0 || mp.i0 != 0.0 || mp.i1 != 0.0 || mf.i0 != 0.0 || mf.i1 != 0.0);
    w.pePhasePerZ += g * mp.i0;
    w.flowPhasePerZ += g * mfg.i0;
    w.flowPhasePerVz += g * (mfg.i0 * a + mfg.i1);
    readTotal += mx.i0;
    readCumulative[static_cast<std::size_t>(k) + 1] = readTotal;
  }
  for (int j = 0; j < p.grid.nx; ++j) {
    const double t = p.readoutTime_s(j), u = t / h;
    const double r = std::round(u);
    const bool onSample = std::abs(u - r) < 1e-6;
    const int k = std::clamp(onSample ? static_cast<int>(r) - 1 : static_cast<int>(std::floor(u)), 0, intervals - 1);
    const double end = onSample ? (k + 1) * h : t;
    const Moments part = readMoments(p, k * h, end);
    w.readInterval.push_back(k);
    w.readPartial.push_back(phaseWeights(part, g, h));
    w.readPhasePerX.push_back(g * (readCumulative[static_cast<std::size_t>(k)] + part.i0));
  }
  const double us = p.slicePulse_s / h;
  w.sliceInterval = std::clamp(static_cast<int>(std::floor(us)), 0, intervals - 1);
  w.sliceFraction = std::clamp(us - w.sliceInterval, 0.0, 1.0);
  return w;
}

}  // namespace fbmr::mr
