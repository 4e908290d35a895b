#include "model/skeleton.h"

#include <gtest/gtest.h>

namespace deepcap {
namespace {

// root_tx (prismatic) -> root_ry -> hips -> {left, right}; DOF i drives joint i except that DOF 4
// drives both legs and DOF 5 the root rotation and a leg together.
Skeleton BranchingSkeleton() {
  Skeleton s;
  const char* names[] = {"root_tx", "root_ry", "hips", "left", "right"};
  const int parents[] = {-1, 0, 1, 2, 2};
  for (int j = 0; j < 5; ++j) {
    Joint joint;
    joint.name = names[j];
    joint.parent = parents[j];
    joint.type = j == 0 ? JointType::kPrismatic : JointType::kRevolute;
    s.joints.push_back(joint);
  }
  for (int d = 0; d < 4; ++d) s.dofs.push_back({names[d], false, 0, 0, {{d, 1.0}}});
  s.dofs.push_back({"legs", false, 0, 0, {{3, 1.0}, {4, 1.0}}});
  s.dofs.push_back({"mixed", false, 0, 0, {{1, 0.5}, {4, 1.0}}});
  s.dofs.push_back({"unused", false, 0, 0, {{1, 0.0}}});
  s.Finalize();
  return s;
}

TEST(RootChainDofs, StopsAtTheFirstBranchingJoint) {
  // hips has two children, so the chain is root_tx, root_ry, hips.
  EXPECT_EQ(RootChainDofs(BranchingSkeleton()), (std::vector<int>{0, 1, 2, 5}));
}

TEST(RootChainDofs, AnUnbranchedSkeletonIsOneChain) {
  Skeleton s = BranchingSkeleton();
  s.joints[4].parent = 3;  // right hangs below left: no branching at all
  s.Finalize();
  EXPECT_EQ(RootChainDofs(s), (std::vector<int>{0, 1, 2, 3, 4, 5}));
}

}  // namespace
}  // namespace deepcap
