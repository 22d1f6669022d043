// What every stage's checkpoint file shares (docs/stream.md, "Checkpoints"): the stream position
// it was saved at (/stream: attributes frames, mr_samples, mr_windows, checkpoints; see
// StreamPosition), the scene it belongs to (/scene), and the previous checkpoint kept beside it.
//
// Each save keeps the checkpoint it replaces as NAME.previous.h5. A publisher writes its
// checkpoint before it sends the checkpoint message, so a subscriber stopped at any moment holds
// the same checkpoint or the one before; a restart names the checkpoint all stages hold
// (--restart-checkpoint N) and each stage takes whichever of its two files is at N.
#pragma once

#include <cxxopts.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "common/h5.h"
#include "common/message.h"

namespace fbmr {

class Scene;
class StageEnv;

// Where a checkpoint was saved: at a checkpoint message (the point subscribers save their states
// at), or at the end of simulate's run, which no message announces: its position may lie after
// the last message, even inside an mr window (docs/stream.md, "Checkpoints").
enum class CheckpointPoint { message, endOfRun };

// /stream: the position's attributes, and end_of_run (1 for CheckpointPoint::endOfRun, else 0).
void writeStreamPosition(hid_t root, const StreamPosition& position, CheckpointPoint point = CheckpointPoint::message);
// The position stored in /stream; nullopt if the file has none (a checkpoint that predates it).
std::optional<StreamPosition> readStreamPosition(hid_t root, const std::string& path);
// Whether /stream marks the file (at `path`, for messages) as saved at the end of a run
// (end_of_run = 1; absent means a message's checkpoint).
bool isEndOfRunCheckpoint(hid_t root, const std::string& path);

// run.h5 -> run.previous.h5
std::string previousCheckpointPath(const std::string& path);
// Keeps the checkpoint now at out.path() as its previous one (a hard link, so that a checkpoint
// is on disk at every instant), then commits out under out.path(). An end-of-run checkpoint is
// never kept as the previous one: replacing it keeps the previous file, so that after a run ends
// (and after a rerun from its last message's checkpoint ends again) the checkpoint of the last
// message, where the subscribers' states are, is still on disk.
void commitCheckpoint(h5::OutputFile& out);

// The file to restart from: path, or its previous checkpoint if `checkpoint` is given and path
// is not at that checkpoint message (another number, or the end of its run: the message's
// checkpoint is then the previous file). InputError naming both files if neither is at it.
std::string chooseRestartFile(const std::string& path, std::optional<std::uint64_t> checkpoint,
                              const h5::FileFormat& format);
// The same from a stage's --restart and --restart-checkpoint options (empty without --restart).
std::string restartFileOf(const StageEnv& env, const h5::FileFormat& format);

// A saved state belongs to one scene: IoError naming the file and the first line in which the
// stored effective scene differs from this one.
void checkSameScene(hid_t root, const Scene& scene, const std::string& path);

// A subscribing stage's --checkpoint path (empty without it), checked before the stream
// (common/output_paths.h): not the --from recording, in a writable directory (exit 3 otherwise).
std::string checkpointPathOf(const StageEnv& env);

// --checkpoint, --restart and --restart-checkpoint of a subscribing stage (mrsim, average).
void addSubscriberCheckpointOptions(cxxopts::Options& options);
// "checkpoint 3 at t = 0.1 s" (the line tests and users wait for).
std::string checkpointLogLine(const StreamPosition& position, double time_s);
// Runs save() and returns checkpointLogLine plus what it cost ("...: FILE, 120 kB in 2.1 ms");
// with an empty path nothing is saved (a stage that only follows the checkpoints).
std::string timedCheckpoint(const StreamPosition& position, double time_s, const std::string& path,
                            const std::function<void()>& save);

}  // namespace fbmr
