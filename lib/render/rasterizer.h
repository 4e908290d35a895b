// CPU rasteriser of a triangle mesh in one camera. Pixel centres at integer coordinates
// (OpenCV), a pixel is covered when its centre lies inside a projected triangle (top-left fill
// rule, so shared edges are covered exactly once). Depth is camera z in mm; the nearest triangle
// wins. Buffers are reused between calls (no allocation once sized).
//
// Projected vertices are snapped to 1/256 px and the edge functions are evaluated exactly in
// 64-bit integers, so the fill rule holds exactly; triangles with a vertex farther than 2^20 px
// from the image origin are skipped (such a vertex is practically on the camera plane).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "model/camera.h"
#include "model/mesh.h"

namespace deepcap {

// Points at or closer than this camera depth count as behind the camera.
constexpr double kDefaultNearMm = 1.0;

struct RasterOutputs {
  bool depth = true;     // depth, triangle id and barycentrics (needed by normals, colour)
  bool normals = false;  // interpolated vertex normals, camera frame
  bool colour = false;   // textured (or per-vertex coloured) Lambert-shaded image
};

// Buffers not asked for by RasterOutputs are left untouched. Empty pixels hold: coverage 0,
// depth +inf, triangle_id -1, barycentrics 0, normals 0, colour Shading::background.
struct RasterBuffers {
  cv::Mat coverage;      // CV_8U, 255 where covered
  cv::Mat depth;         // CV_32F, camera z (mm); +inf where empty
  cv::Mat triangle_id;   // CV_32S, -1 where empty
  cv::Mat barycentrics;  // CV_32FC3, perspective-correct weights of the face's vertices 0, 1, 2
  cv::Mat normals;       // CV_32FC3, unit normal in the camera frame (mesh orientation, not
                         // flipped towards the camera)
  cv::Mat colour;        // CV_8UC3 (BGR)
};

// Colour = albedo * (ambient + diffuse * max(0, n . l)), with n the interpolated normal turned
// to face the camera (two-sided lighting). Albedo: bilinear texture look-up when `texture` is set
// and the mesh has texcoords (OBJ convention: v = 0 is the bottom row, texcoords clamped to the
// image), else `vertex_rgb` when it has one colour per vertex, else white.
struct Shading {
  Eigen::Vector3d light_direction_in_camera = Eigen::Vector3d(0, 0, -1);  // towards the light
  double ambient = 0.3;
  double diffuse = 0.7;
  cv::Mat texture;                          // CV_8UC3 BGR; used with the mesh's texcoords
  std::vector<Eigen::Vector3f> vertex_rgb;  // per-vertex colours in [0, 1] when no texture
  cv::Vec3b background = cv::Vec3b(0, 0, 0);
};

class Rasterizer {
 public:
  // Rasterises `vertices_in_world` (one per mesh vertex) with the faces of `mesh`. Triangles
  // behind the camera (any vertex with z <= near_mm) are skipped. Barycentrics are
  // perspective-correct (camera-frame point = sum of weights times the vertices); depth is
  // 1 / (screen-space interpolation of 1/z), the exact plane depth for an undistorted camera.
  // `shading` may be null (defaults).
  void Render(const Camera& camera, const Mesh& mesh,
              const std::vector<Eigen::Vector3d>& vertices_in_world, const RasterOutputs& what,
              const Shading* shading, RasterBuffers* out);

  // Coverage only (the fast path used by the silhouette term; same pixels as Render). Triangles
  // with a non-finite projected vertex (ProjectPoints marks points behind the camera with NaN)
  // are skipped. Face indices must be valid for `projected` (not checked: hot path).
  void RenderCoverage(const Camera& camera, const std::vector<Eigen::Vector3i>& faces,
                      const std::vector<Eigen::Vector2d>& projected, cv::Mat* coverage);

  double near_mm = kDefaultNearMm;

 private:
  std::vector<Eigen::Vector2d> projected_;
  std::vector<double> depth_;
  std::vector<Eigen::Vector3d> vertices_in_camera_;
  std::vector<Eigen::Vector3d> normals_in_camera_;
};

// The edges of a triangle mesh paired for CoverageBox's contour path: each directed edge a -> b
// of a face (in the face's order 0 -> 1 -> 2 -> 0) with an occurrence of its reverse b -> a in
// another (or the same) face. closed() is false when some directed edge occurs more often than
// its reverse: the faces do not form closed, consistently oriented surfaces. Built once per mesh
// (sorts the 3F directed edges).
class ClosedSurface {
 public:
  struct EdgePair {
    int a, b;     // vertices
    int face_ab;  // the face with a -> b
    int face_ba;  // the face with b -> a
  };

  ClosedSurface() = default;
  explicit ClosedSurface(const std::vector<Eigen::Vector3i>& faces);

  bool closed() const { return closed_; }
  size_t num_faces() const { return num_faces_; }
  // Empty unless closed(); edges from a vertex to itself are left out.
  const std::vector<EdgePair>& edges() const { return edges_; }

