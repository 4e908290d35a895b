#include "model/motion.h"

#include "core/error.h"

namespace deepcap {

Eigen::VectorXd MeanDofs(const Motion& motion) {
  if (motion.frames.empty()) return Eigen::VectorXd();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(motion.NumDofs());
  for (const Eigen::VectorXd& frame : motion.frames) sum += frame;
  return sum / motion.NumFrames();
}

Motion WithMeanPose(const Motion& motion, const Eigen::VectorXd& mean,
                    const std::vector<int>& kept) {
  Motion out = motion;
  for (Eigen::VectorXd& frame : out.frames) {
    if (frame.size() != mean.size())
      throw Error("mean pose: expected " + std::to_string(frame.size()) + " DOFs, found " +
                  std::to_string(mean.size()));
    const Eigen::VectorXd own = frame;
    frame = mean;
    for (int d : kept) frame[d] = own[d];
  }
  return out;
}

}  // namespace deepcap
