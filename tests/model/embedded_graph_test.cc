#include "model/embedded_graph.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "core/error.h"
#include "io/assimp_character.h"
#include "io/character_io.h"
#include "io/mesh_io.h"
#include "model/mesh_topology.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

// A strip of 2 x 21 vertices, vertex (x, y) = index 2x + y at (x, y, 0), each quad split along
// the diagonal (x, 0)-(x+1, 1). Hops: same row |x - x'|; (x,0)->(x',1): x' - x if x' > x, else
// x - x' + 1; (x,1)->(x',0): x - x' if x' < x, else x' - x + 1.
constexpr int kStripLength = 21;
int StripVertex(int x, int y) { return 2 * x + y; }

Mesh Strip() {
  Mesh mesh;
  for (int x = 0; x < kStripLength; ++x)
    for (int y = 0; y < 2; ++y) mesh.vertices.emplace_back(x, y, 0);
  for (int x = 0; x + 1 < kStripLength; ++x) {
    mesh.faces.emplace_back(StripVertex(x, 0), StripVertex(x + 1, 0), StripVertex(x + 1, 1));
    mesh.faces.emplace_back(StripVertex(x, 0), StripVertex(x + 1, 1), StripVertex(x, 1));
  }
  return mesh;
}

// Nodes A (0,0), B (10,0), C (16,0), D (10,1), slightly off the surface; faces ABD and BCD.
Mesh StripGraph() {
  Mesh graph;
  graph.vertices = {{0, 0, 0.2}, {10, 0, 0.2}, {16, 0, 0.2}, {10, 1, 0.2}};
  graph.faces = {{0, 1, 3}, {1, 2, 3}};
  return graph;
}

// Weight of `node` at vertex i, 0 when not connected.
double WeightOf(const EmbeddedGraph& graph, int i, int node) {
  for (int q = graph.vertex_begin[i]; q < graph.vertex_begin[i + 1]; ++q)
    if (graph.vertex_node[q] == node) return graph.vertex_weight[q];
  return 0.0;
}