 private:
  bool closed_ = false;
  size_t num_faces_ = 0;
  std::vector<EdgePair> edges_;
};

// RenderCoverage restricted to the box of the projected vertices: the silhouette term's hot path
// (BoundaryVertexFinder and ComputeBoundaryVertices in boundary_vertices.h). The covered pixels
// are exactly those of RenderCoverage, but only the box is cleared and kept: the bounding box of
// the finite projections, grown by 2 pixels and clipped to the image. Every image pixel outside
// the box is uncovered. The buffer has a one-pixel frame around the box that holds 255: where the
// box touches the image border the frame stands for the pixels outside the image, which the
// boundary window ignores. Buffers are reused (no heap allocation once sized for the largest box
// and contour).
//
// Two ways to the same pixels, both on RenderCoverage's snapped vertices (1/256 px) and exact
// integer edge functions:
//  - triangles: every triangle, small ones tested a block of 4, 8 or 16 pixels at a time (SSE2,
//    or AVX2 where the processor has it), large ones by RenderCoverage's scan-line walker;
//  - contours, when a closed ClosedSurface of the faces is given and every projection is finite
//    and within 2^20 px: only the edges where the orientation of the projected faces flips
//    (the silhouette and the folds, about 1000 of the DDC actor's 16 536) are walked; each
//    crossing adds +-1 at its column, and a prefix sum along each row gives the number of
//    front-facing triangles over each pixel, covered where it is >= 1. Exact by the argument in
//    rasterizer.cc (above CoverageBox::DrawContours). On the DDC actor in 14 cameras, one core:
//    1.75 ms against 5.4 ms for the triangles and 17 ms for RenderCoverage + FindBoundaryVertices.
class CoverageBox {
 public:
  // Face indices must be valid for `projected` (not checked: hot path); triangles with a
  // non-finite projected vertex are skipped, as in RenderCoverage. `surface`, when given, must
  // have been built from these `faces` (their count is checked).
  void Render(const Camera& camera, const std::vector<Eigen::Vector3i>& faces,
              const std::vector<Eigen::Vector2d>& projected,
              const ClosedSurface* surface = nullptr);

  int width() const { return width_; }  // of the image of the last Render
  int height() const { return height_; }
  // In image pixels; empty when no projection is near the image.
  const cv::Rect& box() const { return box_; }
  // Whether the last Render took the contour path.
  bool used_contours() const { return used_contours_; }
  // CV_8U (0 or 255), box()'s size: a header on the buffer, valid until the next Render.
  cv::Mat coverage() const;
  // The full image (width() x height(), CV_8U): equal to RenderCoverage's result.
  void CopyTo(cv::Mat* full) const;
  // The buffer at image pixel (box().x - 1, box().y - 1), the frame's corner; rows of `stride()`
  // bytes, box().height + 2 of them, each readable for box().width + 2 + 16 bytes.
  const uchar* framed() const { return buffer_.data(); }
  size_t stride() const { return stride_; }
  // How many projections the last Render was given.
  size_t num_projected() const { return num_projected_; }

  // Tests: false makes the triangle path use its SSE2 blocks even where the processor has AVX2
  // (the default, true, takes AVX2 where available). Process-wide.
  static void AllowAvx2(bool allowed);

 private:
  void DrawTriangles(const std::vector<Eigen::Vector3i>& faces,
                     const std::vector<Eigen::Vector2d>& projected);
  void DrawContours(const std::vector<Eigen::Vector3i>& faces,
                    const std::vector<Eigen::Vector2d>& projected, const ClosedSurface& surface);
  void FrameBuffer();  // the frame of 255 around the (cleared) box

  int width_ = 0, height_ = 0;
  size_t num_projected_ = 0;
  cv::Rect box_;
  bool used_contours_ = false;
  size_t stride_ = 0;
  std::vector<uchar> buffer_;
  std::vector<int32_t> snapped_;  // per vertex x, y in 1/256 px; INT32_MIN when not drawable
  std::vector<int> lists_;        // triangles: faces to draw, by kind
  std::vector<uchar> front_;      // contours: per face, positive area in the image
  std::vector<int> contour_;      // contours: edge pairs whose faces differ in orientation
  std::vector<int> row_first_, row_last_;  // contours: per box row, the columns crossed
  std::vector<int> row_crossings_;         // contours: per box row, how many crossings
};

// Projects world points with the camera (distortion included). Points with camera z <= near_mm
// (behind the camera) get NaN pixels, which RenderCoverage and FindBoundaryVertices skip.
void ProjectPoints(const Camera& camera, const std::vector<Eigen::Vector3d>& points_in_world,
                   std::vector<Eigen::Vector2d>* pixels);
// Also returns the camera depth (z, mm) of every point when `depth_mm` is not null.
void ProjectPoints(const Camera& camera, const std::vector<Eigen::Vector3d>& points_in_world,
                   double near_mm, std::vector<Eigen::Vector2d>* pixels,
                   std::vector<double>* depth_mm);

}  // namespace deepcap
