// CoverageBox and the fast boundary sets (BoundaryVertexFinder, ComputeBoundaryVertices) against
// the reference path, Rasterizer::RenderCoverage on the full image then FindBoundaryVertices:
// the same covered pixels (inside the box, none outside it) and the same boundary vertices, on
// synthetic closed and open meshes (projections on coarse lattices, so that pixel centres fall on
// edges and vertices) and on the DDC actor posed in the 14-camera ring.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <new>
#include <random>
#include <sstream>

#include "core/error.h"
#include "io/character_io.h"
#include "render/boundary_vertices.h"
#include "render/posed_ddc.h"
#include "render/rasterizer.h"
#include "render/render_test_util.h"
#include "synthetic_rig.h"
#include "test_data.h"

// Counts this thread's heap allocations while g_count_allocations is set (the no-allocation test).
namespace {
thread_local bool g_count_allocations = false;
thread_local long g_allocations = 0;
}  // namespace

void* operator new(std::size_t size) {
  if (g_count_allocations) ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace deepcap {
namespace {

using ::testing::HasSubstr;

Camera ImageOnly(int width, int height) {
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = camera.fy = 100;
  camera.cx = width / 2.0;
  camera.cy = height / 2.0;
  return camera;
}

// Unit icosphere, faces counter-clockwise seen from outside.
Mesh Icosphere(int subdivisions) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh mesh;
  mesh.vertices = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                   {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  mesh.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> middle;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      mesh.vertices.push_back(0.5 * (mesh.vertices[a] + mesh.vertices[b]));
      return middle[key] = static_cast<int>(mesh.vertices.size()) - 1;
    };
    std::vector<Eigen::Vector3i> faces;
    for (const Eigen::Vector3i& f : mesh.faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      faces.insert(faces.end(), {{f[0], ab, ca}, {f[1], bc, ab}, {f[2], ca, bc}, {ab, bc, ca}});
    }
    mesh.faces = faces;
  }
  for (Eigen::Vector3d& v : mesh.vertices) v.normalize();
  return mesh;
}

Mesh Torus(int nu, int nv, double major, double minor) {
  Mesh mesh;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
      mesh.vertices.emplace_back((major + minor * std::cos(v)) * std::cos(u),
                                 (major + minor * std::cos(v)) * std::sin(u), minor * std::sin(v));
    }
  }
  auto at = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      mesh.faces.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      mesh.faces.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return mesh;
}

// Random pixel positions on a lattice of `step` px (many exactly on pixel centres and edges).
std::vector<Eigen::Vector2d> LatticeProjection(int num, double x0, double x1, double y0, double y1,
                                               double step, std::mt19937* rng) {
  std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
  std::vector<Eigen::Vector2d> p(num);
  for (Eigen::Vector2d& q : p)
    q = Eigen::Vector2d(std::round(ux(*rng) / step) * step, std::round(uy(*rng) / step) * step);
  return p;
}

// A smooth view of a unit-radius mesh: rotated, scaled to `radius_px` around `centre`, projected
// orthographically, then moved by up to `jitter` px per vertex and snapped to `step` px.
std::vector<Eigen::Vector2d> View(const Mesh& mesh, const Eigen::Vector2d& centre, double radius_px,
                                  double jitter, double step, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1, 1);
  const Eigen::Matrix3d r =
      Eigen::Quaterniond(
          Eigen::Vector4d(unit(*rng), unit(*rng), unit(*rng), unit(*rng)).normalized())
          .toRotationMatrix();
  std::vector<Eigen::Vector2d> p;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    const Eigen::Vector3d w = r * v;
    Eigen::Vector2d q =
        centre + radius_px * w.head<2>() + jitter * Eigen::Vector2d(unit(*rng), unit(*rng));
    if (step > 0) q = (q / step).array().round() * step;
    p.push_back(q);
  }
  return p;
}

struct Reference {
  cv::Mat coverage;
  std::vector<int> boundary;
};

Reference OldPath(const Camera& camera, const std::vector<Eigen::Vector3i>& faces,
                  const std::vector<Eigen::Vector2d>& projected) {
  Reference r;
  Rasterizer rasterizer;
  rasterizer.RenderCoverage(camera, faces, projected, &r.coverage);
  FindBoundaryVertices(projected, r.coverage, &r.boundary);
  return r;
}

