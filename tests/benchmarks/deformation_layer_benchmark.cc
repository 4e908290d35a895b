// The deformation layer (embedded deformation + node DQS, Eq. 9-10) on the DDC character
// (5514 vertices, 852 nodes), double, one thread; and plain vertex DQS for comparison.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "io/character_io.h"
#include "io/mesh_io.h"
#include "io/skeletool_motion.h"
#include "layers/deformation_layer.h"
#include "model/kinematics.h"

namespace deepcap {
namespace {

const std::string kDdc = std::string(DEEPCAP_SHARED_DIR) + "/data/ddc/";

struct DdcFixture {
  Character character = LoadCharacter(kDdc + "ddc.character");
  EmbeddedGraph graph =
      BuildEmbeddedGraphFromGraphMesh(character.mesh, ReadObj(kDdc + "ddc_graph.obj"),
                                      character.vertex_rigidity, LandmarkRestPositions(character));
  Motion motion = ReadSkeletoolMotion(kDdc + "skeletoolToGTPose/poseAngles.motion",
                                      character.skeleton.NumDofs());
};

const DdcFixture* Fixture() {
  static const DdcFixture* fixture =
      std::filesystem::exists(kDdc + "ddc.character") ? new DdcFixture : nullptr;
  return fixture;
}

void BM_DeformationLayerDdc(benchmark::State& state) {
  const DdcFixture* f = Fixture();
  if (!f) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  const DeformationLayer layer(f->character, f->graph);
  std::mt19937 rng(1);
  std::normal_distribution<double> n;
  std::vector<double> a(3 * f->graph.NumNodes()), t(3 * f->graph.NumNodes());
  for (double& v : a) v = 0.05 * n(rng);
  for (double& v : t) v = 5 * n(rng);
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(f->character.skeleton, f->motion.frames[500].data(), &world_from_joint);
  DeformationOutput<double> out;
  const bool normals = state.range(0) != 0;
  for (auto _ : state) {
    layer.Evaluate(world_from_joint, a.data(), t.data(), nullptr, normals, &out);
    benchmark::DoNotOptimize(out.vertices.data());
  }
  state.SetLabel(normals ? "with normals" : "vertices, landmarks, nodes");
}
BENCHMARK(BM_DeformationLayerDdc)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_VertexDqsDdc(benchmark::State& state) {
  const DdcFixture* f = Fixture();
  if (!f) {
    state.SkipWithError("shared DDC data not found");
    return;
  }
  std::vector<RigidTransformd> rest, pose, bones;
  ComputeWorldFromJoint(f->character.skeleton, f->character.rest_dofs.data(), &rest);
  for (RigidTransformd& r : rest) r = r.Inverse();
  ComputeWorldFromJoint(f->character.skeleton, f->motion.frames[500].data(), &pose);
  std::vector<Eigen::Vector3d> out;
  for (auto _ : state) {
    ComputeBoneTransforms(f->character.skin, pose, rest, &bones);
    SkinPoints(f->character.skin, bones, f->character.mesh.vertices,
               SkinningMethod::kDualQuaternion, &out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_VertexDqsDdc)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace deepcap

BENCHMARK_MAIN();
