// deepcap build-graph --character=PATH [--graph_mesh=PATH | --nodes=500] --out=GRAPH
// Builds the embedded deformation graph once per character and prints its statistics.
#include <chrono>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "core/error.h"
#include "io/graph_io.h"
#include "io/mesh_io.h"
#include "model/embedded_graph.h"

DEFINE_string(graph_mesh, "",
              "decimated graph mesh whose vertices are the nodes (as the original)");
DEFINE_int32(nodes, 500, "node count when building from the template alone");
DEFINE_uint32(graph_seed, 0, "seed of the first node when building from the template");
DEFINE_string(out, "", "output path");

namespace deepcap {

int RunBuildGraph() {
  if (FLAGS_out.empty()) throw Error("--out: expected an output path for the graph");
  const Character character = LoadCharacterFromFlags();
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Eigen::Vector3d> landmarks = LandmarkRestPositions(character);
  EmbeddedGraph graph;
  if (!FLAGS_graph_mesh.empty()) {
    graph = BuildEmbeddedGraphFromGraphMesh(character.mesh, ReadMesh(FLAGS_graph_mesh),
                                            character.vertex_rigidity, landmarks);
  } else {
    if (FLAGS_nodes <= 0) throw Error("--nodes: expected a positive node count");
    graph = BuildEmbeddedGraphFromTemplate(character.mesh, FLAGS_nodes, character.vertex_rigidity,
                                           FLAGS_graph_seed, landmarks);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteEmbeddedGraph(FLAGS_out, graph);
  const EmbeddedGraphStats stats = graph.Stats();
  nlohmann::json info;
  info["nodes"] = stats.nodes;
  info["edges"] = stats.edges;
  info["nodes_per_vertex"] = {{"min", stats.min_nodes_per_vertex},
                              {"mean", stats.mean_nodes_per_vertex},
                              {"max", stats.max_nodes_per_vertex}};
  info["unconnected_vertices"] = stats.unconnected_vertices;
  info["landmarks"] = graph.landmark_node.size();
  info["seconds"] = seconds;
  info["out"] = FLAGS_out;
  std::printf("%s\n", info.dump(1).c_str());
  return 0;
}

}  // namespace deepcap
