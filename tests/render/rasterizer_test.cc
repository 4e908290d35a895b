#include "render/rasterizer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "io/mesh_io.h"
#include "render/render_test_util.h"
#include "test_data.h"

namespace deepcap {
namespace {

using testing::DdcCamera;
using testing::DdcPath;

Camera SimpleCamera(int width = 100, int height = 100, double focal = 100.0) {
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = camera.fy = focal;
  camera.cx = width / 2.0;
  camera.cy = height / 2.0;
  return camera;  // identity pose: camera frame = world frame
}

// World point at camera depth z that projects onto `pixel` (identity pose).
Eigen::Vector3d PointAt(const Camera& camera, double u, double v, double z) {
  return Eigen::Vector3d((u - camera.cx) / camera.fx * z, (v - camera.cy) / camera.fy * z, z);
}

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

struct CoverageComparison {
  int covered = 0;                 // pixels the rasteriser covers
  int contour = 0;                 // of those, pixels with an uncovered 4-neighbour
  int disagreements = 0;           // pixels where the rasteriser and the reference differ
  int only_reference = 0;          // disagreements covered by the reference only
  int beyond_half_pixel = 0;       // disagreements farther than 0.5 px from every edge
  double worst_edge_distance = 0;  // largest distance of a disagreeing pixel centre to an edge
};

// Union of cv::fillConvexPoly of the projected triangles (8 fractional bits). OpenCV also draws
// each outline with cv::line, so this covers the pixels the edges pass through as well as those
// with their centre inside: a superset of centre sampling by up to about half a pixel.
cv::Mat FillConvexPolyCoverage(const Camera& camera, const std::vector<Eigen::Vector3i>& faces,
                               const std::vector<Eigen::Vector2d>& projected) {
  cv::Mat reference = cv::Mat::zeros(camera.height, camera.width, CV_8U);
  for (const Eigen::Vector3i& f : faces) {
    cv::Point corners[3];
    for (int k = 0; k < 3; ++k) {
      corners[k] = cv::Point(static_cast<int>(std::lround(projected[f[k]][0] * 256)),
                             static_cast<int>(std::lround(projected[f[k]][1] * 256)));
    }
    cv::fillConvexPoly(reference, corners, 3, cv::Scalar(255), cv::LINE_8, 8);
  }
  return reference;
}

// Brute force centre sampling in double precision (edges inclusive, no snapping).
cv::Mat CentreSampledCoverage(const Camera& camera, const std::vector<Eigen::Vector3i>& faces,
                              const std::vector<Eigen::Vector2d>& projected) {
  cv::Mat reference = cv::Mat::zeros(camera.height, camera.width, CV_8U);
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a[0] * b[1] - a[1] * b[0];
  };
  for (const Eigen::Vector3i& f : faces) {
    const Eigen::Vector2d &a = projected[f[0]], &b = projected[f[1]], &c = projected[f[2]];
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a[0], b[0], c[0]}))));
    const int x1 = std::min(camera.width - 1, static_cast<int>(std::max({a[0], b[0], c[0]})) + 1);
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a[1], b[1], c[1]}))));
    const int y1 = std::min(camera.height - 1, static_cast<int>(std::max({a[1], b[1], c[1]})) + 1);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d p(x, y);
        const double e0 = cross(b - a, p - a), e1 = cross(c - b, p - b), e2 = cross(a - c, p - c);
        if ((e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0))
          reference.at<uchar>(y, x) = 255;
      }
    }
  }
  return reference;
}

CoverageComparison CompareCoverage(const Camera& camera, const std::vector<Eigen::Vector3i>& faces,
                                   const std::vector<Eigen::Vector2d>& projected,
                                   const cv::Mat& reference) {
  Rasterizer rasterizer;
  cv::Mat coverage;
  rasterizer.RenderCoverage(camera, faces, projected, &coverage);
  CoverageComparison result;
  result.covered = cv::countNonZero(coverage);
  cv::Mat eroded;
  cv::erode(coverage, eroded, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)));
  result.contour = result.covered - cv::countNonZero(eroded);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      if (coverage.at<uchar>(y, x) == reference.at<uchar>(y, x)) continue;
      ++result.disagreements;
      const Eigen::Vector2d p(x, y);
      double nearest = 1e9;
      for (const Eigen::Vector3i& f : faces) {
        for (int k = 0; k < 3; ++k) {
          nearest =
              std::min(nearest, DistanceToSegment(p, projected[f[k]], projected[f[(k + 1) % 3]]));
        }
      }
      result.worst_edge_distance = std::max(result.worst_edge_distance, nearest);
      result.beyond_half_pixel += nearest > 0.5;
      result.only_reference += reference.at<uchar>(y, x) != 0;
    }
  }
  return result;
}

