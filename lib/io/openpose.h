// OpenPose JSON (BODY_25): people[].pose_keypoints_2d = flat x, y, c; undetected joints 0, 0, 0.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace deepcap {

constexpr int kBody25Count = 25;

struct PersonKeypoints {
  int person_id = -1;                      // "person_id" when present (OpenPose writes [-1])
  std::vector<Eigen::Vector3d> keypoints;  // (x px, y px, confidence), kBody25Count entries
  // BODY_25 indices of the keypoints read as missing because their values were degenerate (see
  // ReadOpenPoseJson), in increasing order, so that fits can say what they did without.
  std::vector<int> degenerate;
};

// Keypoints beyond this many pixels from the image origin are no detection.
constexpr double kMaxKeypointPixels = 1e7;

// Throws Error naming the file and people[i] / key on a wrong length or a non-number, and the
// file and line on invalid JSON (a number beyond the double range, 1e309, included). Degenerate
// values that a detector can emit are read as missing detections, so that fits of degenerate
// footage go on (the keypoint simply carries no weight; PersonKeypoints::degenerate lists it):
// a keypoint with |x| or |y| > kMaxKeypointPixels (e.g. -1e308) or a non-finite coordinate is
// read as (0, 0, 0), and a negative or non-finite confidence as 0. Non-finite values are the
// bare words writers put where JSON has no number: NaN, Infinity, -Infinity (Python's json),
// nan, -nan, inf, -inf (C's printf), and null (JavaScript's JSON.stringify).
std::vector<PersonKeypoints> ReadOpenPoseJson(const std::string& path);
std::vector<PersonKeypoints> ParseOpenPoseJson(const std::string& name,
                                               const std::string& contents);
// OpenPose 1.3 layout, atomically; doubles round-trip exactly. Every person needs 25 keypoints.
void WriteOpenPoseJson(const std::string& path, const std::vector<PersonKeypoints>& people);

// Index of the person with `person_id` when >= 0 (-1 when nobody has that id: no fallback, so a
// tracker never silently switches people), else of the person with the largest bounding box
// (area) of keypoints with confidence > 0; -1 when there is none.
int SelectPerson(const std::vector<PersonKeypoints>& people, int person_id = -1);

}  // namespace deepcap