TEST(EmbeddedGraph, StripByHand) {
  const Mesh strip = Strip();
  std::vector<double> rigidity(strip.NumVertices());
  for (int i = 0; i < strip.NumVertices(); ++i) rigidity[i] = 1.0 + i % 7;
  const EmbeddedGraph graph = BuildEmbeddedGraphFromGraphMesh(strip, StripGraph(), rigidity,
                                                              {{15.2, 0.4, 3.0}, {-5.0, 0.0, 0.0}});
  ASSERT_NO_THROW(graph.Validate("strip"));

  EXPECT_EQ(graph.node_vertex, (std::vector<int>{StripVertex(0, 0), StripVertex(10, 0),
                                                 StripVertex(16, 0), StripVertex(10, 1)}));
  EXPECT_EQ(graph.node_position[2], Eigen::Vector3d(16, 0, 0));
  // A: B, D at 10 hops -> 5. B: A 10, C 6, D 1 -> 5. C: B 6, D 7 -> 3. D: A 10, B 1, C 7 -> 5.
  EXPECT_EQ(graph.node_radius, (std::vector<int>{5, 5, 3, 5}));
  // Edges from the faces ABD, BCD.
  ASSERT_EQ(graph.NumEdges(), 5);
  const std::vector<Eigen::Vector2i> edges = {{0, 1}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  EXPECT_EQ(graph.edges, edges);
  EXPECT_EQ(graph.neighbor_begin, (std::vector<int>{0, 2, 5, 7, 10}));
  EXPECT_EQ(graph.neighbor_node, (std::vector<int>{1, 3, 0, 2, 3, 1, 3, 0, 1, 2}));
  for (int k = 0; k < graph.NumNodes(); ++k)
    for (int a = graph.neighbor_begin[k]; a < graph.neighbor_begin[k + 1]; ++a) {
      const Eigen::Vector2i& e = graph.edges[graph.neighbor_edge[a]];
      EXPECT_TRUE((e[0] == k && e[1] == graph.neighbor_node[a]) ||
                  (e[1] == k && e[0] == graph.neighbor_node[a]));
    }

  // (3,0): only A at 3 hops -> weight 1.
  EXPECT_EQ(graph.NumVertexNodes(StripVertex(3, 0)), 1);
  EXPECT_DOUBLE_EQ(WeightOf(graph, StripVertex(3, 0), 0), 1.0);
  // (7,0): B at 3 hops (d 0.6), D at 3 hops (d 0.6) -> 1/2 each.
  EXPECT_EQ(graph.NumVertexNodes(StripVertex(7, 0)), 2);
  EXPECT_DOUBLE_EQ(WeightOf(graph, StripVertex(7, 0), 1), 0.5);
  EXPECT_DOUBLE_EQ(WeightOf(graph, StripVertex(7, 0), 3), 0.5);
  // (8,1): B at 3 hops (d 0.6), D at 2 hops (d 0.4); A at 8 and C at 9 are out of reach.
  const double wb = std::exp(-0.5 * 0.36), wd = std::exp(-0.5 * 0.16);
  EXPECT_EQ(graph.NumVertexNodes(StripVertex(8, 1)), 2);
  EXPECT_NEAR(WeightOf(graph, StripVertex(8, 1), 1), wb / (wb + wd), 1e-15);
  EXPECT_NEAR(WeightOf(graph, StripVertex(8, 1), 3), wd / (wb + wd), 1e-15);
  // (13,0): B 3 hops (0.6), C 3 hops (d 1, the edge of its reach), D 4 hops (0.8).
  const double w13[3] = {std::exp(-0.18), std::exp(-0.5), std::exp(-0.32)};
  const double s13 = w13[0] + w13[1] + w13[2];
  EXPECT_NEAR(WeightOf(graph, StripVertex(13, 0), 1), w13[0] / s13, 1e-15);
  EXPECT_NEAR(WeightOf(graph, StripVertex(13, 0), 2), w13[1] / s13, 1e-15);
  EXPECT_NEAR(WeightOf(graph, StripVertex(13, 0), 3), w13[2] / s13, 1e-15);
  // (20,0) and (20,1) are 4 hops from C (radius 3) and farther from the rest: fallback to C.
  EXPECT_EQ(graph.unconnected_vertices, 2);
  for (int y = 0; y < 2; ++y) {
    EXPECT_EQ(graph.NumVertexNodes(StripVertex(20, y)), 1);
    EXPECT_EQ(WeightOf(graph, StripVertex(20, y), 2), 1.0);
  }
  // C reaches row 0 x 13..19, row 1 x 14..19, plus the two fallback vertices.
  std::vector<int> connected_to_c;
  for (int i = 0; i < strip.NumVertices(); ++i)
    if (WeightOf(graph, i, 2) > 0) connected_to_c.push_back(i);
  EXPECT_EQ(connected_to_c.size(), 15u);

  // s_k = mean rigidity of the connected vertices; u_kl = (s_k + s_l) / 2.
  for (int k = 0; k < graph.NumNodes(); ++k) {
    double sum = 0;
    int count = 0;
    for (int i = 0; i < strip.NumVertices(); ++i)
      if (WeightOf(graph, i, k) > 0) sum += rigidity[i], ++count;
    EXPECT_NEAR(graph.node_rigidity[k], sum / count, 1e-12) << k;
  }
  double c_sum = 0;
  for (int i : connected_to_c) c_sum += rigidity[i];
  EXPECT_NEAR(graph.node_rigidity[2], c_sum / 15, 1e-12);
  for (int e = 0; e < graph.NumEdges(); ++e)
    EXPECT_DOUBLE_EQ(graph.edge_weight[e], 0.5 * (graph.node_rigidity[graph.edges[e][0]] +
                                                  graph.node_rigidity[graph.edges[e][1]]));
  // Landmarks: (15.2, 0.4, 3) is closest to C, (-5, 0, 0) to A.
  EXPECT_EQ(graph.landmark_node, (std::vector<int>{2, 0}));

  const EmbeddedGraphStats stats = graph.Stats();
  EXPECT_EQ(stats.nodes, 4);
  EXPECT_EQ(stats.edges, 5);
  EXPECT_EQ(stats.min_nodes_per_vertex, 1);
  EXPECT_EQ(stats.unconnected_vertices, 2);
}

TEST(EmbeddedGraph, GraphVerticesTakeUnusedTemplateVertices) {
  Mesh graph_mesh;
  // Three graph vertices at (5,0): the first gets (5,0), the others the next closest free ones.
  graph_mesh.vertices = {{5, 0, 0}, {5, 0, 0}, {5.1, 0, 0}, {15, 1, 0}};
  graph_mesh.faces = {{0, 1, 3}, {1, 2, 3}};
  const EmbeddedGraph graph = BuildEmbeddedGraphFromGraphMesh(Strip(), graph_mesh);
  ASSERT_EQ(graph.NumNodes(), 4);
  EXPECT_EQ(graph.node_vertex[0], StripVertex(5, 0));
  // (5,1), (4,0) and (6,0) are all 1 away; the lowest index wins: (4,0) = 8.
  EXPECT_EQ(graph.node_vertex[1], StripVertex(4, 0));
  // From (5.1, 0): (6,0) at 0.9.
  EXPECT_EQ(graph.node_vertex[2], StripVertex(6, 0));
  EXPECT_EQ(graph.node_vertex[3], StripVertex(15, 1));
  // Rigidity defaults to 1.
  for (double s : graph.node_rigidity) EXPECT_EQ(s, 1.0);
  for (double u : graph.edge_weight) EXPECT_EQ(u, 1.0);
}

TEST(EmbeddedGraph, RejectsBadInput) {
  try {
    BuildEmbeddedGraphFromGraphMesh(Strip(), StripGraph(), std::vector<double>(3, 1.0));
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected 42 vertex rigidities"));
  }
  Mesh too_many;
  too_many.vertices.assign(43, Eigen::Vector3d::Zero());
  EXPECT_THROW(BuildEmbeddedGraphFromGraphMesh(Strip(), too_many), Error);
  EXPECT_THROW(BuildEmbeddedGraphFromTemplate(Strip(), 0), Error);
  EmbeddedGraph graph = BuildEmbeddedGraphFromGraphMesh(Strip(), StripGraph());
  graph.vertex_weight[0] *= 2;
  try {
    graph.Validate("broken");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("broken: vertex 0: expected weights summing to 1"));
  }
}