void Print(const std::string& what, const CoverageComparison& r) {
  std::cout << what << ": covered " << r.covered << " (contour " << r.contour << "), disagreements "
            << r.disagreements << " (reference only " << r.only_reference << ", beyond 0.5 px "
            << r.beyond_half_pixel << "), worst edge distance " << r.worst_edge_distance << " px\n";
}

// fillConvexPoly: the rasteriser's pixels are a subset; the extra ones are a thin ring along the
// outline (measured: all within 0.68 px of an edge, 95% within 0.5 px; about 0.5 to 0.7 of the
// contour length, i.e. 1.7% of the DDC body's pixels, 14% for the small random triangles).
void ExpectFillConvexPolyAgreement(const CoverageComparison& r) {
  EXPECT_EQ(r.only_reference, r.disagreements);  // never covers a pixel fillConvexPoly leaves
  EXPECT_LE(r.worst_edge_distance, 0.75);
  EXPECT_LE(r.beyond_half_pixel, 0.1 * r.disagreements);
  EXPECT_LE(r.disagreements, r.contour);  // at most a one-pixel ring
}

// Centre sampling: differences only from snapping to 1/256 px and from pixels exactly on edges.
void ExpectCentreSampledAgreement(const CoverageComparison& r) {
  EXPECT_LE(r.disagreements, 0.005 * r.covered);
  EXPECT_LE(r.worst_edge_distance, 0.01);
}

TEST(RasterizerTest, CoverageAgreesWithReferencesOnRandomTriangles) {
  const Camera camera = SimpleCamera(320, 240);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> centre_x(-20, 340), centre_y(-20, 260), unit(-1, 1);
  std::uniform_real_distribution<double> radius(1.5, 40);
  std::vector<Eigen::Vector2d> projected;
  std::vector<Eigen::Vector3i> faces;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector2d c(centre_x(rng), centre_y(rng));
    const double r = radius(rng);
    const int base = static_cast<int>(projected.size());
    for (int k = 0; k < 3; ++k) projected.push_back(c + r * Eigen::Vector2d(unit(rng), unit(rng)));
    faces.emplace_back(base, base + 1, base + 2);
  }
  const CoverageComparison fill =
      CompareCoverage(camera, faces, projected, FillConvexPolyCoverage(camera, faces, projected));
  Print("random, fillConvexPoly", fill);
  EXPECT_GT(fill.covered, 20000);
  ExpectFillConvexPolyAgreement(fill);
  const CoverageComparison exact =
      CompareCoverage(camera, faces, projected, CentreSampledCoverage(camera, faces, projected));
  Print("random, centre sampled", exact);
  ExpectCentreSampledAgreement(exact);
}

TEST(RasterizerTest, CoverageAgreesWithReferencesOnDdc) {
  DEEPCAP_REQUIRE_FILE(DdcPath("ddc.obj"));
  const Mesh mesh = ReadObj(DdcPath("ddc.obj"));
  const Camera camera = DdcCamera(mesh.Bounds().center());
  std::vector<Eigen::Vector2d> projected;
  ProjectPoints(camera, mesh.vertices, &projected);
  const CoverageComparison fill = CompareCoverage(
      camera, mesh.faces, projected, FillConvexPolyCoverage(camera, mesh.faces, projected));
  Print("ddc, fillConvexPoly", fill);
  EXPECT_GT(fill.covered, 100000);
  ExpectFillConvexPolyAgreement(fill);
  const CoverageComparison exact = CompareCoverage(
      camera, mesh.faces, projected, CentreSampledCoverage(camera, mesh.faces, projected));
  Print("ddc, centre sampled", exact);
  ExpectCentreSampledAgreement(exact);
}