int Differences(const cv::Mat& a, const cv::Mat& b) { return cv::countNonZero(a != b); }

// Both fast paths against the reference; `contours` is whether the finder should have taken the
// contour path. Returns the reference's covered pixel count.
int ExpectSameAsOldPath(const Camera& camera, const std::vector<Eigen::Vector3i>& faces,
                        const std::vector<Eigen::Vector2d>& projected, bool contours,
                        const std::string& what) {
  SCOPED_TRACE(what);
  const Reference ref = OldPath(camera, faces, projected);

  // Triangles, through ComputeBoundaryVertices (and a boundary vector with stale contents).
  CoverageBox box;
  std::vector<int> boundary = {-1, -2};
  ComputeBoundaryVertices(camera, faces, projected, &box, &boundary);
  EXPECT_FALSE(box.used_contours());
  EXPECT_EQ(boundary, ref.boundary);
  cv::Mat full;
  box.CopyTo(&full);
  EXPECT_EQ(Differences(full, ref.coverage), 0);
  // The box holds every covered pixel, and coverage() is the box's part of the image.
  cv::Mat outside = ref.coverage.clone();
  if (!box.box().empty()) {
    outside(box.box()).setTo(0);
    EXPECT_EQ(Differences(box.coverage(), ref.coverage(box.box())), 0);
  }
  EXPECT_EQ(cv::countNonZero(outside), 0);
  // FindBoundaryVertices on the box appends.
  std::vector<int> appended = {-7};
  FindBoundaryVertices(projected, box, &appended);
  EXPECT_EQ(appended.size(), ref.boundary.size() + 1);
  if (!appended.empty()) {
    EXPECT_EQ(appended[0], -7);
    EXPECT_EQ(std::vector<int>(appended.begin() + 1, appended.end()), ref.boundary);
  }

  // The finder: contours on closed surfaces.
  BoundaryVertexFinder finder(faces);
  finder.Find(camera, projected, &boundary);
  EXPECT_EQ(finder.coverage().used_contours(), contours);
  EXPECT_EQ(boundary, ref.boundary);
  finder.coverage().CopyTo(&full);
  EXPECT_EQ(Differences(full, ref.coverage), 0);
  return cv::countNonZero(ref.coverage);
}

TEST(ClosedSurfaceTest, PairsEdgesOfClosedMeshesOnly) {
  const Mesh sphere = Icosphere(2);
  const ClosedSurface closed(sphere.faces);
  EXPECT_TRUE(closed.closed());
  EXPECT_EQ(closed.num_faces(), sphere.faces.size());
  EXPECT_EQ(closed.edges().size(), sphere.faces.size() * 3 / 2);
  for (const ClosedSurface::EdgePair& e : closed.edges()) {
    const Eigen::Vector3i& fab = sphere.faces[e.face_ab];
    const Eigen::Vector3i& fba = sphere.faces[e.face_ba];
    bool ab = false, ba = false;
    for (int k = 0; k < 3; ++k) {
      ab |= fab[k] == e.a && fab[(k + 1) % 3] == e.b;
      ba |= fba[k] == e.b && fba[(k + 1) % 3] == e.a;
    }
    EXPECT_TRUE(ab && ba);
  }
  EXPECT_TRUE(ClosedSurface(Torus(8, 6, 2, 0.5).faces).closed());
  // One face removed: a hole. One face flipped: inconsistent orientation.
  std::vector<Eigen::Vector3i> holed(sphere.faces.begin() + 1, sphere.faces.end());
  EXPECT_FALSE(ClosedSurface(holed).closed());
  EXPECT_TRUE(ClosedSurface(holed).edges().empty());
  std::vector<Eigen::Vector3i> flipped = sphere.faces;
  std::swap(flipped[3][1], flipped[3][2]);
  EXPECT_FALSE(ClosedSurface(flipped).closed());
  // A flat quad seen from both sides is closed; so are faces with a repeated vertex.
  EXPECT_TRUE(ClosedSurface({{0, 1, 2}, {0, 2, 3}, {0, 2, 1}, {0, 3, 2}, {4, 4, 5}}).closed());
  EXPECT_TRUE(ClosedSurface(std::vector<Eigen::Vector3i>()).closed());
}

