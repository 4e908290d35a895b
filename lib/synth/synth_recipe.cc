#include "synth/synth_recipe.h"

#include <filesystem>

#include "core/error.h"
#include "io/json_util.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;

std::string Resolve(const std::string& recipe, const std::string& value) {
  if (value.empty() || fs::path(value).is_absolute()) return value;
  return (fs::path(recipe).parent_path() / value).lexically_normal().string();
}

template <typename T>
void Get(const nlohmann::json& json, const std::string& path, const char* key, T* value) {
  if (!json.contains(key)) return;
  try {
    *value = json[key].get<T>();
  } catch (const nlohmann::json::exception&) {
    throw Error(path + ": \"" + key + "\": expected a " +
                (std::is_arithmetic_v<T> ? "number" : "string"));
  }
}

}  // namespace

SynthRecipe ReadSynthRecipe(const std::string& path) {
  SynthRecipe r;
  r.path = path;
  r.json = ReadJsonFile(path);
  const nlohmann::json& j = r.json;
  if (!j.is_object()) throw Error(path + ": expected a recipe object");
  Get(j, path, "name", &r.name);
  Get(j, path, "character", &r.character);
  if (r.character.empty()) throw Error(path + ": expected \"character\": a path");
  r.character = Resolve(path, r.character);
  Get(j, path, "landmarks", &r.landmarks);
  r.landmarks = Resolve(path, r.landmarks);
  Get(j, path, "graph_mesh", &r.graph_mesh);
  r.graph_mesh = Resolve(path, r.graph_mesh);
  Get(j, path, "graph_nodes", &r.graph_nodes);
  Get(j, path, "default_rigidity", &r.default_rigidity);
  Get(j, path, "retarget_map", &r.retarget_map);
  r.retarget_map = r.retarget_map == "auto" ? "" : Resolve(path, r.retarget_map);
  if (!j.contains("splits") || !j["splits"].is_object() || j["splits"].empty())
    throw Error(path +
                ": expected \"splits\": {\"train\": {\"motion\": ..., \"frames\": ...}, ...}");
  for (const auto& [split, entry] : j["splits"].items()) {
    if (!entry.is_object() || !entry.contains("motion") || !entry["motion"].is_string())
      throw Error(path + ": split '" + split +
                  "': expected {\"motion\": path, \"frames\": \"a:b\"}");
    r.motions[split] = Resolve(path, entry["motion"].get<std::string>());
    r.frames[split] = entry.value("frames", "");
    if (entry.contains("pose_augmentation")) {
      const nlohmann::json& a = entry["pose_augmentation"];
      const std::string where = path + ": split '" + split + "': \"pose_augmentation\"";
      if (!a.is_object()) throw Error(where + ": expected {\"copies\": n, \"amplitude\": x}");
      PoseAugmentationOptions& o = r.pose_augmentation[split];
      Get(a, where, "copies", &o.copies);
      Get(a, where, "amplitude", &o.amplitude);
      Get(a, where, "min_frequency_hz", &o.min_frequency_hz);
      Get(a, where, "max_frequency_hz", &o.max_frequency_hz);
      if (o.copies < 0 || !(o.amplitude >= 0) || !(o.min_frequency_hz > 0) ||
          !(o.max_frequency_hz >= o.min_frequency_hz))
        throw Error(where +
                    ": expected copies >= 0, amplitude >= 0 and 0 < min_frequency_hz <= "
                    "max_frequency_hz");
    }
  }
  if (j.contains("rig")) {
    const nlohmann::json& rig = j["rig"];
    Get(rig, path, "cameras", &r.cameras);
    Get(rig, path, "radius_mm", &r.ring_radius_mm);
    Get(rig, path, "low_height_mm", &r.low_height_mm);
    Get(rig, path, "high_height_mm", &r.high_height_mm);
    Get(rig, path, "focal_px", &r.focal_px);
    Get(rig, path, "calibration", &r.calibration);
    r.calibration = Resolve(path, r.calibration);
  }
  if (j.contains("secondary_motion")) {
    const nlohmann::json& s = j["secondary_motion"];
    Get(s, path, "strength", &r.secondary.strength);
    Get(s, path, "base_frequency_hz", &r.secondary.base_frequency_hz);
    Get(s, path, "damping_ratio", &r.secondary.damping_ratio);
    Get(s, path, "max_offset_mm", &r.secondary.max_offset_mm);
  }
  if (j.contains("keypoints")) {
    const nlohmann::json& k = j["keypoints"];
    Get(k, path, "noise_px", &r.keypoint_noise_px);
    Get(k, path, "miss_rate", &r.keypoint_miss_rate);
    Get(k, path, "swap_rate", &r.keypoint_swap_rate);
    Get(k, path, "occlusion_tolerance_mm", &r.occlusion_tolerance_mm);
  }
  if (j.contains("background")) r.background = ReadBackground(j["background"], path);
  Get(j, path, "jpeg_quality", &r.jpeg_quality);
  if (j.contains("appearance")) r.appearance = ReadAppearance(j["appearance"], path);
  Get(j, path, "seed", &r.seed);
  if (r.cameras < 1) throw Error(path + ": \"cameras\": expected at least 1");
  return r;
}

}  // namespace deepcap