int Count(const Camera& camera, const std::vector<Eigen::Vector3i>& faces,
          const std::vector<Eigen::Vector2d>& projected) {
  Rasterizer rasterizer;
  cv::Mat coverage;
  rasterizer.RenderCoverage(camera, faces, projected, &coverage);
  return cv::countNonZero(coverage);
}

TEST(RasterizerTest, TopLeftRuleOnPixelAlignedSquare) {
  const Camera camera = SimpleCamera(50, 50);
  // Edges through pixel centres: the left and top edges are in, the right and bottom ones out.
  const std::vector<Eigen::Vector2d> projected = {{10, 10}, {30, 10}, {30, 30}, {10, 30}};
  const std::vector<Eigen::Vector3i> faces = {{0, 1, 2}, {0, 2, 3}};
  Rasterizer rasterizer;
  cv::Mat coverage;
  rasterizer.RenderCoverage(camera, faces, projected, &coverage);
  EXPECT_EQ(cv::countNonZero(coverage), 400);
  EXPECT_EQ(coverage.at<uchar>(10, 10), 255);
  EXPECT_EQ(coverage.at<uchar>(29, 29), 255);
  EXPECT_EQ(coverage.at<uchar>(10, 30), 0);
  EXPECT_EQ(coverage.at<uchar>(30, 10), 0);
  // The diagonal passes through pixel centres; it belongs to exactly one triangle.
  EXPECT_EQ(Count(camera, {faces[0]}, projected) + Count(camera, {faces[1]}, projected), 400);
  // Orientation does not matter.
  EXPECT_EQ(Count(camera, {{0, 2, 1}, {0, 3, 2}}, projected), 400);
}

TEST(RasterizerTest, SharedEdgesCoveredExactlyOnce) {
  const Camera camera = SimpleCamera(64, 64);
  // A polygon triangulated two ways: as a fan around an inner point and as a fan from a corner.
  // Per-triangle counts add up to the union in both cases (no pixel twice), and the unions agree
  // (no pixel lost).
  std::vector<Eigen::Vector2d> projected = {{31.3, 30.7}};
  for (int k = 0; k < 7; ++k) {
    const double a = 2 * M_PI * k / 7 + 0.1;
    projected.emplace_back(31.3 + 25 * std::cos(a), 30.7 + 22 * std::sin(a));
  }
  std::vector<Eigen::Vector3i> centre_fan, corner_fan;
  for (int k = 0; k < 7; ++k) centre_fan.emplace_back(0, 1 + k, 1 + (k + 1) % 7);
  for (int k = 1; k < 6; ++k) corner_fan.emplace_back(1, 1 + k, 2 + k);
  int centre_sum = 0, corner_sum = 0;
  for (const auto& f : centre_fan) centre_sum += Count(camera, {f}, projected);
  for (const auto& f : corner_fan) corner_sum += Count(camera, {f}, projected);
  const int area = Count(camera, centre_fan, projected);
  EXPECT_EQ(centre_sum, area);
  EXPECT_EQ(corner_sum, area);
  EXPECT_EQ(Count(camera, corner_fan, projected), area);
  EXPECT_NEAR(area, 7 * 0.5 * 25 * 22 * std::sin(2 * M_PI / 7), 60);
}

TEST(RasterizerTest, TrianglesBehindTheCameraAreSkipped) {
  const Camera camera = SimpleCamera();
  Mesh mesh;
  mesh.vertices = {PointAt(camera, 20, 20, 1000), PointAt(camera, 80, 20, 1000),
                   Eigen::Vector3d(0, 50, -500)};
  mesh.faces = {{0, 1, 2}};
  std::vector<Eigen::Vector2d> projected;
  ProjectPoints(camera, mesh.vertices, &projected);
  EXPECT_TRUE(std::isnan(projected[2][0]));
  Rasterizer rasterizer;
  RasterBuffers buffers;
  rasterizer.Render(camera, mesh, mesh.vertices, RasterOutputs(), nullptr, &buffers);
  EXPECT_EQ(cv::countNonZero(buffers.coverage), 0);
  cv::Mat coverage;
  rasterizer.RenderCoverage(camera, mesh.faces, projected, &coverage);
  EXPECT_EQ(cv::countNonZero(coverage), 0);
}

