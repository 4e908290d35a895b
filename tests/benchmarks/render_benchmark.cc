// CPU rasteriser on the DDC template (5514 vertices, 11024 faces) at 1285 x 940, one core:
// coverage (the silhouette term's hot path), boundary vertices for a 14-camera ring, and a
// textured, shaded render.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "io/mesh_io.h"
#include "render/boundary_vertices.h"
#include "render/rasterizer.h"
#include "render/render_test_util.h"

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
