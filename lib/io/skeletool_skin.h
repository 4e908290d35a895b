// Skeletool skinning files (`Skeletool character skinning file V1.0`).
#pragma once

#include <string>

#include "model/skeleton.h"
#include "model/skin.h"

namespace deepcap {

// Bone names resolve to joints exactly first, then by the original's prefix rule (last match).
// `expected_vertices` < 0 accepts any count. Weights are kept as written (not normalised), except
// that the vertex indices which the sample's writer glued onto its weights are removed (see
// HasGluedVertexIndices in the .cc).
Skin ReadSkeletoolSkin(const std::string& path, const Skeleton& skeleton,
                       int expected_vertices = -1);
Skin ParseSkeletoolSkin(const std::string& name, std::string contents, const Skeleton& skeleton,
                        int expected_vertices = -1);

void WriteSkeletoolSkin(const std::string& path, const Skin& skin);

}  // namespace deepcap