TEST(RasterizerTest, DepthIsThePlaneDepth) {
  const Camera camera = SimpleCamera();
  // The plane z = 1000 + 0.5 x. Along the ray of pixel (u, v), x = z (u - cx) / fx, so
  // z = 1000 / (1 - 0.5 (u - 50) / 100), e.g. 1000 at u = 50, 1000 / 0.9 at u = 70.
  auto on_plane = [&](double u, double v) {
    const double z = 1000 / (1 - 0.5 * (u - camera.cx) / camera.fx);
    return PointAt(camera, u, v, z);
  };
  Mesh mesh;
  mesh.vertices = {on_plane(10, 10), on_plane(90, 15), on_plane(40, 90)};
  mesh.faces = {{0, 1, 2}};
  Rasterizer rasterizer;
  RasterBuffers buffers;
  rasterizer.Render(camera, mesh, mesh.vertices, RasterOutputs(), nullptr, &buffers);
  EXPECT_NEAR(buffers.depth.at<float>(40, 50), 1000.0, 1e-3);
  EXPECT_NEAR(buffers.depth.at<float>(40, 70), 1000.0 / 0.9, 1e-3);
  EXPECT_NEAR(buffers.depth.at<float>(30, 30), 1000.0 / 1.1, 1e-3);
  EXPECT_EQ(buffers.triangle_id.at<int>(40, 50), 0);
  EXPECT_TRUE(std::isinf(buffers.depth.at<float>(1, 1)));
  EXPECT_EQ(buffers.triangle_id.at<int>(1, 1), -1);
  EXPECT_EQ(buffers.coverage.at<uchar>(1, 1), 0);
  EXPECT_EQ(buffers.coverage.at<uchar>(40, 50), 255);
}

TEST(RasterizerTest, BarycentricsReproduceThePixel) {
  const Camera camera = SimpleCamera(120, 100, 90);
  Mesh mesh;
  mesh.vertices = {Eigen::Vector3d(-300, -250, 800), Eigen::Vector3d(400, -100, 1500),
                   Eigen::Vector3d(-50, 350, 1100)};
  mesh.faces = {{0, 1, 2}};
  Rasterizer rasterizer;
  RasterBuffers buffers;
  rasterizer.Render(camera, mesh, mesh.vertices, RasterOutputs(), nullptr, &buffers);
  int checked = 0;
  double worst = 0;
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      if (buffers.triangle_id.at<int>(y, x) < 0) continue;
      const cv::Vec3f b = buffers.barycentrics.at<cv::Vec3f>(y, x);
      EXPECT_NEAR(b[0] + b[1] + b[2], 1.0, 1e-5);
      const Eigen::Vector3d point =
          b[0] * mesh.vertices[0] + b[1] * mesh.vertices[1] + b[2] * mesh.vertices[2];
      worst = std::max(worst, (camera.Project(point) - Eigen::Vector2d(x, y)).norm());
      EXPECT_NEAR(point[2], buffers.depth.at<float>(y, x), 1e-2);
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_LT(worst, 0.01);  // vertices are snapped to 1/256 px
}

TEST(RasterizerTest, NearestTriangleWins) {
  const Camera camera = SimpleCamera();
  Mesh mesh;
  mesh.vertices = {PointAt(camera, 10, 10, 2000), PointAt(camera, 90, 10, 2000),
                   PointAt(camera, 50, 90, 2000), PointAt(camera, 10, 90, 1000),
                   PointAt(camera, 50, 10, 1000), PointAt(camera, 90, 90, 1000)};
  for (const auto& faces : {std::vector<Eigen::Vector3i>{{0, 1, 2}, {3, 4, 5}},
                            std::vector<Eigen::Vector3i>{{3, 4, 5}, {0, 1, 2}}}) {
    mesh.faces = faces;
    const int near_face = faces[0][0] == 3 ? 0 : 1;
    Rasterizer rasterizer;
    RasterBuffers buffers;
    rasterizer.Render(camera, mesh, mesh.vertices, RasterOutputs(), nullptr, &buffers);
    EXPECT_NEAR(buffers.depth.at<float>(50, 50), 1000, 1e-3);
    EXPECT_EQ(buffers.triangle_id.at<int>(50, 50), near_face);
    EXPECT_NEAR(buffers.depth.at<float>(20, 30), 2000, 1e-3);  // only the far one
    EXPECT_EQ(buffers.triangle_id.at<int>(20, 30), 1 - near_face);
  }
}

