#include "render/boundary_vertices.h"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/error.h"

namespace deepcap {
namespace {

// Rounded pixel of a projection; false outside the image (NaN included).
// The 3x3 window around a projection's rounded pixel, clipped to the image; false when the
// pixel itself is outside.
struct Window {
  int x0, x1, y0, y1;
};

bool WindowAround(const Eigen::Vector2d& p, int width, int height, Window* window) {
  const double fx = std::floor(p[0] + 0.5), fy = std::floor(p[1] + 0.5);
  if (!(fx >= 0 && fx < width && fy >= 0 && fy < height)) return false;
  const int x = static_cast<int>(fx), y = static_cast<int>(fy);
  *window = {std::max(x - 1, 0), std::min(x + 1, width - 1), std::max(y - 1, 0),
             std::min(y + 1, height - 1)};
  return true;
}

// Window pixels outside the image are ignored (neither covered nor uncovered), so a body cut by
// the image border does not get boundary vertices along the border.
void CheckCoverage(const cv::Mat& coverage) {
  if (coverage.type() != CV_8U) throw Error("FindBoundaryVertices: coverage must be CV_8U");
}

}  // namespace

void FindBoundaryVertices(const std::vector<Eigen::Vector2d>& projected, const cv::Mat& coverage,
                          std::vector<int>* boundary) {
  CheckCoverage(coverage);
  const int width = coverage.cols, height = coverage.rows;
  const int num = static_cast<int>(projected.size());
  for (int i = 0; i < num; ++i) {
    Window w;
    if (!WindowAround(projected[i], width, height, &w)) continue;
    bool uncovered = false;
    for (int v = w.y0; v <= w.y1 && !uncovered; ++v) {
      const uchar* row = coverage.ptr<uchar>(v);
      for (int u = w.x0; u <= w.x1; ++u) uncovered |= row[u] == 0;
    }
    if (uncovered) boundary->push_back(i);
  }
}

void FindBoundaryVertices(const std::vector<Eigen::Vector2d>& projected,
                          const CoverageBox& coverage, std::vector<int>* boundary) {
  if (projected.size() != coverage.num_projected())
    throw Error("FindBoundaryVertices: the projections must be those the CoverageBox rendered");
  const size_t first = boundary->size();
  const cv::Rect& box = coverage.box();
  if (box.empty()) return;  // then no drawable vertex, so none in the image
  const int width = coverage.width(), height = coverage.height();
  const int num = static_cast<int>(projected.size());
  boundary->resize(first + num);
  int* out = boundary->data() + first;
  int count = 0;
  const uchar* framed = coverage.framed();
  const size_t stride = coverage.stride();
  // Bytes are 0 or 255; the window's three columns are the first three bytes of a 4-byte read.
  const uchar window_bytes[4] = {255, 255, 255, 0};
  uint32_t window_mask;
  std::memcpy(&window_mask, window_bytes, 4);
  for (int i = 0; i < num; ++i) {
    // floor(p + 0.5) inside the image, as WindowAround: for t >= 0 truncation is the floor, and
    // floor(t) < n exactly when t < n.
    const double tx = projected[i][0] + 0.5, ty = projected[i][1] + 0.5;
    if (!(tx >= 0 && tx < width && ty >= 0 && ty < height)) continue;
    // The window's top-left pixel (x - 1, y - 1) is framed pixel (x - box.x, y - box.y): inside
    // the framed buffer, as the box holds every vertex inside the image with a 2-pixel margin.
    const uchar* top = framed + static_cast<size_t>(static_cast<int>(ty) - box.y) * stride +
                       static_cast<size_t>(static_cast<int>(tx) - box.x);
    uint32_t r0, r1, r2;
    std::memcpy(&r0, top, 4);
    std::memcpy(&r1, top + stride, 4);
    std::memcpy(&r2, top + 2 * stride, 4);
    out[count] = i;
    count += (r0 & r1 & r2 & window_mask) != window_mask;
  }
  boundary->resize(first + count);
}

void ComputeBoundaryVertices(const Camera& camera, const std::vector<Eigen::Vector3i>& faces,
                             const std::vector<Eigen::Vector2d>& projected, CoverageBox* scratch,
                             std::vector<int>* boundary) {
  scratch->Render(camera, faces, projected);
  boundary->clear();
  FindBoundaryVertices(projected, *scratch, boundary);
}

BoundaryVertexFinder::BoundaryVertexFinder(const std::vector<Eigen::Vector3i>& faces)
    : faces_(faces), surface_(faces) {}

void BoundaryVertexFinder::Find(const Camera& camera, const std::vector<Eigen::Vector2d>& projected,
                                std::vector<int>* boundary) {
  coverage_.Render(camera, faces_, projected, &surface_);
  boundary->clear();
  FindBoundaryVertices(projected, coverage_, boundary);
}

void FindVisibleBoundaryVertices(const std::vector<Eigen::Vector2d>& projected,
                                 const std::vector<double>& vertex_depth, const cv::Mat& coverage,
                                 const cv::Mat& depth, double depth_tolerance_mm,
                                 std::vector<int>* boundary) {
  CheckCoverage(coverage);
  if (depth.type() != CV_32F || depth.size() != coverage.size())
    throw Error("FindVisibleBoundaryVertices: depth must be CV_32F of the coverage's size");
  if (vertex_depth.size() != projected.size())
    throw Error("FindVisibleBoundaryVertices: expected one depth per projected vertex");
  const int width = coverage.cols, height = coverage.rows;
  const int num = static_cast<int>(projected.size());
  for (int i = 0; i < num; ++i) {
    Window w;
    if (!WindowAround(projected[i], width, height, &w)) continue;
    bool uncovered = false, visible = false;
    for (int v = w.y0; v <= w.y1; ++v) {
      const uchar* row = coverage.ptr<uchar>(v);
      const float* z = depth.ptr<float>(v);
      for (int u = w.x0; u <= w.x1; ++u) {
        if (row[u] == 0) {
          uncovered = true;
        } else if (std::abs(vertex_depth[i] - z[u]) <= depth_tolerance_mm) {
          visible = true;
        }
      }
    }
    if (uncovered && visible) boundary->push_back(i);
  }
}

}  // namespace deepcap