// Mutation check: a graph vertex at 1e308 (finite to the OBJ reader) or inf (via OFF) has an inf
// distance to every template vertex, so no vertex was closest and used[-1] corrupted the heap.
TEST(EmbeddedGraph, RefusesFarOrNonFiniteGraphVertices) {
  for (double bad : {1e308, -1e308, std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::quiet_NaN(), 2e7}) {
    Mesh graph_mesh = StripGraph();
    graph_mesh.vertices[2].y() = bad;
    try {
      BuildEmbeddedGraphFromGraphMesh(Strip(), graph_mesh);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("embedded graph mesh: expected vertex coordinates finite "
                                      "and within +-1e7 mm, found vertex 2 at ("));
    }
  }
}

TEST(EmbeddedGraph, TemplateBuildOnStripConnectsEverything) {
  const EmbeddedGraph graph = BuildEmbeddedGraphFromTemplate(Strip(), 4, {}, 7);
  ASSERT_NO_THROW(graph.Validate("strip"));
  EXPECT_EQ(graph.NumNodes(), 4);
  // Voronoi cells along a strip: a chain of three edges.
  EXPECT_EQ(graph.NumEdges(), 3);
  EXPECT_EQ(BuildEmbeddedGraphFromTemplate(Strip(), 4, {}, 7).node_vertex, graph.node_vertex);
  // More nodes than vertices: every vertex becomes a node.
  EXPECT_EQ(BuildEmbeddedGraphFromTemplate(Strip(), 100).NumNodes(), 42);
}

