#include "mrsim/mr_file.h"

#include <variant>

#include "common/errors.h"
#include "common/h5.h"
#include "common/map_file.h"

namespace fbmr::mr {

std::vector<SequenceAttribute> sequenceAttributes(const SequenceParams& p) {
  const auto i64 = [](auto v) { return static_cast<std::int64_t>(v); };
  // acquired: fixed by the acquisition (false: the reconstruction's, see --reconstruct).
  return {
      {"gamma_rad_s_t", p.gamma_rad_s_T, true},
      {"window_s", p.window_s, true},
      {"sample_interval_s", p.sampleInterval_s, true},
      {"samples_per_window", i64(p.samplesPerWindow()), true},
      {"excitation_interval_s", p.excitationInterval_s, true},
      {"averages", i64(p.averages), true},
      {"phase_order", phaseOrderName(p.order), true},
      {"seed", i64(p.seed), true},
      {"slice", sliceShapeName(p.slice), true},
      {"slice_sigma_m", p.sliceGeometry.gaussianSigma_m, true},
      {"slice_halfwidth_m", p.sliceGeometry.tophatHalfwidth_m, true},
      {"slice_centre_y_m", p.sliceGeometry.centreY_m, true},
      {"slice_pulse_s", p.slicePulse_s, true},
      {"motion_during_sequence", i64(p.motion == Motion::integrated), true},
      {"t2star", i64(p.t2star), false},
      {"t2star_s", p.t2star_s, false},
      {"flow_gradient_t_m", p.flowGradient_T_m, true},
      {"flow_lobe1_start_s", p.flowLobe1Start_s, true},
      {"flow_lobe_duration_s", p.flowLobeDuration_s, true},
      {"flow_separation_s", p.flowSeparation_s, true},
      {"phase_encode_start_s", p.phaseEncodeStart_s, true},
      {"phase_encode_duration_s", p.phaseEncodeDuration_s, true},
      {"phase_encode_step_t_m", p.phaseEncodeStep_T_m(), true},
      {"read_gradient_t_m", p.readGradient_T_m(), true},
      {"prephase_gradient_t_m", p.prephaseGradient_T_m(), true},
      {"readout_start_s", p.readoutStart_s, true},
      {"echo_time_s", p.echoTime_s, true},
      {"dwell_s", p.dwell_s, true},
      {"fov_x_m", p.fovX_m(), true},
      {"fov_z_m", p.fovZ_m(), true},
      {"mask_threshold", p.maskThreshold, false},
      {"encoding_warn_fraction", p.encodingWarnFraction, false},
      {"encoding_limit_m_s", p.encodingLimit_m_s(), true},
      {"isocentre_x_m", p.isocentreX_m, true},
      {"isocentre_z_m", p.isocentreZ_m, true},
      {"coil_z_min_m", p.coilZMin_m, true},
      {"coil_z_max_m", p.coilZMax_m, true},
      {"jump_speed_m_s", p.jumpSpeed_m_s, true},
      {"study_members", i64(p.study.members), true},
  };
}

namespace {

using Dims = std::vector<hsize_t>;

void writeParameters(hid_t g, const SequenceParams& p) {
  for (const auto& a : sequenceAttributes(p))
    std::visit([&](const auto& v) { h5::writeAttribute(g, a.name, v); }, a.value);
}

void writeCounts(hid_t g, std::uint64_t scheduled, const AcquisitionStats& s, const Reconstruction& r) {
  const auto i64 = [](auto v) { return static_cast<std::int64_t>(v); };
  h5::writeAttribute(g, "excitations", i64(s.excitations));
  h5::writeAttribute(g, "scheduled_excitations", i64(scheduled));
  h5::writeAttribute(g, "particle_excitations", i64(s.particleExcitations));
  h5::writeAttribute(g, "contributing", i64(s.contributing));
  h5::writeAttribute(g, "dropped_jump", i64(s.droppedJump));
  h5::writeAttribute(g, "dropped_coil_crossing", i64(s.droppedCoilCrossing));
  h5::writeAttribute(g, "outside_coil", i64(s.outsideCoil));
  h5::writeAttribute(g, "particle_intervals", i64(s.particleIntervals));
  h5::writeAttribute(g, "defined_pixels", r.definedPixels);
  h5::writeAttribute(g, "near_limit_pixels", r.nearLimitPixels);
  h5::writeAttribute(g, "aliased_pixels", r.aliasedPixels);
  h5::writeAttribute(g, "unvisited_lines", r.unvisitedLines);
  h5::writeAttribute(g, "max_magnitude_m3", r.maxMagnitude);
}

VelocityMap velocityMap(const SequenceParams& p, const Reconstruction& r) {
  VelocityMap map;
  map.method = c_mrMethod;
  map.grid = p.grid;
  map.velocity_m_s = r.velocity_m_s;
  map.weight = r.magnitude;
  map.weightMeaning = "magnitude |I_0| of the zero-flow image (slice- and volume-weighted signal)";
  map.weightUnits = "m^3";
  map.parameters = {{"encoding_limit_m_s", r.encodingLimit_m_s},
                    {"near_limit_pixels", static_cast<double>(r.nearLimitPixels)},
                    {"aliased_pixels", static_cast<double>(r.aliasedPixels)},
                    {"defined_pixels", static_cast<double>(r.definedPixels)},
                    {"mask_threshold", p.maskThreshold}};
  map.textParameters = {{"phase_order", phaseOrderName(p.order)}, {"slice", sliceShapeName(p.slice)}};
  return map;
}

// The axes of /mr (docs/formats.md, "Dimensions"): k-space [flow][line][readout sample], line l
// holding phase-encode step l - nz/2; the images on the map grid's x and z.
void writeDimensionScales(hid_t g, const MapGrid& grid, const KSpace& k) {
  h5::makeDimensionScale(g, "flow_gradient_t_m");
  h5::writeIndexScale(g, "phase_encode_step", static_cast<hsize_t>(k.nz), -static_cast<std::int64_t>(k.nz / 2));
  h5::writeIndexScale(g, "readout_sample", static_cast<hsize_t>(k.nx));
  for (const char* cube : {"kspace_re", "kspace_im"})
    h5::attachDimensionScales(g, cube, {"flow_gradient_t_m", "phase_encode_step", "readout_sample"});
  h5::attachDimensionScales(g, "line_visits", {"phase_encode_step"});
  writeGridScales(g, grid);
  for (const char* image :
       {"magnitude", "phase_plus", "phase_minus", "aliased_fraction", "signal_weight", "aliased_weight"})
    attachGridScales(g, image);
}
}  // namespace

void writeResult(h5::OutputFile& file, const Scene& scene, const Provenance& provenance, const SequenceParams& params,
                 const StudyRecord& study, const KSpace& k, const AcquisitionStats& stats, const Reconstruction& r) {
  const hid_t root = file.root();
  writeMapFileHeader(root);
  writeSceneAndProvenance(root, scene, provenance);
  writeStudyRecord(root, study);
  MapWriter(root, params.grid).write(velocityMap(params, r));
  h5::Handle g = h5::createGroup(root, "mr");
  writeParameters(g.get(), params);
  writeCounts(g.get(), params.scheduledExcitations(), stats, r);
  const Dims cube{c_flowCount, static_cast<hsize_t>(k.nz), static_cast<hsize_t>(k.nx)};
  const Dims image{static_cast<hsize_t>(params.grid.nz), static_cast<hsize_t>(params.grid.nx)};
  h5::writeDoubles(g.get(), "kspace_re", cube, k.re.data(), "m^3");
  h5::writeDoubles(g.get(), "kspace_im", cube, k.im.data(), "m^3");
  h5::writeInts(g.get(), "line_visits", {static_cast<hsize_t>(k.nz)}, k.visits.data(), "1");
  h5::writeDoubles(g.get(), "flow_gradient_t_m", {c_flowCount}, k.flowGradient_T_m.data(), "T/m");
  h5::writeDoubles(g.get(), "magnitude", image, r.magnitude.data(), "m^3");
  h5::writeDoubles(g.get(), "phase_plus", image, r.phasePlus_rad.data(), "rad");
  h5::writeDoubles(g.get(), "phase_minus", image, r.phaseMinus_rad.data(), "rad");
  h5::writeDoubles(g.get(), "aliased_fraction", image, r.aliasedFraction.data(), "1");
  std::vector<double> zeros(params.grid.pixelCount(), 0.0);
  const auto& sw = stats.signalWeight.empty() ? zeros : stats.signalWeight;
  const auto& aw = stats.aliasedWeight.empty() ? zeros : stats.aliasedWeight;
  h5::writeDoubles(g.get(), "signal_weight", image, sw.data(), "m^3");
  h5::writeDoubles(g.get(), "aliased_weight", image, aw.data(), "m^3");
  writeDimensionScales(g.get(), params.grid, k);
  g = h5::Handle();
  file.commit();
}

StoredAcquisition readAcquisition(const std::string& path) {
  h5::Handle file = h5::openForReading(path);
  const hid_t root = file.get();
  if (!h5::exists(root, "mr")) throw IoError(path + ": no /mr group (not an mrsim output file)");
  StoredAcquisition s;
  s.sceneToml = readSceneToml(root, path);
  s.study = readStudyRecord(root, path);
  h5::Handle g = h5::openGroup(root, "mr", path);
  const auto shape = h5::shapeOf(g.get(), "kspace_re", path);
  if (shape.size() != 3 || shape[0] != c_flowCount || h5::shapeOf(g.get(), "kspace_im", path) != shape)
    throw IoError(path + ": /mr/kspace_re and kspace_im must both be (3, nz, nx)");
  const auto flows = h5::readDoubles(g.get(), "flow_gradient_t_m", path);
  if (flows.size() != c_flowCount) throw IoError(path + ": /mr/flow_gradient_t_m must hold 3 values");
  s.kspace = KSpace(static_cast<int>(shape[2]), static_cast<int>(shape[1]), flows[2]);
  s.kspace.re = h5::readDoubles(g.get(), "kspace_re", path);
  s.kspace.im = h5::readDoubles(g.get(), "kspace_im", path);
  s.kspace.visits = h5::readInts(g.get(), "line_visits", path);
  if (s.kspace.visits.size() != shape[1]) throw IoError(path + ": /mr/line_visits must hold nz values");
  s.stats.signalWeight = h5::readDoubles(g.get(), "signal_weight", path);
  s.stats.aliasedWeight = h5::readDoubles(g.get(), "aliased_weight", path);
  const std::string where = path + ": /mr";
  const auto u64 = [&](const char* name) {
    return static_cast<std::uint64_t>(h5::readIntAttribute(g.get(), name, where));
  };
  s.stats.excitations = u64("excitations");
  s.stats.particleExcitations = u64("particle_excitations");
  s.stats.contributing = u64("contributing");
  s.stats.droppedJump = u64("dropped_jump");
  s.stats.droppedCoilCrossing = u64("dropped_coil_crossing");
  s.stats.outsideCoil = u64("outside_coil");
  s.stats.particleIntervals = u64("particle_intervals");
  return s;
}

void checkAcquisition(const StoredAcquisition& s, const SequenceParams& p, const std::string& path) {
  if (s.kspace.nx != p.grid.nx || s.kspace.nz != p.grid.nz || s.stats.signalWeight.size() != p.grid.pixelCount() ||
      s.stats.aliasedWeight.size() != p.grid.pixelCount())
    throw IoError(path + ": stored k-space is " + std::to_string(s.kspace.nz) + " x " + std::to_string(s.kspace.nx) +
                  ", the stored scene's grid is " + p.grid.describe());
  if (s.kspace.flowGradient_T_m[2] != p.flowGradient_T_m)
    throw IoError(path + ": stored flow gradient differs from the scene's mr.flow_gradient_t_m");
}

}  // namespace fbmr::mr
