// deepcap: dense human performance capture toolkit. Usage: deepcap <command> [--flags].
#include <gflags/gflags.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "apps/commands.h"
#include "core/error.h"

DEFINE_string(character, "", "character: a Skeletool .character or an assimp rigged file");
DEFINE_string(landmarks, "", "landmark JSON (default: datasets/characters/<name>.landmarks.json)");
DEFINE_string(marker_convention, "auto", "marker offsets in .skeleton: auto, local or global");

namespace deepcap {
namespace {

struct Command {
  const char* name;
  int (*run)();
  const char* help;
};

const Command kCommands[] = {
    {"info", RunInfo, "print a character's statistics as JSON (--character)"},
    {"pose", RunPose,
     "pose a character or BVH skeleton through a motion; write joints, markers, landmarks, meshes"},
    {"synth", RunSynth,
     "render a synthetic multi-view studio sequence from a recipe (datasets/*.json)"},
    {"eval", RunEval,
     "score a prediction (3D landmarks, meshes) against a sequence's ground truth (GLE, 3DPCK, "
     "AUC, MPJPE, IoU)"},
    {"mvbl", RunMvbl, "multi-view baseline fit of a sequence (pose and deformation stages)"},
    {"check-labels", RunCheckLabels,
     "flag suspicious training labels (detections, swaps, missing persons, masks, calibration)"},
    {"merge", RunMerge, "join the outputs of mvbl shards (--inputs=DIR,DIR,... --out=DIR)"},
    {"train", RunTrain,
     "train PoseNet on a sequence with weak multi-view supervision through the Ceres losses"},
    {"infer", RunInfer,
     "monocular capture with a trained PoseNet run from one camera (--run, --input_camera)"},
    {"adapt", RunAdapt,
     "domain adaptation: fine-tune a PoseNet run on monocular test footage (single-view losses)"},
    {"render", RunRender,
     "the predicted mesh shaded over the input frames beside a second view (MP4 or PNGs)"},
    {"key", RunKey,
     "foreground masks from a sequence's images: chroma key (green screen) or background "
     "subtraction (clean plates or the median of the frames)"},
    {"import", RunImport,
     "real multi-view footage (EasyMocap-style images or videos, OpenPose, intri/extri.yml) into a "
     "sequence"},
    {"to-easymocap", RunToEasyMocap,
     "write a sequence as an EasyMocap-style folder (images, openpose, intri.yml, extri.yml)"},
    {"export", RunExport,
     "a prediction or ground truth as BVH, glTF (.glb) or OBJ/PLY meshes for animation tools"},
    {"build-graph", RunBuildGraph,
     "build a character's embedded deformation graph (--graph_mesh or --nodes), print statistics"},
};

void PrintUsage() {
  std::fprintf(stderr,
               "usage: deepcap <command> [--flags]   (deepcap <command> --help)\ncommands:\n");
  for (const Command& c : kCommands) std::fprintf(stderr, "  %-12s %s\n", c.name, c.help);
}

}  // namespace

Character LoadCharacterFromFlags() {
  if (FLAGS_character.empty()) throw Error("--character: expected a path");
  CharacterOptions options;
  options.landmarks_path = FLAGS_landmarks;
  if (FLAGS_marker_convention == "local") {
    options.marker_convention = MarkerConvention::kParentLocal;
  } else if (FLAGS_marker_convention == "global") {
    options.marker_convention = MarkerConvention::kRestGlobal;
  } else if (FLAGS_marker_convention != "auto") {
    throw Error("--marker_convention: expected auto, local or global, found '" +
                FLAGS_marker_convention + "'");
  }
  return LoadCharacter(FLAGS_character, options);
}

}  // namespace deepcap

void deepcap::UseOneOpenMpThreadUnlessSet() {
  if (!std::getenv("OMP_NUM_THREADS")) omp_set_num_threads(1);
}

int main(int argc, char** argv) {
  using namespace deepcap;
  if (argc < 2 || argv[1][0] == '-') {
    PrintUsage();
    return argc < 2 ? 1 : (std::strcmp(argv[1], "--help") == 0 ? 0 : 1);
  }
  const std::string name = argv[1];
  const Command* command = nullptr;
  for (const Command& c : kCommands) {
    if (name == c.name) command = &c;
  }
  if (!command) {
    std::fprintf(stderr, "deepcap: unknown command '%s'\n", name.c_str());
    PrintUsage();
    return 1;
  }
  // Drop the command name so gflags sees only flags.
  argv[1] = argv[0];
  int flag_argc = argc - 1;
  char** flag_argv = argv + 1;
  gflags::SetUsageMessage(std::string("deepcap ") + command->name + ": " + command->help);
  // gflags' own --help also lists the flags torch's libraries define (caffe2_*, pthreadpool);
  // ours live in apps/ (--helpfull still shows every flag).
  for (int i = 1; i < flag_argc; ++i) {
    if (std::strcmp(flag_argv[i], "--help") == 0 || std::strcmp(flag_argv[i], "-help") == 0) {
      gflags::ShowUsageWithFlagsRestrict(flag_argv[0], "apps/");
      return 0;
    }
  }
  gflags::ParseCommandLineFlags(&flag_argc, &flag_argv, true);
  if (flag_argc > 1) {
    std::fprintf(stderr, "deepcap %s: unexpected argument '%s'\n", command->name, flag_argv[1]);
    return 1;
  }
  try {
    return command->run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "deepcap %s: error: %s\n", command->name, e.what());
    return 1;
  }
}
