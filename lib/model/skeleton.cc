#include "model/skeleton.h"

#include "core/error.h"

namespace deepcap {
namespace {

template <typename Items>
int FindByName(const Items& items, const std::string& name) {
  for (size_t i = 0; i < items.size(); ++i) {
    if (items[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

int Skeleton::FindJoint(const std::string& name) const { return FindByName(joints, name); }
int Skeleton::FindDof(const std::string& name) const { return FindByName(dofs, name); }
int Skeleton::FindMarker(const std::string& name) const { return FindByName(markers, name); }

int Skeleton::ResolveJoint(const std::string& name, bool last_match) const {
  const int exact = FindJoint(name);
  if (exact >= 0) return exact;
  int found = -1;
  for (int j = 0; j < NumJoints(); ++j) {
    if (joints[j].name.compare(0, name.size(), name) == 0) {
      found = j;
      if (!last_match) break;
    }
  }
  return found;
}

void Skeleton::Validate() const {
  for (int j = 0; j < NumJoints(); ++j) {
    const Joint& joint = joints[j];
    if (joint.parent >= j)
      throw Error("skeleton: joint '" + joint.name + "' comes before its parent");
    if (std::abs(joint.axis.norm() - 1.0) > 1e-6)
      throw Error("skeleton: joint '" + joint.name + "' has a non-unit axis");
  }
  for (const Marker& marker : markers) {
    if (marker.joint < 0 || marker.joint >= NumJoints())
      throw Error("skeleton: marker '" + marker.name + "' has no joint");
  }
  for (const Dof& dof : dofs) {
    for (const DofJoint& dj : dof.joints) {
      if (dj.joint < 0 || dj.joint >= NumJoints())
        throw Error("skeleton: dof '" + dof.name + "' drives an unknown joint");
    }
  }
}

void Skeleton::Finalize() {
  Validate();
  drivers_.assign(joints.size(), {});
  for (int d = 0; d < NumDofs(); ++d) {
    for (const DofJoint& dj : dofs[d].joints) {
      if (dj.weight != 0.0) drivers_[dj.joint].push_back({d, dj.weight});
    }
  }
}

std::vector<int> RootChainDofs(const Skeleton& skeleton) {
  std::vector<int> children(skeleton.NumJoints(), 0);
  for (const Joint& joint : skeleton.joints)
    if (joint.parent >= 0) ++children[joint.parent];
  std::vector<bool> chain(skeleton.NumJoints(), false);
  for (int j = 0; j < skeleton.NumJoints(); ++j) {
    const int parent = skeleton.joints[j].parent;
    chain[j] = parent < 0 || (chain[parent] && children[parent] == 1);
  }
  std::vector<int> dofs;
  for (int d = 0; d < skeleton.NumDofs(); ++d) {
    bool on_chain = false;
    for (const DofJoint& dj : skeleton.dofs[d].joints) on_chain |= chain[dj.joint] && dj.weight;
    if (on_chain) dofs.push_back(d);
  }
  return dofs;
}

}  // namespace deepcap
