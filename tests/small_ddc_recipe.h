// A small synthetic-studio recipe for tests (the shared DDC actor, 3 cameras, frames 40..43) and
// the sequence it renders. Test programs using SynthesizeSmallDdcSequence link deepcap_synth.
#pragma once

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "synth/synthesizer.h"
#include "test_data.h"

namespace deepcap::testing {

// Writes DIR/recipe.json and returns its path. Noise, miss and swap rates of the detections.
inline std::string WriteSmallDdcRecipe(const std::string& dir, double noise_px = 0.0,
                                       double miss_rate = 0.0, double swap_rate = 0.0) {
  const std::string ddc = DdcPath("");
  const nlohmann::json recipe = {
      {"name", "test"},
      {"character", ddc + "ddc.character"},
      {"graph_mesh", ddc + "ddc_graph.obj"},
      {"splits",
       {{"test", {{"motion", ddc + "skeletoolToGTPose/poseAngles.motion"}, {"frames", "40:44"}}}}},
      {"rig", {{"cameras", 3}}},
      {"keypoints", {{"noise_px", noise_px}, {"miss_rate", miss_rate}, {"swap_rate", swap_rate}}},
      {"seed", 3}};
  const std::string path = dir + "/recipe.json";
  std::ofstream(path) << recipe.dump(1);
  return path;
}

// Renders the small recipe with `cameras` cameras into DIR/seq and returns that folder.
inline std::string SynthesizeSmallDdcSequence(const std::string& dir, int cameras,
                                              double noise_px = 0.0, double miss_rate = 0.0,
                                              double swap_rate = 0.0) {
  SynthOptions options;
  options.recipe = WriteSmallDdcRecipe(dir, noise_px, miss_rate, swap_rate);
  options.cameras = cameras;
  options.out = dir + "/seq";
  RunSynth(options, nullptr);
  return options.out;
}

}  // namespace deepcap::testing
