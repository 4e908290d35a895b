#include "solve/label_report.h"

#include <cstdio>

namespace deepcap {
namespace {

template <typename... Args>
std::string Format(const char* format, Args... args) {
  char line[256];
  std::snprintf(line, sizeof(line), format, args...);
  return line;
}

}  // namespace

nlohmann::json LabelReportToJson(const LabelReport& report, const LandmarkSet& landmarks) {
  nlohmann::json json;
  json["frames"] = report.frames;
  json["cameras"] = nlohmann::json::object();
  for (size_t c = 0; c < report.cameras.size(); ++c) {
    nlohmann::json camera;
    for (size_t f = 0; f < report.frames.size(); ++f) {
      const CameraFrameLabels& item = report.items[c][f];
      nlohmann::json entry;
      for (int m : item.outlier_landmarks) entry["outliers"].push_back(landmarks.landmarks[m].name);
      for (const auto& [l, r] : item.swapped_pairs)
        entry["swaps"].push_back({landmarks.landmarks[l].name, landmarks.landmarks[r].name});
      entry["missing_person"] = item.missing_person;
      entry["mask_iou"] = item.mask_iou;
      entry["mask_disagrees"] = item.mask_disagrees;
      camera["frames"][std::to_string(report.frames[f])] = entry;
    }
    camera["bias_px"] = {report.camera_bias_px[c].x(), report.camera_bias_px[c].y()};
    camera["miscalibrated"] = static_cast<bool>(report.camera_miscalibrated[c]);
    json["cameras"][report.cameras[c]] = camera;
  }
  return json;
}

std::string FormatLabelTable(const LabelReport& report) {
  std::string table = Format("%-10s %9s %7s %8s %10s %12s %s\n", "camera", "outliers", "swaps",
                             "missing", "bad masks", "bias (px)", "calibration");
  for (size_t c = 0; c < report.cameras.size(); ++c) {
    int outliers = 0, swaps = 0, missing = 0, masks = 0;
    for (const CameraFrameLabels& item : report.items[c]) {
      outliers += item.outlier_landmarks.size();
      swaps += item.swapped_pairs.size();
      missing += item.missing_person;
      masks += item.mask_disagrees;
    }
    table += Format("%-10s %9d %7d %8d %10d %12.1f %s\n", report.cameras[c].c_str(), outliers,
                    swaps, missing, masks, report.camera_bias_px[c].norm(),
                    report.camera_miscalibrated[c] ? "OFF" : "ok");
  }
  return table;
}

}  // namespace deepcap
