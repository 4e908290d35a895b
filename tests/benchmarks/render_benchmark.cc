// CPU rasteriser on the DDC template (5514 vertices, 11024 faces) at 1285 x 940, one core:
// coverage (the silhouette term's hot path), boundary vertices for a 14-camera ring, and a
// textured, shaded render. BM_BoundarySets14Cameras compares the silhouette term's boundary sets
// by the reference path (RenderCoverage + FindBoundaryVertices), by CoverageBox's triangles
// (ComputeBoundaryVertices) and by its contours (BoundaryVertexFinder); run with
// --benchmark_repetitions=5 --benchmark_report_aggregates_only=true for medians.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "io/character_io.h"
#include "io/mesh_io.h"
#include "render/boundary_vertices.h"
#include "render/posed_ddc.h"
#include "render/rasterizer.h"
#include "render/render_test_util.h"
#include "synthetic_rig.h"

namespace deepcap {
namespace {

const std::string kDdc = std::string(DEEPCAP_SHARED_DIR) + "/data/ddc/";

bool LoadDdc(benchmark::State& state, Mesh* mesh) {
  if (!std::filesystem::exists(kDdc + "ddc.obj")) {
    state.SkipWithError("shared DDC data not found");
    return false;
  }
  *mesh = ReadObj(kDdc + "ddc.obj");
  return true;
}

void BM_CoverageDdc(benchmark::State& state) {
  Mesh mesh;
  if (!LoadDdc(state, &mesh)) return;
  const Camera camera = testing::DdcCamera(mesh.Bounds().center());
  std::vector<Eigen::Vector2d> projected;
  ProjectPoints(camera, mesh.vertices, &projected);
  Rasterizer rasterizer;
  cv::Mat coverage;
  for (auto _ : state) {
    rasterizer.RenderCoverage(camera, mesh.faces, projected, &coverage);
    benchmark::DoNotOptimize(coverage.data);
  }
  state.counters["covered_px"] = cv::countNonZero(coverage);
}
BENCHMARK(BM_CoverageDdc)->Unit(benchmark::kMillisecond);

// Per camera: project, rasterise the coverage, find the boundary vertices.
void BM_BoundaryVertices14Cameras(benchmark::State& state) {
  Mesh mesh;
  if (!LoadDdc(state, &mesh)) return;
  const std::vector<Camera> cameras = testing::DdcRing(mesh.Bounds().center(), 14);
  Rasterizer rasterizer;
  std::vector<Eigen::Vector2d> projected;
  cv::Mat coverage;
  std::vector<std::vector<int>> boundary(cameras.size());
  for (auto _ : state) {
    for (size_t c = 0; c < cameras.size(); ++c) {
      ProjectPoints(cameras[c], mesh.vertices, &projected);
      rasterizer.RenderCoverage(cameras[c], mesh.faces, projected, &coverage);
      boundary[c].clear();
      FindBoundaryVertices(projected, coverage, &boundary[c]);
    }
    benchmark::DoNotOptimize(boundary.data());
  }
  size_t total = 0;
  for (const auto& b : boundary) total += b.size();
  state.counters["boundary_vertices"] = static_cast<double>(total);
}
BENCHMARK(BM_BoundaryVertices14Cameras)->Unit(benchmark::kMillisecond);

enum class BoundaryPath { kReference, kTriangles, kContours };

// The DDC actor at its motion file's frame in the 14 cameras of the silhouette tests' ring
// (synthetic_rig.h, with distortion), per evaluation: project, then the boundary sets in every
// camera. The three paths give the same sets (checked before timing).
void BM_BoundarySets14Cameras(benchmark::State& state, BoundaryPath path) {
  if (!std::filesystem::exists(kDdc + "ddc.character")) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  const Character character = LoadCharacter(kDdc + "ddc.character");
  const std::vector<std::vector<Eigen::Vector3d>> poses =
      testing::PosedDdcMeshes(character, kDdc + "ddc.motion", 0, 0.0, 0);
  const std::vector<Eigen::Vector3d>& vertices = poses.back();
  const Rig rig = testing::MakeRingRig(testing::MeanPoint(vertices));
  const std::vector<Eigen::Vector3i>& faces = character.mesh.faces;
  Rasterizer rasterizer;
  cv::Mat coverage;
  CoverageBox box;
  BoundaryVertexFinder finder(faces);
  std::vector<Eigen::Vector2d> projected;
  std::vector<std::vector<int>> boundary(rig.cameras.size());
  auto run = [&](BoundaryPath p) {
    for (size_t c = 0; c < rig.cameras.size(); ++c) {
      const Camera& camera = rig.cameras[c];
      ProjectPoints(camera, vertices, &projected);
      if (p == BoundaryPath::kReference) {
        rasterizer.RenderCoverage(camera, faces, projected, &coverage);
        boundary[c].clear();
        FindBoundaryVertices(projected, coverage, &boundary[c]);
      } else if (p == BoundaryPath::kTriangles) {
        ComputeBoundaryVertices(camera, faces, projected, &box, &boundary[c]);
      } else {
        finder.Find(camera, projected, &boundary[c]);
      }
    }
  };
  run(BoundaryPath::kReference);
  const std::vector<std::vector<int>> reference = boundary;
  run(path);
  if (boundary != reference) {
    state.SkipWithError("boundary sets differ from the reference path");
    return;
  }
  for (auto _ : state) {
    run(path);
    benchmark::DoNotOptimize(boundary.data());
  }
  size_t total = 0;
  for (const auto& b : boundary) total += b.size();
  state.counters["boundary_vertices"] = static_cast<double>(total);
}
BENCHMARK_CAPTURE(BM_BoundarySets14Cameras, reference, BoundaryPath::kReference)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BoundarySets14Cameras, triangles, BoundaryPath::kTriangles)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BoundarySets14Cameras, contours, BoundaryPath::kContours)
    ->Unit(benchmark::kMillisecond);