// A quad facing the camera at z = 1000 covering pixels [20, 80) with texcoords (0, 0) at its
// bottom-left corner, and a texture with four coloured quadrants.
struct TexturedQuad {
  Camera camera = SimpleCamera();
  Mesh mesh;
  Shading shading;
  TexturedQuad() {
    mesh.vertices = {PointAt(camera, 19.5, 19.5, 1000), PointAt(camera, 79.5, 19.5, 1000),
                     PointAt(camera, 79.5, 79.5, 1000), PointAt(camera, 19.5, 79.5, 1000)};
    mesh.faces = {{0, 1, 2}, {0, 2, 3}};
    mesh.texcoords = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    mesh.face_texcoords = mesh.faces;
    shading.texture.create(64, 64, CV_8UC3);
    shading.texture(cv::Rect(0, 0, 32, 32)).setTo(cv::Scalar(0, 0, 255));       // top-left red
    shading.texture(cv::Rect(32, 0, 32, 32)).setTo(cv::Scalar(0, 255, 0));      // top-right green
    shading.texture(cv::Rect(0, 32, 32, 32)).setTo(cv::Scalar(255, 0, 0));      // bottom-left blue
    shading.texture(cv::Rect(32, 32, 32, 32)).setTo(cv::Scalar(200, 100, 50));  // bottom-right
    shading.background = cv::Vec3b(7, 8, 9);
  }
};

