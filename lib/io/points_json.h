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

// Coordinates beyond this are no point of a capture (10 km); the reader refuses them, naming the
// frame and the point, as it refuses non-numbers.
constexpr double kMaxPointMillimetres = 1e7;

FramePoints ReadFramePoints(const std::string& path);
FramePoints ParseFramePoints(const std::string& name, const std::string& contents);
void WriteFramePoints(const std::string& path, const FramePoints& points);

}  // namespace deepcap
