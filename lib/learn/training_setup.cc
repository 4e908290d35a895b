#include "learn/training_setup.h"

#include <torch/torch.h>

#include <algorithm>
#include <filesystem>
#include <thread>

#include "core/error.h"
#include "core/frame_selection.h"
#include "core/heap_reuse.h"
#include "io/character_io.h"
#include "io/json_util.h"

namespace deepcap {

int StartTrainingThreads(int threads) {
  const int count =
      threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  torch::set_num_threads(count);
  KeepFreedHeapForReuse();
  return count;
}

Character LoadSequenceCharacter(const Sequence& sequence) {
  CharacterOptions options;
  options.landmarks_path = sequence.LandmarksPath();
  return LoadCharacter(sequence.CharacterPath(), options);
}

std::vector<int> SelectSequenceFrames(const Sequence& sequence, const std::string& selection) {
  return SelectFrameNumbers(selection, sequence.info().frames);
}

bool CheckRunRecord(const std::string& run_dir, const nlohmann::json& options) {
  const std::string run_path = run_dir + "/run.json";
  if (std::filesystem::exists(run_path) &&
      ReadJsonFile(run_path).value("options", nlohmann::json()) != options)
    throw Error(run_path + ": the run was made with other options; choose another --out");
  return !std::filesystem::exists(run_dir + "/checkpoint.pt");
}

}  // namespace deepcap
