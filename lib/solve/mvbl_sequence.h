// MVBL over a sequence's frames into an output folder (solve/mvbl_output.h), resumable: every
// fitted frame is appended to OUT/mvbl_progress.jsonl (solve/mvbl_progress.h) and a rerun of the
// same request continues after the last complete line, with the same outputs as an uninterrupted
// run. The progress file is removed once the outputs are written.
#pragma once

#include <ostream>
#include <string>

#include "io/sequence.h"
#include "model/character.h"
#include "model/embedded_graph.h"
#include "solve/frame_observations_io.h"
#include "solve/mvbl.h"
#include "solve/mvbl_init.h"
#include "solve/mvbl_progress.h"

namespace deepcap {

struct MvblSequenceRun {
  std::string out;                  // output folder
  MvblRequest request;              // its frames are fitted in order; it heads the progress
  ObservationRequest observations;  // what each frame reads besides the keypoints
  bool resume = true;               // false: start over, ignoring an earlier progress file
  int stop_after_frames = -1;       // testing: stop after fitting this many (-1: never)
  // Learned initialisation (solve/mvbl_init.h): every frame starts from its entry here, which
  // must hold each of the request's frames; null: from the previous frame's solution.
  const MvblStarts* starts = nullptr;
};

// Fits the frames of `run` with one solver (each frame from the previous one's solution).
// Returns true once the outputs are written, false when stopped by stop_after_frames (the
// progress file kept). Writes "mvbl: ..." progress lines to `log` when not null. Throws Error
// for another request's progress file and for bad input files.
bool FitMvblSequence(const Sequence& sequence, const Character& character,
                     const EmbeddedGraph* graph, const MvblOptions& options,
                     const MvblSequenceRun& run, std::ostream* log);

}  // namespace deepcap
