#include "learn/mean_training_pose.h"

#include <chrono>

#include "core/error.h"
#include "core/stopwatch.h"
#include "solve/mvbl.h"

namespace deepcap {

Eigen::VectorXd MeanTrainingPose(const Character& character, const Rig& rig,
                                 const std::vector<FrameObservations>& frames, int max_frames,
                                 std::ostream& progress) {
  const auto start = std::chrono::steady_clock::now();
  const Eigen::VectorXd& rest = character.rest_dofs;
  if (frames.empty() || max_frames < 1) return rest;
  MvblOptions options;
  options.deformation_stage = false;
  // Ceres' solver, as when the training runs of record were made: the dense one lands elsewhere
  // along the flat directions of the pose, and the head's start (hence every run) would change.
  options.pose_solver = MvblPoseSolver::kCeres;
  MvblSolver solver(character, nullptr, rig, options);
  const int count = std::min<int>(max_frames, frames.size());
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(rest.size());
  int fitted = 0;
  MvblFrameResult previous;
  for (int i = 0; i < count; ++i) {
    const size_t index = static_cast<size_t>(i) * frames.size() / count;
    try {
      MvblFrameResult result = solver.SolveFrame(frames[index], fitted ? &previous : nullptr);
      // A frame MVBL could not fit (no detection, ...) only holds its start: not a pose seen.
      if (result.status != kMvblFitted || !result.dofs.allFinite()) continue;
      sum += result.dofs;
      previous = std::move(result);
      ++fitted;
    } catch (const Error&) {
      continue;  // a frame MVBL cannot fit does not shape the mean
    }
  }
  Eigen::VectorXd mean = fitted ? Eigen::VectorXd(sum / fitted) : rest;
  for (int d : RootChainDofs(character.skeleton)) mean[d] = rest[d];
  for (int d = 0; d < character.skeleton.NumDofs(); ++d)
    for (const DofJoint& dj : character.skeleton.dofs[d].joints)
      if (character.skeleton.joints[dj.joint].type == JointType::kPrismatic && dj.weight)
        mean[d] = rest[d];
  progress << "train: the head starts at the mean MVBL pose of " << fitted << " of " << count
           << " training frames (" << static_cast<int>(SecondsSince(start)) << " s)\n";
  return mean;
}

}  // namespace deepcap