TEST(RasterizerTest, TexturedQuadShowsTheTexture) {
  TexturedQuad quad;
  quad.shading.ambient = 1.0;
  quad.shading.diffuse = 0.0;
  RasterOutputs what;
  what.colour = true;
  Rasterizer rasterizer;
  RasterBuffers buffers;
  rasterizer.Render(quad.camera, quad.mesh, quad.mesh.vertices, what, &quad.shading, &buffers);
  EXPECT_EQ(buffers.colour.at<cv::Vec3b>(30, 30), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(buffers.colour.at<cv::Vec3b>(30, 70), cv::Vec3b(0, 255, 0));
  EXPECT_EQ(buffers.colour.at<cv::Vec3b>(70, 30), cv::Vec3b(255, 0, 0));
  EXPECT_EQ(buffers.colour.at<cv::Vec3b>(70, 70), cv::Vec3b(200, 100, 50));
  EXPECT_EQ(buffers.colour.at<cv::Vec3b>(5, 5), cv::Vec3b(7, 8, 9));
  EXPECT_EQ(buffers.colour.at<cv::Vec3b>(85, 50), cv::Vec3b(7, 8, 9));
  // Every covered pixel away from the quadrant borders has one of the four colours.
  int exact = 0;
  for (int y = 20; y < 80; ++y) {
    for (int x = 20; x < 80; ++x) {
      if (std::abs(x - 49.5) < 2 || std::abs(y - 49.5) < 2) continue;
      const cv::Vec3b expected =
          quad.shading.texture.at<cv::Vec3b>(y < 50 ? 0 : 63, x < 50 ? 0 : 63);
      exact += buffers.colour.at<cv::Vec3b>(y, x) == expected;
    }
  }
  EXPECT_EQ(exact, 56 * 56);
}

TEST(RasterizerTest, LambertShadingIsTwoSided) {
  for (bool flip : {false, true}) {
    TexturedQuad quad;
    if (flip) {
      for (auto* faces : {&quad.mesh.faces, &quad.mesh.face_texcoords})
        for (Eigen::Vector3i& f : *faces) std::swap(f[1], f[2]);
    }
    RasterOutputs what;
    what.colour = true;
    what.normals = true;
    Rasterizer rasterizer;
    RasterBuffers buffers;
    rasterizer.Render(quad.camera, quad.mesh, quad.mesh.vertices, what, &quad.shading, &buffers);
    // Facing the light: ambient + diffuse = 1.
    EXPECT_EQ(buffers.colour.at<cv::Vec3b>(70, 70), cv::Vec3b(200, 100, 50));
    const cv::Vec3f n = buffers.normals.at<cv::Vec3f>(70, 70);
    EXPECT_NEAR(n[2], flip ? -1.0 : 1.0, 1e-6);  // mesh orientation kept, not flipped
    // Light 60 degrees off the normal: 0.3 + 0.7 cos 60 = 0.65.
    quad.shading.light_direction_in_camera = Eigen::Vector3d(std::sin(M_PI / 3), 0, -0.5);
    rasterizer.Render(quad.camera, quad.mesh, quad.mesh.vertices, what, &quad.shading, &buffers);
    const cv::Vec3b c = buffers.colour.at<cv::Vec3b>(70, 70);
    EXPECT_NEAR(c[0], 200 * 0.65, 1.0);
    EXPECT_NEAR(c[1], 100 * 0.65, 1.0);
    EXPECT_NEAR(c[2], 50 * 0.65, 1.0);
  }
}

TEST(RasterizerTest, VertexColoursWithoutTexture) {
  TexturedQuad quad;
  quad.shading.texture.release();
  quad.shading.vertex_rgb.assign(4, Eigen::Vector3f(1.0f, 0.5f, 0.0f));
  quad.shading.vertex_rgb[2] = Eigen::Vector3f(0.0f, 0.5f, 1.0f);
  RasterOutputs what;
  what.colour = true;
  Rasterizer rasterizer;
  RasterBuffers buffers;
  rasterizer.Render(quad.camera, quad.mesh, quad.mesh.vertices, what, &quad.shading, &buffers);
  // Near vertex 0 (top-left; vertex 2's weight is 0.5 px / 60 px there): orange in BGR. Near
  // vertex 2: blue.
  const cv::Vec3b top_left = buffers.colour.at<cv::Vec3b>(20, 20);
  EXPECT_NEAR(top_left[0], 0, 3);
  EXPECT_NEAR(top_left[1], 128, 1);
  EXPECT_NEAR(top_left[2], 255, 3);
  const cv::Vec3b bottom_right = buffers.colour.at<cv::Vec3b>(79, 79);
  EXPECT_GT(bottom_right[0], 240);
  EXPECT_LT(bottom_right[2], 15);
}

TEST(RasterizerTest, DdcRenderIsConsistentAndReusesBuffers) {
  DEEPCAP_REQUIRE_FILE(DdcPath("ddc.obj"));
  const Mesh mesh = ReadObj(DdcPath("ddc.obj"));
  const Camera camera = DdcCamera(mesh.Bounds().center());
  Shading shading;
  shading.texture = cv::Mat(256, 256, CV_8UC3, cv::Scalar(90, 160, 220));
  RasterOutputs what;
  what.normals = true;
  what.colour = true;
  Rasterizer rasterizer;
  RasterBuffers buffers;
  rasterizer.Render(camera, mesh, mesh.vertices, what, &shading, &buffers);
  std::vector<Eigen::Vector2d> projected;
  ProjectPoints(camera, mesh.vertices, &projected);
  cv::Mat coverage;
  rasterizer.RenderCoverage(camera, mesh.faces, projected, &coverage);
  EXPECT_EQ(cv::countNonZero(coverage != buffers.coverage), 0);
  double min_depth, max_depth;
  cv::minMaxLoc(buffers.depth, &min_depth, &max_depth, nullptr, nullptr, buffers.coverage);
  EXPECT_GT(min_depth, 3500 - 400);
  EXPECT_LT(max_depth, 3500 + 400);
  int lit = 0, covered = 0;
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      if (!buffers.coverage.at<uchar>(y, x)) continue;
      ++covered;
      EXPECT_NEAR(cv::norm(buffers.normals.at<cv::Vec3f>(y, x)), 1.0, 1e-4);
      lit += buffers.colour.at<cv::Vec3b>(y, x)[2] > 0.3 * 220 + 1;
    }
  }
  EXPECT_GT(lit, 0.8 * covered);  // mostly facing the head light
  // Same sizes: the second call writes into the same memory.
  const uchar* depth_data = buffers.depth.data;
  const uchar* colour_data = buffers.colour.data;
  rasterizer.Render(camera, mesh, mesh.vertices, what, &shading, &buffers);
  EXPECT_EQ(buffers.depth.data, depth_data);
  EXPECT_EQ(buffers.colour.data, colour_data);
}

}  // namespace
}  // namespace deepcap
