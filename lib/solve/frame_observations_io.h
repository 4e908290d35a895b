// A sequence frame's observations for the losses (losses/observations.h), read with one policy
// for missing files, shared by `deepcap mvbl`, `deepcap check-labels`, the tests and a trainer:
//  - keypoints: a missing OpenPose file, or a file without a detected person, is a frame where
//    every landmark is missing (confidence 0). OpenPose skips frames on real footage, and MVBL
//    carries the pose over such a frame from the previous one.
//  - masks, when silhouettes (or the masks) are asked for: a missing, unreadable or wrongly
//    sized mask is an Error naming the file (Sequence::ReadMask); a silhouette term without its
//    mask would silently pull the surface towards nothing.
//  - degenerate input goes on and is named in FrameObservations::warnings: a keypoint read as
//    missing for its values (NaN, infinities, negative confidences; io/openpose.h) as
//    "invalid_keypoint:<cam>/landmark <m>"; a mask without foreground ("empty_mask:<cam>": the
//    person left the view, or the segmentation failed) or all foreground ("full_mask:<cam>") has
//    no contour, so that camera gets no silhouette (an empty DistanceField, no contour pixels):
//    its distance field would be the constant w + h at every boundary vertex, a cost of millions
//    that pulls nowhere and stops the solver by its relative tolerance before the other cameras'
//    silhouettes are fitted.
// A free function rather than a Sequence member: FrameObservations belongs to the losses layer,
// above io in the layer order (lib/CMakeLists.txt), and solve is the lowest layer on losses.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "io/sequence.h"
#include "losses/observations.h"
#include "model/landmarks.h"

namespace deepcap {

struct ObservationRequest {
  bool silhouettes = false;  // distance_fields: one per camera, of its mask
  bool contours = false;     // contours: the masks' contour pixels (data-to-model silhouettes)
  int person_id = -1;        // OpenPose person to take (SelectPerson); -1: the largest
};

// Frame number `frame` of `sequence`, per camera of its rig (in rig order): keypoints[c][m] of
// `landmarks` (x px, y px, confidence as detected), then what `request` asks of the masks. With
// `masks`, the masks themselves are returned there too (CV_8U, 0 or 255) and are required.
FrameObservations ReadFrameObservations(const Sequence& sequence, int frame,
                                        const LandmarkSet& landmarks,
                                        const ObservationRequest& request = ObservationRequest(),
                                        std::vector<cv::Mat>* masks = nullptr);

}  // namespace deepcap
