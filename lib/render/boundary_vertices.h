// Boundary vertices B_c of a projected mesh (DESIGN.md 4.3): vertex i is a boundary vertex in a
// camera when some pixel of the 3x3 window around its rounded projection is not covered by the
// mesh's coverage mask. The depth-aware variant also drops vertices hidden by other surfaces
// (vertex depth more than `depth_tolerance_mm` behind the rendered depth at its pixel).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "model/camera.h"
#include "render/rasterizer.h"

namespace deepcap {

// Appends to `boundary` the indices of boundary vertices given their projections and the mesh's
// coverage (CV_8U). Vertices projecting outside the image (or NaN) are not boundary vertices;
// window pixels outside the image are ignored, so a body cut by the image border gets no boundary
// vertices along the border.
void FindBoundaryVertices(const std::vector<Eigen::Vector2d>& projected, const cv::Mat& coverage,
                          std::vector<int>* boundary);

// The same vertices, appended in the same (increasing) order, from a CoverageBox's coverage: as
// FindBoundaryVertices on the full image that CoverageBox::CopyTo gives, but it reads only the box
// (the frame stands for the pixels outside the image) and does not branch on the window.
// `projected` must be the projections `coverage` last rendered (their count is checked).
void FindBoundaryVertices(const std::vector<Eigen::Vector2d>& projected,
                          const CoverageBox& coverage, std::vector<int>* boundary);

// The boundary vertex set B_c of a mesh in one camera, fast: CoverageBox::Render (triangles), then
// the FindBoundaryVertices above. `boundary` is replaced (not appended to) by exactly the
// vertices that RenderCoverage followed by FindBoundaryVertices give; `scratch` keeps the box's
// coverage (scratch->coverage(), scratch->box()) until its next use. One scratch may serve every
// camera in turn (one per thread). No heap allocation once `scratch` and `boundary` have been
// sized by a call with as large a box and as many vertices.
void ComputeBoundaryVertices(const Camera& camera, const std::vector<Eigen::Vector3i>& faces,
                             const std::vector<Eigen::Vector2d>& projected, CoverageBox* scratch,
                             std::vector<int>* boundary);

// The same for one mesh topology, faster on closed surfaces (the DDC template is one): built
// once per mesh (copies the faces and pairs their edges, ClosedSurface), then Find per camera and
// evaluation. Find takes CoverageBox's contour path whenever the faces are closed and every
// projection is finite (no vertex behind the camera), else the triangle path; the vertices are
// exactly those of RenderCoverage + FindBoundaryVertices either way. Not thread-safe (one finder
// per thread); no heap allocation once warmed up as ComputeBoundaryVertices.
class BoundaryVertexFinder {
 public:
  explicit BoundaryVertexFinder(const std::vector<Eigen::Vector3i>& faces);

  // `projected`: one pixel per mesh vertex (ProjectPoints; NaN behind the camera).
  void Find(const Camera& camera, const std::vector<Eigen::Vector2d>& projected,
            std::vector<int>* boundary);

  bool closed_surface() const { return surface_.closed(); }
  // The coverage of the last Find (its box, contour or triangle path, full image by CopyTo).
  const CoverageBox& coverage() const { return coverage_; }

 private:
  std::vector<Eigen::Vector3i> faces_;
  ClosedSurface surface_;
  CoverageBox coverage_;
};

// Depth-aware: also requires camera depth of the vertex within `depth_tolerance_mm` of `depth`
// (CV_32F) at one of the window's covered pixels.
void FindVisibleBoundaryVertices(const std::vector<Eigen::Vector2d>& projected,
                                 const std::vector<double>& vertex_depth, const cv::Mat& coverage,
                                 const cv::Mat& depth, double depth_tolerance_mm,
                                 std::vector<int>* boundary);

}  // namespace deepcap