// The triangle path's small blocks in both instruction sets (AVX2 where the processor has it).
class CoverageBoxTest : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override { CoverageBox::AllowAvx2(GetParam()); }
  void TearDown() override { CoverageBox::AllowAvx2(true); }
};
INSTANTIATE_TEST_SUITE_P(Simd, CoverageBoxTest, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? "Avx2IfAvailable" : "Sse2";
                         });

TEST_P(CoverageBoxTest, CrumpledClosedMeshesOnLattices) {
  // A sphere's and a torus's topology with random lattice positions: the projected surface
  // folds over itself everywhere, and vertices and edges pass through pixel centres.
  std::mt19937 rng(11);
  const Camera camera = ImageOnly(72, 56);
  const Mesh sphere = Icosphere(1), torus = Torus(7, 5, 2, 0.6);
  int covered = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Mesh& mesh = trial % 2 ? sphere : torus;
    const double step = trial % 3 == 0 ? 1.0 : trial % 3 == 1 ? 0.5 : 1.0 / 256;
    const std::vector<Eigen::Vector2d> p =
        LatticeProjection(static_cast<int>(mesh.vertices.size()), -8, 80, -8, 64, step, &rng);
    covered +=
        ExpectSameAsOldPath(camera, mesh.faces, p, true,
                            "trial " + std::to_string(trial) + " step " + std::to_string(step));
  }
  EXPECT_GT(covered, 60 * 1000);
}

TEST_P(CoverageBoxTest, SmoothViewsOfClosedMeshes) {
  std::mt19937 rng(5);
  const Camera camera = ImageOnly(160, 120);
  const Mesh sphere = Icosphere(3), torus = Torus(24, 12, 1.0, 0.35);
  // Two components: a sphere beside a torus.
  Mesh both = sphere;
  for (const Eigen::Vector3i& f : torus.faces)
    both.faces.emplace_back(f +
                            Eigen::Vector3i::Constant(static_cast<int>(sphere.vertices.size())));
  for (const Eigen::Vector3d& v : torus.vertices)
    both.vertices.push_back(0.5 * v + Eigen::Vector3d(0.8, 0, 0));
  for (int trial = 0; trial < 24; ++trial) {
    const Mesh& mesh = trial % 3 == 0 ? sphere : trial % 3 == 1 ? torus : both;
    // Inside the image, cut by its border, and larger than it (big triangles).
    const double radius = trial < 8 ? 40 : trial < 16 ? 70 : 400;
    const Eigen::Vector2d centre = trial < 8 ? Eigen::Vector2d(80, 60) : Eigen::Vector2d(10, 100);
    const double jitter = trial % 2 ? 0.0 : 1.5;
    const double step = trial % 4 < 2 ? 0.5 : 0.0;
    const std::vector<Eigen::Vector2d> p = View(mesh, centre, radius, jitter, step, &rng);
    EXPECT_GT(ExpectSameAsOldPath(camera, mesh.faces, p, true, "trial " + std::to_string(trial)),
              0);
  }
}

TEST_P(CoverageBoxTest, FallsBackToTrianglesWhenContoursDoNotApply) {
  std::mt19937 rng(3);
  const Camera camera = ImageOnly(96, 80);
  const Mesh sphere = Icosphere(2);
  std::vector<Eigen::Vector2d> p = View(sphere, {48, 40}, 35, 1.0, 0.5, &rng);
  EXPECT_GT(ExpectSameAsOldPath(camera, sphere.faces, p, true, "closed"), 2000);
  // A vertex behind the camera (NaN) or too far away to draw: its triangles are skipped, so the
  // surface is not closed any more.
  std::vector<Eigen::Vector2d> behind = p;
  behind[7] = Eigen::Vector2d(std::nan(""), std::nan(""));
  ExpectSameAsOldPath(camera, sphere.faces, behind, false, "NaN vertex");
  std::vector<Eigen::Vector2d> far = p;
  far[7] = Eigen::Vector2d(3e6, 20);
  ExpectSameAsOldPath(camera, sphere.faces, far, false, "far vertex");
  // A crumpled surface whose rows are crossed 255 times or more: the count of front triangles
  // could wrap in a byte, so the triangles instead.
  const Mesh fine = Icosphere(4);
  const std::vector<Eigen::Vector2d> crumpled =
      LatticeProjection(static_cast<int>(fine.vertices.size()), -10, 300, -5, 25, 0.5, &rng);
  ExpectSameAsOldPath(ImageOnly(290, 20), fine.faces, crumpled, false, "crumpled");
  // An open surface (a hemisphere's worth of faces).
  std::vector<Eigen::Vector3i> open;
  for (const Eigen::Vector3i& f : sphere.faces)
    if (sphere.vertices[f[0]].z() > 0) open.push_back(f);
  ExpectSameAsOldPath(camera, open, p, false, "open");
  // A triangle soup, large triangles included.
  std::vector<Eigen::Vector3i> soup;
  for (int i = 0; i + 2 < static_cast<int>(p.size()); i += 3) soup.emplace_back(i, i + 1, i + 2);
  const std::vector<Eigen::Vector2d> scattered =
      LatticeProjection(static_cast<int>(p.size()), -150, 250, -150, 230, 0.5, &rng);
  ExpectSameAsOldPath(camera, soup, scattered, false, "soup");
}

