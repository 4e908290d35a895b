#include "io/bvh_writer.h"

#include <cmath>
#include <cstdio>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/rotation.h"

namespace deepcap {
namespace {

// `angle` plus the whole turns that bring it closest to `near`.
double Unwrap(double angle, double near) {
  return angle + 2.0 * M_PI * std::round((near - angle) / (2.0 * M_PI));
}

void AppendNumber(std::string* out, double value, int decimals) {
  char text[64];
  // No "-0.0000" for values that round to zero.
  const double scale = std::pow(10.0, decimals);
  if (std::round(value * scale) == 0.0) value = 0.0;
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  *out += text;
}

}  // namespace

Eigen::Vector3d BvhEulerZYX(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& previous) {
  const Eigen::Vector3d xyz = RotationMatrixToEulerZYX(rotation);  // (x, y, z)
  // Rz(z + pi) Ry(pi - y) Rx(x + pi) is the same rotation.
  const Eigen::Vector3d solutions[2] = {
      Eigen::Vector3d(xyz.z(), xyz.y(), xyz.x()),
      Eigen::Vector3d(xyz.z() + M_PI, M_PI - xyz.y(), xyz.x() + M_PI)};
  Eigen::Vector3d best;
  double best_distance = INFINITY;
  for (const Eigen::Vector3d& s : solutions) {
    Eigen::Vector3d u;
    for (int k = 0; k < 3; ++k) u[k] = Unwrap(s[k], previous[k]);
    const double distance = (u - previous).squaredNorm();
    if (distance < best_distance) {
      best_distance = distance;
      best = u;
    }
  }
  return best;
}

BvhWriteReport WriteBvh(const std::string& path, const ExportSkeleton& skeleton,
                        const std::vector<std::vector<RigidTransformd>>& poses,
                        const BvhWriteOptions& options) {
  if (poses.empty()) throw Error(path + ": expected at least one frame to write");
  const std::vector<int> roots = skeleton.Roots();
  if (roots.size() != 1)
    throw Error(path + ": BVH holds one root joint; the skeleton has " +
                std::to_string(roots.size()));
  if (!(options.mm_per_unit > 0) || !(options.frame_time_s > 0))
    throw Error(path + ": expected a positive unit and frame time");
  const int n = skeleton.NumJoints();
  const std::vector<ExportJoint>& joints = skeleton.joints();
  const double unit = 1.0 / options.mm_per_unit;
  // Decimals that keep positions to 1e-4 mm in the chosen unit.
  const int position_decimals =
      std::max(0, static_cast<int>(std::ceil(4.0 + std::log10(options.mm_per_unit) - 1e-9)));

  // Offsets from the first frame; every frame must agree (fixed bone lengths).
  BvhWriteReport report;
  report.joints = n;
  report.frames = static_cast<int>(poses.size());
  std::vector<Eigen::Vector3d> offsets(n, Eigen::Vector3d::Zero());
  for (int j = 0; j < n; ++j) {
    if (joints[j].parent < 0) continue;
    offsets[j] = skeleton.Local(poses[0], j).translation;
    for (size_t f = 1; f < poses.size(); ++f) {
      const double change = (skeleton.Local(poses[f], j).translation - offsets[j]).norm();
      report.max_offset_change_mm = std::max(report.max_offset_change_mm, change);
      if (change > options.offset_tolerance_mm) {
        char text[64];
        std::snprintf(text, sizeof(text), "%.3f", change);
        throw Error(path + ": joint '" + joints[j].name + "' moves " + text +
                    " mm against its parent joint '" + joints[joints[j].parent].name +
                    "' between frames 0 and " + std::to_string(f) +
                    " (a DOF drives a prismatic joint); BVH offsets are fixed: expected bones of "
                    "constant length (export --format=gltf animates them)");
      }
    }
  }
  std::vector<std::vector<int>> children(n);
  for (int j = 0; j < n; ++j)
    if (joints[j].parent >= 0) children[joints[j].parent].push_back(j);

  WriteFileAtomically(path, [&](std::ostream& out) {
    std::string text = "HIERARCHY\n";
    // Depth-first, children in export order; `order` is the channel order of the frame lines.
    std::vector<int> order;
    std::vector<std::pair<int, int>> stack = {{roots[0], 0}};  // (joint, depth); -1: close brace
    while (!stack.empty()) {
      const auto [j, depth] = stack.back();
      stack.pop_back();
      if (j < 0) {
        text += std::string(2 * depth, ' ') + "}\n";
        continue;
      }
      const std::string indent(2 * depth, ' ');
      text += indent + (depth == 0 ? "ROOT " : "JOINT ") + joints[j].name + "\n" + indent + "{\n";
      text += indent + "  OFFSET";
      for (int k = 0; k < 3; ++k) {
        text += " ";
        AppendNumber(&text, offsets[j][k] * unit, position_decimals);
      }
      text += "\n" + indent +
              (depth == 0 ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation "
                            "Xrotation\n"
                          : "  CHANNELS 3 Zrotation Yrotation Xrotation\n");
      order.push_back(j);
      if (children[j].empty()) {
        text += indent + "  End Site\n" + indent + "  {\n" + indent + "    OFFSET 0 0 0\n" +
                indent + "  }\n";
      }
      stack.emplace_back(-1, depth);
      for (auto it = children[j].rbegin(); it != children[j].rend(); ++it)
        stack.emplace_back(*it, depth + 1);
    }
    char header[96];
    std::snprintf(header, sizeof(header), "MOTION\nFrames: %zu\nFrame Time: %.8f\n", poses.size(),
                  options.frame_time_s);
    text += header;
    out << text;
    std::vector<Eigen::Vector3d> previous(n, Eigen::Vector3d::Zero());
    std::string line;
    for (const std::vector<RigidTransformd>& pose : poses) {
      line.clear();
      for (int j : order) {
        const RigidTransformd local = skeleton.Local(pose, j);
        if (joints[j].parent < 0) {
          for (int k = 0; k < 3; ++k) {
            AppendNumber(&line, local.translation[k] * unit, position_decimals);
            line += ' ';
          }
        }
        previous[j] = BvhEulerZYX(local.rotation, previous[j]);
        for (int k = 0; k < 3; ++k) {
          AppendNumber(&line, previous[j][k] * 180.0 / M_PI, 6);
          line += ' ';
        }
      }
      line.back() = '\n';
      out << line;
    }
  });
  return report;
}

}  // namespace deepcap
