// The set-up every trainer (PoseNet, DefNet and their adaptations) starts with: the thread
// count, the sequence's character, the selected frames and the run record's check. Kept apart
// from the loops so that the two trainers differ only in what they train.
// This header keeps torch out of its includes.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/sequence.h"
#include "model/character.h"

namespace deepcap {

// Sets torch's intra-op threads (`threads` > 0, else every core) and keeps freed heap for
// reuse; returns the count.
int StartTrainingThreads(int threads);
// The sequence's character with its landmark file.
Character LoadSequenceCharacter(const Sequence& sequence);
// The sequence's frame numbers chosen by `selection`, by number (core/frame_selection.h's
// SelectFrameNumbers: "800:900:10" on frames 800..999; empty: all); Error listing the valid
// numbers when it selects none or names a missing one.
std::vector<int> SelectSequenceFrames(const Sequence& sequence, const std::string& selection);
// Refuses a run folder whose run.json holds other options than `options` (Error naming it);
// returns whether the run is fresh (no checkpoint.pt yet).
bool CheckRunRecord(const std::string& run_dir, const nlohmann::json& options);

}  // namespace deepcap
