// Named 3D points per frame: {"<frame>": {"<name>": [x, y, z]}} in world millimetres (the layout
// of pose outputs and of gt/landmarks3d.json).
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace deepcap {

using NamedPoints = std::vector<std::pair<std::string, Eigen::Vector3d>>;
using FramePoints = std::map<int, NamedPoints>;

FramePoints ReadFramePoints(const std::string& path);
FramePoints ParseFramePoints(const std::string& name, const std::string& contents);
void WriteFramePoints(const std::string& path, const FramePoints& points);

}  // namespace deepcap
