#include "render/boundary_vertices.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "io/mesh_io.h"
#include "render/rasterizer.h"
#include "render/render_test_util.h"
#include "test_data.h"

namespace deepcap {
namespace {

using testing::DdcPath;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// The mesh rendered (coverage and depth) and its vertices projected, with their depths.
struct Rendered {
  RasterBuffers buffers;
  std::vector<Eigen::Vector2d> projected;
  std::vector<double> depth;
};

Rendered Render(const Camera& camera, const Mesh& mesh) {
  Rendered r;
  Rasterizer rasterizer;
  rasterizer.Render(camera, mesh, mesh.vertices, RasterOutputs(), nullptr, &r.buffers);
  ProjectPoints(camera, mesh.vertices, kDefaultNearMm, &r.projected, &r.depth);
  return r;
}

TEST(BoundaryVerticesTest, WindowRuleOnHandMadeCoverage) {
  cv::Mat coverage = cv::Mat::zeros(20, 20, CV_8U);
  coverage(cv::Rect(5, 5, 10, 10)).setTo(255);  // pixels 5..14
  const std::vector<Eigen::Vector2d> projected = {
      {10, 10},           // 0: interior
      {5.2, 10},          // 1: rounds to column 5, its window reaches uncovered column 4
      {6.4, 6.4},         // 2: rounds to (6, 6): window 5..7 all covered
      {14.6, 10},         // 3: rounds to column 15 (uncovered)
      {2, 2},             // 4: far outside the body: all uncovered, a boundary vertex by the rule
      {-3, 10},           // 5: outside the image
      {std::nan(""), 3},  // 6: behind the camera
      {19.2, 0.3}};       // 7: image corner, window clipped to the image, all uncovered
  std::vector<int> boundary;
  FindBoundaryVertices(projected, coverage, &boundary);
  EXPECT_THAT(boundary, ElementsAre(1, 3, 4, 7));
}

TEST(BoundaryVerticesTest, BodyCutByTheImageBorderHasNoBorderVertices) {
  cv::Mat coverage = cv::Mat::zeros(20, 20, CV_8U);
  coverage(cv::Rect(0, 0, 10, 20)).setTo(255);  // columns 0..9, touching three borders
  std::vector<int> boundary;
  FindBoundaryVertices({{0, 0}, {0, 10}, {5, 19}, {9, 10}}, coverage, &boundary);
  EXPECT_THAT(boundary, ElementsAre(3));
}

TEST(BoundaryVerticesTest, RejectsWrongTypes) {
  std::vector<int> boundary;
  try {
    FindBoundaryVertices({{1, 1}}, cv::Mat::zeros(4, 4, CV_32F), &boundary);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("CV_8U"));
  }
  try {
    FindVisibleBoundaryVertices({{1, 1}}, {1.0, 2.0}, cv::Mat::zeros(4, 4, CV_8U),
                                cv::Mat::zeros(4, 4, CV_32F), 1.0, &boundary);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("one depth per projected vertex"));
  }
}

TEST(BoundaryVerticesTest, DdcBoundaryVerticesLieOnTheContour) {
  DEEPCAP_REQUIRE_FILE(DdcPath("ddc.obj"));
  const Mesh mesh = ReadObj(DdcPath("ddc.obj"));
  for (double angle : {0.0, M_PI / 2, 2.0}) {
    const Camera camera = testing::DdcCamera(mesh.Bounds().center(), angle);
    std::vector<Eigen::Vector2d> projected;
    ProjectPoints(camera, mesh.vertices, &projected);
    Rasterizer rasterizer;
    cv::Mat coverage;
    rasterizer.RenderCoverage(camera, mesh.faces, projected, &coverage);
    std::vector<int> boundary;
    FindBoundaryVertices(projected, coverage, &boundary);
    // Contour: covered pixels with an uncovered 8-neighbour.
    cv::Mat eroded, contour;
    cv::erode(coverage, eroded, cv::Mat::ones(3, 3, CV_8U), cv::Point(-1, -1), 1,
              cv::BORDER_CONSTANT, cv::Scalar(0));
    contour = coverage - eroded;
    double worst = 0;
    for (int i : boundary) {
      const Eigen::Vector2d& p = projected[i];
      double nearest = 1e9;
      for (int y = static_cast<int>(p[1]) - 3; y <= static_cast<int>(p[1]) + 3; ++y) {
        for (int x = static_cast<int>(p[0]) - 3; x <= static_cast<int>(p[0]) + 3; ++x) {
          if (x < 0 || y < 0 || x >= contour.cols || y >= contour.rows || !contour.at<uchar>(y, x))
            continue;
          nearest = std::min(nearest, (p - Eigen::Vector2d(x, y)).norm());
        }
      }
      worst = std::max(worst, nearest);
    }
    std::cout << "angle " << angle << ": " << boundary.size() << " boundary vertices of "
              << mesh.NumVertices() << ", contour pixels " << cv::countNonZero(contour)
              << ", worst distance to the contour " << worst << " px\n";
    EXPECT_GT(boundary.size(), 200u);
    EXPECT_LT(boundary.size(), mesh.vertices.size() / 3);
    EXPECT_LE(worst, 1.5);
  }
}

