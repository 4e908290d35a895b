#include "solve/frame_observations_io.h"

namespace deepcap {

FrameObservations ReadFrameObservations(const Sequence& sequence, int frame,
                                        const LandmarkSet& landmarks,
                                        const ObservationRequest& request,
                                        std::vector<cv::Mat>* masks) {
  FrameObservations observations;
  observations.frame = frame;
  if (masks) masks->clear();
  for (int c = 0; c < sequence.NumCameras(); ++c) {
    observations.keypoints.push_back(sequence.ReadLandmarkDetections(
        c, frame, landmarks, request.person_id, MissingKeypoints::kNoDetection));
    if (!request.silhouettes && !request.contours && !masks) continue;
    const cv::Mat mask = sequence.ReadMask(c, frame);
    if (request.silhouettes) observations.distance_fields.emplace_back(mask);
    if (request.contours) observations.contours.push_back(MaskContourPixels(mask));
    if (masks) masks->push_back(mask);
  }
  return observations;
}

}  // namespace deepcap