TEST(EmbeddedGraph, TemplateBuildSeedsEveryComponent) {
  // Two strips side by side plus an unreferenced vertex.
  Mesh mesh = Strip();
  const int offset = mesh.NumVertices();
  for (int i = 0; i < offset; ++i)
    mesh.vertices.push_back(mesh.vertices[i] + Eigen::Vector3d(0, 0, 50));
  for (int f = 0, nf = mesh.NumFaces(); f < nf; ++f)
    mesh.faces.push_back(mesh.faces[f] + Eigen::Vector3i::Constant(offset));
  mesh.vertices.emplace_back(100, 100, 100);
  const EmbeddedGraph graph = BuildEmbeddedGraphFromTemplate(mesh, 1);
  ASSERT_NO_THROW(graph.Validate("two strips"));
  ASSERT_EQ(graph.NumNodes(), 2);
  EXPECT_NE(graph.node_vertex[0] < offset, graph.node_vertex[1] < offset);
  EXPECT_EQ(graph.NumEdges(), 0);
  EXPECT_EQ(graph.NumVertexNodes(mesh.NumVertices() - 1), 1);  // the isolated vertex
}

// --- The shared DDC character -------------------------------------------------------------

struct Ddc {
  Mesh mesh;
  std::vector<double> rigidity;
  std::vector<int> hand;  // hand_segmentation.txt: 0 body, 1/2 hands
};

const Ddc& LoadDdc() {
  static const Ddc ddc = [] {
    Ddc d;
    d.mesh = ReadObj(testing::DdcPath("ddc.obj"));
    d.rigidity =
        ReadSegmentationRigidity(testing::DdcPath("segmentation.txt"), d.mesh.NumVertices());
    std::ifstream in(testing::DdcPath("hand_segmentation.txt"));
    int label;
    while (in >> label) d.hand.push_back(label);
    return d;
  }();
  return ddc;
}

#define REQUIRE_DDC()                                         \
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc_graph.obj"));    \
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("segmentation.txt")); \
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("hand_segmentation.txt"))

TEST(EmbeddedGraph, DdcGraphMeshMatchesTheOriginal) {
  REQUIRE_DDC();
  const Ddc& ddc = LoadDdc();
  const EmbeddedGraph graph = BuildEmbeddedGraphFromGraphMesh(
      ddc.mesh, ReadObj(testing::DdcPath("ddc_graph.obj")), ddc.rigidity);
  ASSERT_NO_THROW(graph.Validate("ddc"));
  const EmbeddedGraphStats stats = graph.Stats();
  RecordProperty("edges", stats.edges);
  RecordProperty("mean_nodes_per_vertex", std::to_string(stats.mean_nodes_per_vertex));
  EXPECT_EQ(stats.nodes, 852);
  EXPECT_EQ(stats.unconnected_vertices, 0);
  EXPECT_EQ(stats.min_nodes_per_vertex, 1);
  EXPECT_EQ(stats.max_nodes_per_vertex, 15);
  EXPECT_NEAR(stats.mean_nodes_per_vertex, 6.07, 0.1);
  std::printf(
      "DDC graph mesh: %d nodes, %d edges, nodes per vertex %d / %.4f / %d, "
      "unconnected %d\n",
      stats.nodes, stats.edges, stats.min_nodes_per_vertex, stats.mean_nodes_per_vertex,
      stats.max_nodes_per_vertex, stats.unconnected_vertices);
  // Node vertices are distinct, rigidities lie within the per-vertex range.
  std::vector<int> sorted = graph.node_vertex;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end());
  for (double s : graph.node_rigidity) {
    EXPECT_GE(s, 10.0);
    EXPECT_LE(s, 200.0);
  }
}

// Area of each node's geodesic Voronoi cell.
std::vector<double> CellAreas(const Mesh& mesh, const EmbeddedGraph& graph) {
  const VertexAdjacency adjacency = ComputeVertexAdjacency(mesh);
  std::vector<double> distance(mesh.NumVertices(), std::numeric_limits<double>::infinity());
  std::vector<int> label(mesh.NumVertices(), -1);
  for (int k = 0; k < graph.NumNodes(); ++k)
    LowerGeodesicDistances(mesh, adjacency, graph.node_vertex[k], k, &distance, &label);
  const std::vector<double> vertex_area = VertexAreas(mesh);
  std::vector<double> area(graph.NumNodes(), 0.0);
  for (int v = 0; v < mesh.NumVertices(); ++v)
    if (label[v] >= 0) area[label[v]] += vertex_area[v];
  return area;
}

