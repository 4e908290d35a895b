#include "solve/frame_observations_io.h"

namespace deepcap {

FrameObservations ReadFrameObservations(const Sequence& sequence, int frame,
                                        const LandmarkSet& landmarks,
                                        const ObservationRequest& request,
                                        std::vector<cv::Mat>* masks) {
  FrameObservations observations;
  observations.frame = frame;
  if (masks) masks->clear();
  std::vector<int> degenerate;
  for (int c = 0; c < sequence.NumCameras(); ++c) {
    const std::string& camera = sequence.rig().cameras[c].name;
    observations.keypoints.push_back(sequence.ReadLandmarkDetections(
        c, frame, landmarks, request.person_id, MissingKeypoints::kNoDetection, &degenerate));
    for (int m : degenerate)
      observations.warnings.push_back("invalid_keypoint:" + camera + "/landmark " +
                                      std::to_string(m));
    if (!request.silhouettes && !request.contours && !masks) continue;
    const cv::Mat mask = sequence.ReadMask(c, frame);
    const int foreground = cv::countNonZero(mask);
    const bool no_contour = foreground == 0 || foreground == static_cast<int>(mask.total());
    if (no_contour)
      observations.warnings.push_back((foreground == 0 ? "empty_mask:" : "full_mask:") + camera);
    if (request.silhouettes)
      observations.distance_fields.push_back(no_contour ? DistanceField() : DistanceField(mask));
    if (request.contours)
      observations.contours.push_back(no_contour ? std::vector<Eigen::Vector2d>()
                                                 : MaskContourPixels(mask));
    if (masks) masks->push_back(mask);
  }
  return observations;
}

}  // namespace deepcap
