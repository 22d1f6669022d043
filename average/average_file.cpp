#include "average/average_file.h"

#include <algorithm>

#include "common/errors.h"
#include "common/map_file.h"

namespace fbmr {

void writeAverages(h5::OutputFile& out, const Scene& scene, const Provenance& provenance, const MapGrid& grid,
                   const SliceConfig& slice, const AverageSums& sums, const StudyRecord& study) {
  writeMapFileHeader(out.root());
  writeSceneAndProvenance(out.root(), scene, provenance);
  writeStudyRecord(out.root(), study);
  MapWriter writer(out.root(), grid);
  for (const auto& m : mapsFromSums(grid, slice, sums)) writer.write(m);
  h5::writeAttribute(writer.group(), "frames", static_cast<std::int64_t>(sums.frames));
  h5::writeAttribute(writer.group(), "particle_frames_outside_grid", static_cast<std::int64_t>(sums.outsideGrid));
}

namespace {

AveragingMethod averagingMethod(const std::string& path, const std::string& name) {
  const auto& reg = averagingMethodRegistry();
  const auto it = std::find_if(reg.begin(), reg.end(), [&](const auto& e) { return e.name == name; });
  if (it == reg.end())
    throw IoError(path + ": map '" + name + "' is not one of average's methods (not an average output file)");
  return it->method;
}

}  // namespace

StoredAverages readAverages(const std::string& path) {
  StoredAverages s;
  {
    h5::Handle file = h5::openFormatted(path, c_mapFormat);
    s.sceneToml = readSceneToml(file.get(), path);
    s.study = readStudyRecord(file.get(), path);
    h5::Handle maps = h5::openGroup(file.get(), "maps", path);
    s.sums.frames = static_cast<std::uint64_t>(h5::readIntAttribute(maps.get(), "frames", path + ": /maps"));
    s.sums.outsideGrid =
        static_cast<std::uint64_t>(h5::readIntAttribute(maps.get(), "particle_frames_outside_grid", path + ": /maps"));
  }
  s.slice = SliceConfig::fromScene(Scene::fromString(s.sceneToml, path + ":/scene"));
  std::vector<std::pair<AveragingMethod, VelocityMap>> maps;
  for (const auto& name : listMaps(path)) maps.emplace_back(averagingMethod(path, name), readMap(path, name));
  std::sort(maps.begin(), maps.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (maps.empty()) throw IoError(path + ": /maps holds no map");
  s.grid = maps.front().second.grid;
  for (auto& [method, map] : maps) {
    if (map.weightedSum.empty())
      throw IoError(path + ": /maps/" + map.method +
                    " has no weighted_sum (written before maps could merge; rerun average)");
    s.sums.methods.push_back({method, std::move(map.weightedSum), std::move(map.weight)});
  }
  return s;
}

}  // namespace fbmr
