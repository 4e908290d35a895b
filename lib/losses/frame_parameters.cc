#include "losses/frame_parameters.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace deepcap {

FrameParameters::FrameParameters(int num_dofs, int num_nodes)
    : num_dofs_(num_dofs),
      num_nodes_(num_nodes),
      values_(new double[num_dofs + 3 + 6 * num_nodes]()) {
  if (num_dofs < 0 || num_nodes < 0) throw Error("FrameParameters: negative size");
}

void FrameParameters::SetDofs(const Eigen::VectorXd& dofs) {
  if (dofs.size() != num_dofs_) {
    throw Error("FrameParameters: expected " + std::to_string(num_dofs_) + " DOFs, found " +
                std::to_string(dofs.size()));
  }
  this->dofs() = dofs;
}

void FrameParameters::SetDeformation(const std::vector<double>& node_euler,
                                     const std::vector<double>& node_translation) {
  const size_t size = 3 * static_cast<size_t>(num_nodes_);
  for (const std::vector<double>* values : {&node_euler, &node_translation}) {
    if (!values->empty() && values->size() != size) {
      throw Error("FrameParameters: expected " + std::to_string(size) + " node values, found " +
                  std::to_string(values->size()));
    }
  }
  auto copy = [&](const std::vector<double>& from, double* to) {
    if (from.empty()) {
      std::fill(to, to + size, 0.0);
    } else {
      std::copy(from.begin(), from.end(), to);
    }
  };
  copy(node_euler, euler_block(0));
  copy(node_translation, node_translation_block(0));
}

std::vector<double> FrameParameters::NodeEulerVector() const {
  return std::vector<double>(euler_block(0), euler_block(0) + 3 * num_nodes_);
}

std::vector<double> FrameParameters::NodeTranslationVector() const {
  return std::vector<double>(node_translation_block(0), node_translation_block(0) + 3 * num_nodes_);
}

int FrameParameters::GroupSize(ParameterGroup group) const {
  switch (group) {
    case kDofsGroup:
      return num_dofs_;
    case kTranslationGroup:
      return 3;
    case kNodeEulerGroup:
    case kNodeTranslationGroup:
      return 3 * num_nodes_;
    default:
      return 0;
  }
}

int FrameParameters::GroupsSize(unsigned groups) const {
  int size = 0;
  for (ParameterGroup g : {kDofsGroup, kTranslationGroup, kNodeEulerGroup, kNodeTranslationGroup})
    if (groups & g) size += GroupSize(g);
  return size;
}

int FrameParameters::GroupOffset(unsigned groups, ParameterGroup group) const {
  if (!(groups & group)) return -1;
  int offset = 0;
  for (ParameterGroup g : {kDofsGroup, kTranslationGroup, kNodeEulerGroup, kNodeTranslationGroup}) {
    if (g == group) return offset;
    if (groups & g) offset += GroupSize(g);
  }
  return -1;
}

bool FrameParameters::Locate(const double* value, ParameterGroup* group, int* index) const {
  const double* begin = values_.get();
  if (value < begin || value >= begin + num_dofs_ + 3 + 6 * num_nodes_) return false;
  int offset = static_cast<int>(value - begin);
  for (ParameterGroup g : {kDofsGroup, kTranslationGroup, kNodeEulerGroup, kNodeTranslationGroup}) {
    if (offset < GroupSize(g)) {
      *group = g;
      *index = offset;
      return true;
    }
    offset -= GroupSize(g);
  }
  return false;
}

}  // namespace deepcap
