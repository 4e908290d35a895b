// EasyMocap's per-frame 2D annotations, annots/<cam>/<frame:06d>.json:
//   {"filename": ..., "height": H, "width": W,
//    "annots": [{"personID": 0, "bbox": [x0, y0, x1, y1, c], "keypoints": [[x, y, c] x 25], ...}]}
// The keypoints are OpenPose BODY_25 (the first 25 rows; a whole-body list with hands or face
// appended keeps its body part). Pixels, confidence in [0, 1].
#pragma once

#include <string>
#include <vector>

#include "io/openpose.h"

namespace deepcap {

// People with person_id = personID (-1 when absent). Throws Error naming the file and
// annots[i].key for a wrong type or fewer than 25 keypoints, and the line for invalid JSON.
std::vector<PersonKeypoints> ReadEasyMocapAnnots(const std::string& path);
std::vector<PersonKeypoints> ParseEasyMocapAnnots(const std::string& name,
                                                  const std::string& contents);

}  // namespace deepcap
