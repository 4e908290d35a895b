#include "synth/pose_augmentation.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/error.h"

namespace deepcap {

std::vector<int> AugmentPoses(const Skeleton& skeleton, const PoseAugmentationOptions& options,
                              const std::vector<int>& frames, Motion* motion) {
  if (options.copies == 0) return frames;
  if (options.copies < 0) throw Error("pose augmentation: expected copies >= 0");
  if (!(options.amplitude >= 0))
    throw Error("pose augmentation: expected an amplitude >= 0 (standard deviations)");
  if (!(options.min_frequency_hz > 0) || !(options.max_frequency_hz >= options.min_frequency_hz))
    throw Error("pose augmentation: expected 0 < min_frequency_hz <= max_frequency_hz");
  if (!(motion->fps > 0)) throw Error("pose augmentation: expected a positive frame rate");
  if (frames.empty()) throw Error("pose augmentation: expected selected frames");
  const int n = motion->NumFrames();
  const int dofs = skeleton.NumDofs();
  if (motion->NumDofs() != dofs)
    throw Error("pose augmentation: the motion has " + std::to_string(motion->NumDofs()) +
                " DOFs, the skeleton " + std::to_string(dofs));

  // About the first frame's value, so a DOF the frames never move has a deviation of exactly 0.
  const Eigen::VectorXd first = motion->frames[frames[0]];
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(dofs), square = Eigen::VectorXd::Zero(dofs);
  for (int f : frames) {
    mean += motion->frames[f] - first;
    square += (motion->frames[f] - first).cwiseAbs2();
  }
  mean /= frames.size();
  const Eigen::VectorXd deviation =
      (square / frames.size() - mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  std::vector<bool> kept(dofs, false);
  for (int d : RootChainDofs(skeleton)) kept[d] = true;

  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> frequency(options.min_frequency_hz,
                                                   options.max_frequency_hz);
  std::uniform_real_distribution<double> phase(0.0, 2 * M_PI);
  constexpr int kSines = 3;
  const double unit_rms = std::sqrt(2.0 / kSines);
  std::vector<int> selected = frames;
  motion->frames.reserve(static_cast<size_t>(n) * (options.copies + 1));
  motion->frame_ids.reserve(motion->frames.capacity());
  for (int c = 1; c <= options.copies; ++c) {
    Eigen::MatrixXd omega(dofs, kSines), phi(dofs, kSines);
    for (int d = 0; d < dofs; ++d)
      for (int k = 0; k < kSines; ++k) {
        omega(d, k) = 2 * M_PI * frequency(rng);
        phi(d, k) = phase(rng);
      }
    for (int i = 0; i < n; ++i) {
      const double t = i / motion->fps;
      Eigen::VectorXd pose = motion->frames[i];
      for (int d = 0; d < dofs; ++d) {
        if (kept[d] || deviation[d] == 0) continue;
        double s = 0;
        for (int k = 0; k < kSines; ++k) s += std::sin(omega(d, k) * t + phi(d, k));
        pose[d] += options.amplitude * deviation[d] * unit_rms * s;
        const Dof& dof = skeleton.dofs[d];
        if (dof.has_limits) pose[d] = std::clamp(pose[d], dof.lower, dof.upper);
      }
      motion->frames.push_back(pose);
      motion->frame_ids.push_back(c * n + i);
    }
    for (int f : frames) selected.push_back(c * n + f);
  }
  return selected;
}

}  // namespace deepcap
