// Test-time temporal smoothing of a prediction (Sec. 4): the output vertices and the landmarks
// filtered over the frames with core/temporal_filter.h, the same filter for both, so the
// landmarks stay consistent with the surface. The DOFs are left as they are (angles would wrap).
#pragma once

#include <nlohmann/json.hpp>

#include "core/temporal_filter.h"
#include "io/points_json.h"
#include "io/skeletool_meshes.h"

namespace deepcap {

// Filters `landmarks` (every frame the same landmarks in the same order) and `meshes` (may be
// empty) in place; their frames are filtered as the runs of their own frame numbers.
void SmoothPrediction(const TemporalFilterOptions& options, FramePoints* landmarks,
                      MeshSequence* meshes);

// The options as recorded in a report: {"filter","window","online"} or the One Euro parameters.
nlohmann::json SmoothingToJson(const TemporalFilterOptions& options);

}  // namespace deepcap
