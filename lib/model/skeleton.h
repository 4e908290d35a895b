// Kinematic skeleton in the Skeletool model (DESIGN.md 4.1): a tree of one-axis joints
// (revolute or prismatic), markers attached to joints, and DOFs that drive joints linearly.
// Joint parameter p_j = sum_d weight_dj * dof_d. Lengths in mm, angles in radians.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace deepcap {

enum class JointType { kRevolute, kPrismatic };

struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  int parent = -1;                                   // index into Skeleton::joints, -1 for a root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // in the parent's frame, mm
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();   // unit, in the joint's frame
  double scale = 1.0;                                // translation = offset * scale
  // Fixed rotation after the offset, before the joint's own motion. Identity in Skeletool files;
  // assimp skeletons carry their bones' rest orientations here.
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();
};

struct Marker {
  std::string name;
  int joint = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // in the joint's frame, mm
  double size = 0.0;
  Eigen::Vector3d color = Eigen::Vector3d::Zero();
};

struct DofJoint {
  int joint = -1;
  double weight = 0.0;
};

struct Dof {
  std::string name;
  bool has_limits = false;
  double lower = 0.0;  // DOF units
  double upper = 0.0;
  std::vector<DofJoint> joints;
};

class Skeleton {
 public:
  std::vector<Joint> joints;  // parents come before their children
  std::vector<Marker> markers;
  std::vector<Dof> dofs;

  int NumJoints() const { return static_cast<int>(joints.size()); }
  int NumDofs() const { return static_cast<int>(dofs.size()); }
  int NumMarkers() const { return static_cast<int>(markers.size()); }

  // Exact name look-ups; -1 when absent.
  int FindJoint(const std::string& name) const;
  int FindDof(const std::string& name) const;
  int FindMarker(const std::string& name) const;

  // The original's name resolution: an exact name first; otherwise the first (or, with
  // `last_match`, the last) joint whose name starts with `name`. -1 when nothing matches.
  int ResolveJoint(const std::string& name, bool last_match) const;

  // Throws Error unless parents precede children, indices are in range and axes are unit.
  void Validate() const;

  // Per joint, the (dof, weight) pairs that drive it; rebuilt by Finalize().
  struct Driver {
    int dof;
    double weight;
  };
  const std::vector<std::vector<Driver>>& drivers() const { return drivers_; }

  // Builds the look-up tables. Call after filling joints, markers and dofs.
  void Finalize();

 private:
  std::vector<std::vector<Driver>> drivers_;
};

// DOFs that drive the joints from the root up to the first branching joint: the body's global
// translation and rotation (and, in Skeletool files, the global scale), in DOF order.
std::vector<int> RootChainDofs(const Skeleton& skeleton);

}  // namespace deepcap