double Median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// Nodes per area on the hands over nodes per area on the whole body.
double HandDensityRatio(const Ddc& ddc, const EmbeddedGraph& graph) {
  const std::vector<double> vertex_area = VertexAreas(ddc.mesh);
  double hand_area = 0, total_area = 0;
  for (int v = 0; v < ddc.mesh.NumVertices(); ++v) {
    total_area += vertex_area[v];
    if (ddc.hand[v] != 0) hand_area += vertex_area[v];
  }
  int hand_nodes = 0;
  for (int v : graph.node_vertex) hand_nodes += ddc.hand[v] != 0;
  return (hand_nodes / hand_area) / (graph.NumNodes() / total_area);
}

TEST(EmbeddedGraph, DdcTemplateBuildIsEven) {
  REQUIRE_DDC();
  const Ddc& ddc = LoadDdc();
  ASSERT_EQ(static_cast<int>(ddc.hand.size()), ddc.mesh.NumVertices());
  const EmbeddedGraph graph = BuildEmbeddedGraphFromTemplate(ddc.mesh, 500, ddc.rigidity, 1);
  ASSERT_NO_THROW(graph.Validate("ddc template"));
  const EmbeddedGraphStats stats = graph.Stats();
  EXPECT_EQ(stats.nodes, 500);
  EXPECT_GE(stats.min_nodes_per_vertex, 1);
  const std::vector<double> area = CellAreas(ddc.mesh, graph);
  const double ratio = *std::max_element(area.begin(), area.end()) / Median(area);
  const double hand_ratio = HandDensityRatio(ddc, graph);
  const double graph_mesh_hand_ratio = HandDensityRatio(
      ddc, BuildEmbeddedGraphFromGraphMesh(ddc.mesh, ReadObj(testing::DdcPath("ddc_graph.obj"))));
  std::printf(
      "DDC template 500: %d edges, nodes per vertex %d / %.4f / %d, unconnected %d, "
      "max/median cell area %.3f, hand density ratio %.3f (graph mesh: %.3f)\n",
      stats.edges, stats.min_nodes_per_vertex, stats.mean_nodes_per_vertex,
      stats.max_nodes_per_vertex, stats.unconnected_vertices, ratio, hand_ratio,
      graph_mesh_hand_ratio);
  EXPECT_LT(ratio, 6.0);
  EXPECT_LT(hand_ratio, 1.5);
  // Deterministic for a seed.
  EXPECT_EQ(BuildEmbeddedGraphFromTemplate(ddc.mesh, 500, ddc.rigidity, 1).node_vertex,
            graph.node_vertex);
}

TEST(EmbeddedGraph, BcnEpilepticTemplateBuildConnectsEveryVertex) {
  const std::string path = testing::AssimpModelPath("X/BCN_Epileptic.X");
  DEEPCAP_REQUIRE_FILE(path);
  const Character character = ReadAssimpCharacter(path);
  const MeshComponents components = ComputeMeshComponents(ComputeVertexAdjacency(character.mesh));
  const EmbeddedGraph graph = BuildEmbeddedGraphFromTemplate(character.mesh, 500, {}, 3);
  ASSERT_NO_THROW(graph.Validate("bcn"));
  const EmbeddedGraphStats stats = graph.Stats();
  std::printf(
      "BCN_Epileptic: %d vertices, %d components, %d nodes, %d edges, nodes per "
      "vertex %d / %.4f / %d, unconnected %d\n",
      character.mesh.NumVertices(), components.count, stats.nodes, stats.edges,
      stats.min_nodes_per_vertex, stats.mean_nodes_per_vertex, stats.max_nodes_per_vertex,
      stats.unconnected_vertices);
  EXPECT_EQ(stats.nodes, std::max(500, components.count));
  EXPECT_GE(stats.min_nodes_per_vertex, 1);
  // Every component holds a node.
  std::vector<char> has_node(components.count, 0);
  for (int v : graph.node_vertex) has_node[components.component[v]] = 1;
  EXPECT_EQ(std::count(has_node.begin(), has_node.end(), 1), components.count);
}

}  // namespace
}  // namespace deepcap
