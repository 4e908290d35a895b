// Recipes of the synthetic studio (datasets/<name>.json), documented in datasets/README.md.
// Paths in a recipe are relative to the recipe file.
#pragma once

#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "synth/appearance.h"
#include "synth/background.h"
#include "synth/pose_augmentation.h"
#include "synth/secondary_motion.h"

namespace deepcap {

struct SynthRecipe {
  std::string path;  // the recipe file
  std::string name;
  std::string character;           // .character or an assimp rigged file
  std::string landmarks;           // empty: the character's default landmark file
  std::string graph_mesh;          // graph mesh of the original kind, or
  int graph_nodes = 150;           // nodes of a graph built from the template
  double default_rigidity = 10.0;  // per-vertex rigidity when the character has no segmentation
  std::map<std::string, std::string> motions;  // split -> .motion or .bvh
  std::map<std::string, std::string> frames;   // split -> frame selection (core/frame_selection.h)
  // split -> augmented copies of its poses ("pose_augmentation"; the seed is the recipe's)
  std::map<std::string, PoseAugmentationOptions> pose_augmentation;
  std::string retarget_map;  // for BVH motions; empty ("auto"): picked from the BVH's joint names
  int cameras = 14;
  double ring_radius_mm = 3500.0;
  double low_height_mm = 800.0, high_height_mm = 2300.0;  // above the floor
  double focal_px = 1450.0;
  std::string calibration;  // a .calibration instead of the generated rig
  SecondaryMotionOptions secondary;
  double keypoint_noise_px = 3.0;
  double keypoint_miss_rate = 0.02;
  double keypoint_swap_rate = 0.01;
  double occlusion_tolerance_mm = 200.0;
  BackgroundOptions background;  // green, photos or a green screen (synth/background.h)
  AppearanceOptions appearance;  // light and camera response (synth/appearance.h)
  int jpeg_quality = 95;
  uint32_t seed = 7;
  nlohmann::json json;  // the recipe as read, stored in sequence.json
};

SynthRecipe ReadSynthRecipe(const std::string& path);

}  // namespace deepcap
