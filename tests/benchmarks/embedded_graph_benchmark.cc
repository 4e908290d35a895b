// Building the embedded deformation graph of the DDC character: from its graph mesh (the
// original's way, 852 nodes; goal <= 2 s) and from the template alone (500 nodes; goal <= 10 s).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "io/character_io.h"
#include "io/mesh_io.h"
#include "model/embedded_graph.h"

namespace deepcap {
namespace {

const std::string kDdc = std::string(DEEPCAP_SHARED_DIR) + "/data/ddc/";

bool HaveDdc(benchmark::State& state) {
  if (std::filesystem::exists(kDdc + "ddc_graph.obj") &&
      std::filesystem::exists(kDdc + "segmentation.txt"))
    return true;
  state.SkipWithError("shared DDC data not found");
  return false;
}

void BM_GraphFromDdcGraphMesh(benchmark::State& state) {
  if (!HaveDdc(state)) return;
  const Mesh mesh = ReadObj(kDdc + "ddc.obj");
  const Mesh graph_mesh = ReadObj(kDdc + "ddc_graph.obj");
  const std::vector<double> rigidity =
      ReadSegmentationRigidity(kDdc + "segmentation.txt", mesh.NumVertices());
  for (auto _ : state) {
    const EmbeddedGraph graph = BuildEmbeddedGraphFromGraphMesh(mesh, graph_mesh, rigidity);
    benchmark::DoNotOptimize(graph.vertex_weight.data());
  }
}
BENCHMARK(BM_GraphFromDdcGraphMesh)->Unit(benchmark::kMillisecond);

void BM_GraphFromDdcTemplate500(benchmark::State& state) {
  if (!HaveDdc(state)) return;
  const Mesh mesh = ReadObj(kDdc + "ddc.obj");
  const std::vector<double> rigidity =
      ReadSegmentationRigidity(kDdc + "segmentation.txt", mesh.NumVertices());
  for (auto _ : state) {
    const EmbeddedGraph graph = BuildEmbeddedGraphFromTemplate(mesh, 500, rigidity, 1);
    benchmark::DoNotOptimize(graph.vertex_weight.data());
  }
}
BENCHMARK(BM_GraphFromDdcTemplate500)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace deepcap

BENCHMARK_MAIN();
