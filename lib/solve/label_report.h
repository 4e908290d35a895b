// The report of `deepcap check-labels` (solve/label_check.h) as JSON and as a table.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "model/landmarks.h"
#include "solve/label_check.h"

namespace deepcap {

// {"frames": [numbers], "cameras": {"<camera>": {"frames": {"<frame>": {"outliers": [names],
//  "swaps": [[left, right]], "missing_person": bool, "mask_iou": % (-1: no mask),
//  "mask_disagrees": bool}}, "bias_px": [x, y], "miscalibrated": bool}}}; landmarks by name.
nlohmann::json LabelReportToJson(const LabelReport& report, const LandmarkSet& landmarks);

// A header and one row per camera: outliers, swaps, missing persons and bad masks over all
// frames, |bias| (px), and "ok" or "OFF" for the calibration.
std::string FormatLabelTable(const LabelReport& report);

}  // namespace deepcap
