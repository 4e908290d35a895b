#include "losses/contour_pulls.h"

#include <algorithm>

namespace deepcap {

void ContourPulls::Assign(int num_cameras, int camera, const Camera& cam,
                          const std::vector<Eigen::Vector2d>& projected,
                          const std::vector<int>& boundary,
                          const std::vector<Eigen::Vector2d>& contour, double radius_px) {
  pulls_.resize(num_cameras);
  std::vector<ContourPull>& pulls = pulls_[camera];
  pulls.assign(projected.size(), ContourPull());
  // Bucket the boundary vertices' projections in cells of the pull radius.
  const double radius = radius_px;
  const int cols = static_cast<int>(cam.width / radius) + 1,
            rows = static_cast<int>(cam.height / radius) + 1;
  cells_.resize(cols * rows);
  for (std::vector<int>& cell : cells_) cell.clear();
  auto cell_of = [&](const Eigen::Vector2d& p, int* cx, int* cy) {
    *cx = std::clamp(static_cast<int>(p.x() / radius), 0, cols - 1);
    *cy = std::clamp(static_cast<int>(p.y() / radius), 0, rows - 1);
  };
  for (int i : boundary) {
    int cx, cy;
    cell_of(projected[i], &cx, &cy);
    cells_[cy * cols + cx].push_back(i);
  }
  for (const Eigen::Vector2d& p : contour) {
    int cx, cy, best = -1;
    double best_d2 = radius * radius;
    cell_of(p, &cx, &cy);
    for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, rows - 1); ++y) {
      for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, cols - 1); ++x) {
        for (int i : cells_[y * cols + x]) {
          const double d2 = (projected[i] - p).squaredNorm();
          if (d2 <= best_d2) best_d2 = d2, best = i;
        }
      }
    }
    if (best < 0) continue;
    ContourPull& pull = pulls[best];
    // Welford's update of the mean and the spread.
    ++pull.count;
    const Eigen::Vector2d delta = p - pull.mean;
    pull.mean += delta / pull.count;
    pull.spread += delta.dot(p - pull.mean);
  }
}

}  // namespace deepcap