// Projection alone (part of every path above).
void BM_ProjectDdc14Cameras(benchmark::State& state) {
  Mesh mesh;
  if (!LoadDdc(state, &mesh)) return;
  const Rig rig = testing::MakeRingRig(mesh.Bounds().center());
  std::vector<Eigen::Vector2d> projected;
  for (auto _ : state) {
    for (const Camera& camera : rig.cameras) {
      ProjectPoints(camera, mesh.vertices, &projected);
      benchmark::DoNotOptimize(projected.data());
    }
  }
}
BENCHMARK(BM_ProjectDdc14Cameras)->Unit(benchmark::kMillisecond);

// The depth-aware variant: needs the z-buffer, so a full depth render per camera.
void BM_VisibleBoundaryVertices14Cameras(benchmark::State& state) {
  Mesh mesh;
  if (!LoadDdc(state, &mesh)) return;
  const std::vector<Camera> cameras = testing::DdcRing(mesh.Bounds().center(), 14);
  Rasterizer rasterizer;
  RasterBuffers buffers;
  std::vector<Eigen::Vector2d> projected;
  std::vector<double> depth;
  std::vector<std::vector<int>> boundary(cameras.size());
  for (auto _ : state) {
    for (size_t c = 0; c < cameras.size(); ++c) {
      ProjectPoints(cameras[c], mesh.vertices, kDefaultNearMm, &projected, &depth);
      rasterizer.Render(cameras[c], mesh, mesh.vertices, RasterOutputs(), nullptr, &buffers);
      boundary[c].clear();
      FindVisibleBoundaryVertices(projected, depth, buffers.coverage, buffers.depth, 20.0,
                                  &boundary[c]);
    }
    benchmark::DoNotOptimize(boundary.data());
  }
  size_t total = 0;
  for (const auto& b : boundary) total += b.size();
  state.counters["boundary_vertices"] = static_cast<double>(total);
}
BENCHMARK(BM_VisibleBoundaryVertices14Cameras)->Unit(benchmark::kMillisecond);

// Depth, triangle ids and barycentrics (what the depth-aware boundary needs).
void BM_RenderDepthDdc(benchmark::State& state) {
  Mesh mesh;
  if (!LoadDdc(state, &mesh)) return;
  const Camera camera = testing::DdcCamera(mesh.Bounds().center());
  Rasterizer rasterizer;
  RasterBuffers buffers;
  for (auto _ : state) {
    rasterizer.Render(camera, mesh, mesh.vertices, RasterOutputs(), nullptr, &buffers);
    benchmark::DoNotOptimize(buffers.depth.data);
  }
}
BENCHMARK(BM_RenderDepthDdc)->Unit(benchmark::kMillisecond);

void BM_RenderShadedTexturedDdc(benchmark::State& state) {
  Mesh mesh;
  if (!LoadDdc(state, &mesh)) return;
  const Camera camera = testing::DdcCamera(mesh.Bounds().center());
  Shading shading;
  shading.texture = cv::imread(kDdc + "ddc.png", cv::IMREAD_COLOR);
  if (shading.texture.empty() || !mesh.HasTexcoords()) {
    state.SkipWithError("DDC texture not readable");
    return;
  }
  RasterOutputs what;
  what.normals = true;
  what.colour = true;
  Rasterizer rasterizer;
  RasterBuffers buffers;
  for (auto _ : state) {
    rasterizer.Render(camera, mesh, mesh.vertices, what, &shading, &buffers);
    benchmark::DoNotOptimize(buffers.colour.data);
  }
}
BENCHMARK(BM_RenderShadedTexturedDdc)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace deepcap

BENCHMARK_MAIN();
