#include "solve/mvbl_sequence.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>

#include "core/error.h"
#include "core/stopwatch.h"
#include "solve/mvbl_output.h"

namespace deepcap {

bool FitMvblSequence(const Sequence& sequence, const Character& character,
                     const EmbeddedGraph* graph, const MvblOptions& options,
                     const MvblSequenceRun& run, std::ostream* log) {
  const std::vector<int>& frames = run.request.frames;
  MvblSolver solver(character, graph, sequence.rig(), options);
  MvblOutputs outputs;
  outputs.motion.fps = sequence.info().fps;
  outputs.deformation.num_nodes = graph ? graph->NumNodes() : 0;
  std::unique_ptr<MvblFrameResult> previous;
  auto record = [&](int frame, const MvblFrameResult& result, const nlohmann::json& report) {
    outputs.AddFrame(frame, result, report, character.landmarks, solver.Landmarks(result),
                     solver.Surface(result));
    previous = std::make_unique<MvblFrameResult>(result);
  };
  char line[160];

  std::filesystem::create_directories(run.out);
  const std::string progress_path = MvblProgressPath(run.out);
  const nlohmann::json header = MvblProgressHeader(run.request);
  size_t resumed = 0;
  if (run.resume) {
    for (const MvblProgressFrame& done : ReadMvblProgress(progress_path, header)) {
      record(done.frame, done.result, done.report);
      ++resumed;
    }
    if (resumed > 0 && log) *log << "mvbl: resuming after " << resumed << " fitted frames\n";
  }
  MvblProgressWriter progress(progress_path, header, /*append=*/resumed > 0);

  // The next frame's observations (masks decoded, distance transforms) are read on a second
  // thread while this frame is solved: on 2 cores that reading is as long as the solve.
  const auto read = [&](int frame) {
    return ReadFrameObservations(sequence, frame, character.landmarks, run.observations);
  };
  std::future<FrameObservations> next;
  if (resumed < frames.size()) next = std::async(std::launch::async, read, frames[resumed]);
  const auto start = std::chrono::steady_clock::now();
  for (size_t k = resumed; k < frames.size(); ++k) {
    if (run.stop_after_frames >= 0 && k - resumed == static_cast<size_t>(run.stop_after_frames))
      return false;
    const int frame = frames[k];
    const FrameObservations observations = next.get();
    if (k + 1 < frames.size()) next = std::async(std::launch::async, read, frames[k + 1]);
    const MvblFrameResult* init = nullptr;
    if (run.starts) {
      const auto it = run.starts->frames.find(frame);
      if (it == run.starts->frames.end())
        throw Error("mvbl: the initialisation has no frame " + std::to_string(frame));
      init = &it->second;
    }
    const MvblFrameResult result = solver.SolveFrame(observations, previous.get(), init);
    const nlohmann::json report = MvblFrameReport(result);
    progress.Write({frame, result, report});
    record(frame, result, report);
    const double seconds = SecondsSince(start);
    const size_t fitted = k + 1 - resumed;
    std::snprintf(line, sizeof(line), "mvbl: %zu/%zu frames, %.2f s/frame, ETA %.0f s\n", k + 1,
                  frames.size(), seconds / fitted, seconds / fitted * (frames.size() - k - 1));
    if (log) *log << line << std::flush;
  }
  outputs.report["note"] =
      "motion.motion holds the DOFs; the global translation t is in translation_mm";
  WriteMvblOutputs(run.out, outputs);
  progress.Remove();  // the outputs are complete
  return true;
}

}  // namespace deepcap
