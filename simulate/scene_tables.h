// The scene tables whose keys simulate reads (the other tables, [mr], [map], [slice] and
// [study], are read in full by mrsim and average), for the report of keys a run leaves unread
// (StageEnv::warnUnreadSceneKeys).
#pragma once

#include <string>
#include <vector>

namespace fbmr {

inline const std::vector<std::string> c_simulateRunTables = {
    "bed", "particles", "motion", "contact", "walls", "gravity", "fluid", "integration", "run", "output"};
// simulate --pack: the bed, its particles and the laws it settles with.
inline const std::vector<std::string> c_simulatePackTables = {"bed", "particles", "contact", "walls", "packing"};
// Keys that say how `simulate --pack` makes the bed a DEM run then starts from (particles.from_file):
// one scene serves both commands, so the run does not report them.
inline const std::vector<std::string> c_packingInputKeys = {"particles.seed", "particles.diameter_spread"};

}  // namespace fbmr
