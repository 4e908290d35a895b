// deepcap synth --recipe=datasets/NAME.json [--split=test] [--character=PATH] [--motion=PATH]
//               [--retarget_map=FILE] [--frames=a:b[:step]] [--cameras=N] [--seed=S]
//               [--pose_copies=N] --out=SEQ
// Renders a synthetic multi-view studio sequence (lib/synth/synthesizer.h); resumable.
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "core/atomic_file.h"
#include "core/text_file.h"
#include "synth/synthesizer.h"

DEFINE_string(recipe, "", "synthetic studio recipe (datasets/*.json)");
DEFINE_string(split, "test", "the recipe's split to render (e.g. train or test)");
// One flag for two commands: synth takes a count, mvbl a list of camera names.
DEFINE_string(
    cameras, "",
    "synth: number of cameras (default: the recipe's); mvbl: camera names, comma-separated");
DEFINE_int64(seed, -1, "random seed (-1: the recipe's)");
DEFINE_int32(threads, 0, "worker threads (0: all cores)");
DEFINE_int32(pose_copies, -1,
             "augmented copies of the split's poses (a smooth random offset on every body DOF; "
             "copy c of motion index i is frame c * motion frames + i; 0: none; -1: the "
             "recipe's \"pose_augmentation\")");
DEFINE_string(retarget_map, "",
              "synth, pose: a BVH motion's joint map (datasets/retarget/*.json; default: the "
              "recipe's, else the shipped map its joint names call for)");
DECLARE_string(motion);
DECLARE_string(frames);
DECLARE_string(out);

namespace deepcap {

int RunSynth() {
  if (FLAGS_recipe.empty()) throw Error("--recipe: expected a recipe file");
  SynthOptions options;
  options.recipe = FLAGS_recipe;
  options.split = FLAGS_split;
  options.frames = FLAGS_frames;
  options.character = FLAGS_character;
  options.motion = FLAGS_motion;
  options.retarget_map = FLAGS_retarget_map;
  if (!FLAGS_cameras.empty()) {
    int count = 0;
    if (!ParseInt(FLAGS_cameras, &count) || count < 1)
      throw Error("--cameras: expected a positive number of cameras, found '" + FLAGS_cameras +
                  "'");
    options.cameras = count;
  }
  options.seed = FLAGS_seed;
  options.out = FLAGS_out;
  options.threads = FLAGS_threads;
  if (FLAGS_pose_copies < -1)
    throw Error("--pose_copies: expected a count >= 0 (-1: the recipe's)");
  options.pose_copies = FLAGS_pose_copies;
  if (!options.out.empty()) CheckOutputFolder(options.out);  // before minutes of work
  const SynthStats stats = deepcap::RunSynth(options, &std::cerr);
  nlohmann::json report;
  report["out"] = options.out;
  report["frames"] = stats.frames;
  report["frames_rendered"] = stats.frames_rendered;
  report["frames_resumed"] = stats.frames_skipped;
  report["camera_frames"] = stats.camera_frames;
  report["seconds"] = stats.seconds;
  report["camera_frames_per_second"] =
      stats.seconds > 0 ? stats.camera_frames / stats.seconds : 0.0;
  report["skinned_iou_loss_percent"] = stats.skinned_iou_loss_percent;
  if (!stats.retarget_map.empty()) report["retarget_map"] = stats.retarget_map;
  std::printf("%s\n", report.dump(1).c_str());
  return 0;
}

}  // namespace deepcap