// A big square at 2000 mm and a small one at 3000 mm behind it, whose top-left corner sits just
// inside the big square's top-left corner, so three of its corners are boundary vertices by
// coverage alone although they are hidden.
TEST(BoundaryVerticesTest, DepthAwareVariantDropsHiddenVertices) {
  Camera camera;
  camera.width = camera.height = 100;
  camera.fx = camera.fy = 100;
  camera.cx = camera.cy = 50;
  auto at = [&](double u, double v, double z) {
    return Eigen::Vector3d((u - camera.cx) / camera.fx * z, (v - camera.cy) / camera.fy * z, z);
  };
  Mesh mesh;
  mesh.vertices = {at(19.5, 19.5, 2000), at(80.5, 19.5, 2000), at(80.5, 80.5, 2000),
                   at(19.5, 80.5, 2000), at(20.2, 20.2, 3000), at(40, 20.2, 3000),
                   at(40, 40, 3000),     at(20.2, 40, 3000)};
  mesh.faces = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  const Rendered rendered = Render(camera, mesh);
  const RasterBuffers& buffers = rendered.buffers;
  const std::vector<Eigen::Vector2d>& projected = rendered.projected;
  const std::vector<double>& depth = rendered.depth;
  std::vector<int> boundary;
  FindBoundaryVertices(projected, buffers.coverage, &boundary);
  EXPECT_THAT(boundary, ElementsAre(0, 1, 2, 3, 4, 5, 7));
  boundary.clear();
  FindVisibleBoundaryVertices(projected, depth, buffers.coverage, buffers.depth, 10.0, &boundary);
  EXPECT_THAT(boundary, ElementsAre(0, 1, 2, 3));
  // Nothing in front: the small square alone keeps its corners.
  mesh.faces = {{4, 5, 6}, {4, 6, 7}};
  const Rendered back = Render(camera, mesh);
  boundary.clear();
  FindVisibleBoundaryVertices(projected, depth, back.buffers.coverage, back.buffers.depth, 10.0,
                              &boundary);
  EXPECT_THAT(boundary, ElementsAre(4, 5, 6, 7));
}

TEST(BoundaryVerticesTest, DepthAwareVariantOnDdcIsASubset) {
  DEEPCAP_REQUIRE_FILE(DdcPath("ddc.obj"));
  const Mesh mesh = ReadObj(DdcPath("ddc.obj"));
  const Camera camera = testing::DdcCamera(mesh.Bounds().center(), M_PI / 2);  // from the side
  const Rendered rendered = Render(camera, mesh);
  const RasterBuffers& buffers = rendered.buffers;
  const std::vector<Eigen::Vector2d>& projected = rendered.projected;
  const std::vector<double>& depth = rendered.depth;
  std::vector<int> all, visible;
  FindBoundaryVertices(projected, buffers.coverage, &all);
  FindVisibleBoundaryVertices(projected, depth, buffers.coverage, buffers.depth, 20.0, &visible);
  std::cout << "side view: " << all.size() << " boundary vertices, " << visible.size()
            << " visible\n";
  EXPECT_TRUE(std::includes(all.begin(), all.end(), visible.begin(), visible.end()));
  EXPECT_GT(visible.size(), all.size() / 2);
}

}  // namespace
}  // namespace deepcap