TEST_P(CoverageBoxTest, EmptyAndFullBoxes) {
  const Camera camera = ImageOnly(40, 30);
  const Mesh sphere = Icosphere(1);
  std::mt19937 rng(2);
  // Entirely left of the image: empty box, no boundary vertex.
  std::vector<Eigen::Vector2d> left = View(sphere, {-50, 15}, 10, 0, 0, &rng);
  ExpectSameAsOldPath(camera, sphere.faces, left, false, "left of the image");  // nothing drawn
  CoverageBox box;
  box.Render(camera, sphere.faces, left);
  EXPECT_TRUE(box.box().empty());
  EXPECT_TRUE(box.coverage().empty());
  // Covering the whole image: the box is the image and its frame stands for the outside.
  std::vector<Eigen::Vector2d> huge = View(sphere, {20, 15}, 500, 0, 0, &rng);
  ExpectSameAsOldPath(camera, sphere.faces, huge, true, "covering the image");
  box.Render(camera, sphere.faces, huge);
  EXPECT_EQ(box.box(), cv::Rect(0, 0, 40, 30));
  // A flat quad seen from both sides, corners on pixel centres: top-left rule on a closed surface.
  const std::vector<Eigen::Vector3i> quad = {{0, 1, 2}, {0, 2, 3}, {0, 2, 1}, {0, 3, 2}};
  const std::vector<Eigen::Vector2d> corners = {{10, 10}, {30, 10}, {30, 20}, {10, 20}};
  EXPECT_EQ(ExpectSameAsOldPath(camera, quad, corners, true, "quad"), 20 * 10);
}

TEST_P(CoverageBoxTest, RejectsMismatchedInputs) {
  const Camera camera = ImageOnly(40, 30);
  const Mesh sphere = Icosphere(1);
  const ClosedSurface surface(sphere.faces);
  std::vector<Eigen::Vector3i> fewer(sphere.faces.begin(), sphere.faces.end() - 1);
  std::vector<Eigen::Vector2d> p(sphere.vertices.size(), Eigen::Vector2d(5, 5));
  CoverageBox box;
  try {
    box.Render(camera, fewer, p, &surface);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("other faces"));
  }
  box.Render(camera, sphere.faces, p, &surface);
  std::vector<int> boundary;
  p.pop_back();
  try {
    FindBoundaryVertices(p, box, &boundary);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("CoverageBox rendered"));
  }
}

TEST_P(CoverageBoxTest, NoHeapAllocationOnceWarm) {
  std::mt19937 rng(9);
  const Camera camera = ImageOnly(160, 120);
  const Mesh sphere = Icosphere(3);
  BoundaryVertexFinder finder(sphere.faces);
  CoverageBox box;
  std::vector<int> boundary;
  const std::vector<Eigen::Vector2d> big = View(sphere, {80, 60}, 55, 1.0, 0, &rng);
  finder.Find(camera, big, &boundary);  // warm-up with the largest view
  ComputeBoundaryVertices(camera, sphere.faces, big, &box, &boundary);
  long allocations = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<Eigen::Vector2d> p = View(sphere, {80, 60}, 35, 1.0, 0, &rng);
    g_allocations = 0;
    g_count_allocations = true;
    finder.Find(camera, p, &boundary);
    ComputeBoundaryVertices(camera, sphere.faces, p, &box, &boundary);
    g_count_allocations = false;
    allocations += g_allocations;
    EXPECT_FALSE(boundary.empty());
  }
  EXPECT_EQ(allocations, 0);
}

class DdcBoundarySetsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::exists(testing::DdcPath("ddc.character"))) return;
    character_ = new Character(LoadCharacter(testing::DdcPath("ddc.character")));
    meshes_ = new std::vector<std::vector<Eigen::Vector3d>>(
        testing::PosedDdcMeshes(*character_, testing::DdcPath("ddc.motion"), 3, 0.3, 17));
  }
  static void TearDownTestSuite() {
    delete character_;
    delete meshes_;
    character_ = nullptr;
    meshes_ = nullptr;
  }
  void SetUp() override {
    if (!character_) GTEST_SKIP() << "test data not found: " << testing::DdcPath("ddc.character");
  }
  static Character* character_;
  static std::vector<std::vector<Eigen::Vector3d>>* meshes_;
};
Character* DdcBoundarySetsTest::character_ = nullptr;
std::vector<std::vector<Eigen::Vector3d>>* DdcBoundarySetsTest::meshes_ = nullptr;

TEST_F(DdcBoundarySetsTest, SameAsRenderCoverageInTheRing) {
  const std::vector<Eigen::Vector3i>& faces = character_->mesh.faces;
  BoundaryVertexFinder finder(faces);
  EXPECT_TRUE(finder.closed_surface());
  CoverageBox box;
  std::vector<Eigen::Vector2d> projected;
  std::vector<int> fast, triangles;
  cv::Mat full;
  size_t total = 0;
  for (size_t m = 0; m < meshes_->size(); ++m) {
    const std::vector<Eigen::Vector3d>& vertices = (*meshes_)[m];
    const Rig rig = testing::MakeRingRig(testing::MeanPoint(vertices));
    for (const Camera& camera : rig.cameras) {
      SCOPED_TRACE("pose " + std::to_string(m) + " " + camera.name);
      ProjectPoints(camera, vertices, &projected);
      const Reference ref = OldPath(camera, faces, projected);
      finder.Find(camera, projected, &fast);
      ASSERT_TRUE(finder.coverage().used_contours());
      EXPECT_EQ(fast, ref.boundary);
      finder.coverage().CopyTo(&full);
      EXPECT_EQ(Differences(full, ref.coverage), 0);
      ComputeBoundaryVertices(camera, faces, projected, &box, &triangles);
      EXPECT_EQ(triangles, ref.boundary);
      box.CopyTo(&full);
      EXPECT_EQ(Differences(full, ref.coverage), 0);
      total += ref.boundary.size();
    }
  }
  std::cout << meshes_->size() << " poses x 14 cameras: " << total << " boundary vertices\n";
  EXPECT_GT(total, meshes_->size() * 14 * 300);
}

TEST_F(DdcBoundarySetsTest, SameAsRenderCoverageCloseUpAndFromInside) {
  const std::vector<Eigen::Vector3i>& faces = character_->mesh.faces;
  const std::vector<Eigen::Vector3d>& vertices = meshes_->back();
  const Eigen::Vector3d centre = testing::MeanPoint(vertices);
  std::vector<Eigen::Vector2d> projected;
  // 1000 mm away: the body is cut by the image border and its triangles span tens of pixels.
  for (double angle : {0.0, 1.0, 2.5}) {
    const Camera camera = testing::DdcCamera(centre, angle, 1000.0);
    ProjectPoints(camera, vertices, &projected);
    ExpectSameAsOldPath(camera, faces, projected, true, "close-up " + std::to_string(angle));
  }
  // 400 mm away: with these poses some hand or foot is behind the camera, so the triangle path
  // on some views; the same pixels either way.
  for (double angle : {0.0, 2.5}) {
    const Camera camera = testing::DdcCamera(centre, angle, 400.0);
    ProjectPoints(camera, vertices, &projected);
    bool drawable = true;
    for (const Eigen::Vector2d& p : projected)
      drawable &= std::abs(p.x()) < (1 << 20) && std::abs(p.y()) < (1 << 20);
    ExpectSameAsOldPath(camera, faces, projected, drawable, "closer " + std::to_string(angle));
  }
  // From inside the body: vertices behind the camera, so the triangle path.
  const Camera inside = testing::DdcCamera(centre, 0.5, 20.0);
  ProjectPoints(inside, vertices, &projected);
  ExpectSameAsOldPath(inside, faces, projected, false, "inside");
}

}  // namespace
}  // namespace deepcap
