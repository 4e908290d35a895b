#include "io/graph_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "core/text_file.h"
#include "io/character_io.h"
#include "io/mesh_io.h"
#include "test_data.h"
#include "text_edit.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

// A 2 x 12 strip of quads with irrational coordinates, so the round trip has digits to lose.
Mesh Strip() {
  Mesh mesh;
  for (int x = 0; x < 12; ++x)
    for (int y = 0; y < 2; ++y) mesh.vertices.emplace_back(x * M_PI, y * std::sqrt(2.0), x / 3.0);
  for (int x = 0; x + 1 < 12; ++x) {
    mesh.faces.emplace_back(2 * x, 2 * x + 2, 2 * x + 3);
    mesh.faces.emplace_back(2 * x, 2 * x + 3, 2 * x + 1);
  }
  return mesh;
}

EmbeddedGraph StripGraph() {
  const Mesh strip = Strip();
  std::vector<double> rigidity;
  for (int i = 0; i < strip.NumVertices(); ++i) rigidity.push_back(10.0 + std::sqrt(i));
  EmbeddedGraph graph =
      BuildEmbeddedGraphFromTemplate(strip, 4, rigidity, 5, {{0.1, 0.2, 0.3}, {30.0, 1.0, 3.0}});
  return graph;
}

void ExpectSameGraph(const EmbeddedGraph& a, const EmbeddedGraph& b) {
  EXPECT_EQ(a.num_template_vertices, b.num_template_vertices);
  EXPECT_EQ(a.unconnected_vertices, b.unconnected_vertices);
  EXPECT_EQ(a.node_vertex, b.node_vertex);
  EXPECT_EQ(a.node_position, b.node_position);  // exact
  EXPECT_EQ(a.node_radius, b.node_radius);
  EXPECT_EQ(a.node_rigidity, b.node_rigidity);
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.edge_weight, b.edge_weight);
  EXPECT_EQ(a.neighbor_begin, b.neighbor_begin);
  EXPECT_EQ(a.neighbor_node, b.neighbor_node);
  EXPECT_EQ(a.neighbor_edge, b.neighbor_edge);
  EXPECT_EQ(a.vertex_begin, b.vertex_begin);
  EXPECT_EQ(a.vertex_node, b.vertex_node);
  EXPECT_EQ(a.vertex_weight, b.vertex_weight);
  EXPECT_EQ(a.landmark_node, b.landmark_node);
}

TEST(GraphIo, RoundTripIsExact) {
  const std::string path = testing::TempDir("graph_io") + "/strip.graph.json";
  const EmbeddedGraph graph = StripGraph();
  ASSERT_EQ(graph.landmark_node.size(), 2u);
  WriteEmbeddedGraph(path, graph);
  const std::string text = ReadFileToString(path);
  EXPECT_THAT(text, HasSubstr("\"format\": \"deepcap embedded graph v1\""));
  ExpectSameGraph(ReadEmbeddedGraph(path, 24), graph);
  // Writing what was read gives the same bytes.
  WriteEmbeddedGraph(path, ReadEmbeddedGraph(path));
  EXPECT_EQ(ReadFileToString(path), text);
}

TEST(GraphIo, DdcRoundTripWithLandmarks) {
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc_graph.obj"));
  const Character character = LoadCharacter(testing::DdcPath("ddc.character"));
  const EmbeddedGraph graph =
      BuildEmbeddedGraphFromGraphMesh(character.mesh, ReadObj(testing::DdcPath("ddc_graph.obj")),
                                      character.vertex_rigidity, LandmarkRestPositions(character));
  EXPECT_EQ(static_cast<int>(graph.landmark_node.size()), character.landmarks.Size());
  const std::string dir = testing::TempDir("graph_io_ddc");
  WriteEmbeddedGraph(dir + "/ddc.graph.json", graph);
  ExpectSameGraph(ReadEmbeddedGraphFor(dir + "/ddc.graph.json", character), graph);

  // Without landmark nodes in the file they are attached from the character.
  EmbeddedGraph without = graph;
  without.landmark_node.clear();
  WriteEmbeddedGraph(dir + "/bare.graph.json", without);
  EXPECT_EQ(ReadEmbeddedGraphFor(dir + "/bare.graph.json", character).landmark_node,
            graph.landmark_node);
}

// The written strip graph with `from` replaced by `to` (first occurrence).
std::string Edited(const std::string& from, const std::string& to) {
  const std::string path = testing::TempDir("graph_io_edit") + "/g.json";
  WriteEmbeddedGraph(path, StripGraph());
  return testing::Replace(ReadFileToString(path), from, to);
}

std::string ParseError(const std::string& contents, int expected_vertices = -1) {
  try {
    ParseEmbeddedGraph("bad.graph.json", contents, expected_vertices);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(GraphIo, BadInput) {
  EXPECT_THAT(ParseError(Edited("embedded graph v1", "embedded graph v2")),
              HasSubstr("bad.graph.json: format: expected \"deepcap embedded graph v1\", found "
                        "'\"deepcap embedded graph v2\"'"));
  EXPECT_THAT(ParseError(Edited("", ""), 25),
              HasSubstr("bad.graph.json: template_vertices: expected 25 (the character's "
                        "template vertices), found '24'"));
  EXPECT_THAT(ParseError(Edited("\"template_vertices\": 24", "\"template_vertices\": 23")),
              HasSubstr("vertex_nodes: expected 23 entries (template_vertices), found 24"));
  EXPECT_THAT(ParseError(Edited("{\"vertex\": ", "{\"vertex\": 99")),
              HasSubstr("bad.graph.json: nodes[0].vertex: expected a template vertex in [0, 24)"));
  EXPECT_THAT(ParseError(Edited("\"edges\": [\n  [0, ", "\"edges\": [\n  [7, ")),
              HasSubstr("bad.graph.json: edges[0]: expected a node in [0, 4), found '7'"));
  EXPECT_THAT(ParseError(Edited("\"vertex_nodes\": [\n  [[", "\"vertex_nodes\": [\n  [[4")),
              HasSubstr("bad.graph.json: vertex_nodes[0]: expected a node in [0, 4)"));
  EXPECT_THAT(ParseError(Edited("\"landmark_nodes\": [", "\"landmark_nodes\": [-1, ")),
              HasSubstr("landmark_nodes[0]: expected a node in [0, 4), found '-1'"));
  EXPECT_THAT(ParseError(Edited("\"radius\": ", "\"radius\": 0.5, \"r\": ")),
              HasSubstr("nodes[0].radius: expected a hop count in [1, "));
  // Vertex 0's weights scaled by 1/2.
  std::string halved = Edited("", "");
  const std::string key = "\"vertex_nodes\": [\n";
  const size_t line = halved.find(key) + key.size();
  const size_t end = halved.find('\n', line);
  const EmbeddedGraph graph = StripGraph();
  std::string entry = "  [";
  for (int q = graph.vertex_begin[0]; q < graph.vertex_begin[1]; ++q)
    entry += (q ? ", [" : "[") + std::to_string(graph.vertex_node[q]) + ", " +
             std::to_string(graph.vertex_weight[q] / 2) + "]";
  halved.replace(line, end - line, entry + "],");
  EXPECT_THAT(ParseError(halved), HasSubstr("vertex_nodes[0]: expected weights summing to 1"));
  EXPECT_THAT(ParseError(Edited("\"nodes\"", "\"knots\"")),
              HasSubstr("bad.graph.json: expected a field \"nodes\""));
  EXPECT_THAT(ParseError(Edited("\"position\": [", "\"position\": [1, ")),
              HasSubstr("nodes[0].position: expected an array of 3"));
  EXPECT_THAT(ParseError("{\n \"format\": ]\n}\n"),
              HasSubstr("bad.graph.json:2: expected valid JSON"));
  EXPECT_THAT(ParseError(Edited("", "").substr(0, 300)), HasSubstr("expected valid JSON"));
}

TEST(GraphIo, ReadForCharacterChecksTheTemplate) {
  const std::string dir = testing::TempDir("graph_io_character");
  const std::string path = dir + "/strip.graph.json";
  WriteEmbeddedGraph(path, StripGraph());
  Character character;
  character.source_path = "strip.character";
  character.mesh = Strip();
  // The file has two landmark nodes, the character none.
  try {
    ReadEmbeddedGraphFor(path, character);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": landmark_nodes: expected 0 entries (the "
                                           "character's landmarks), found 2"));
  }
  // Another template with the same vertex count: positions disagree.
  for (Eigen::Vector3d& v : character.mesh.vertices) v.x() += 1.0;
  try {
    ReadEmbeddedGraphFor(path, character);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": nodes[0].position: expected the position of "
                                           "template vertex"));
    EXPECT_THAT(e.what(), HasSubstr("strip.character"));
  }
  character.mesh.vertices.pop_back();
  character.mesh.faces.pop_back();
  try {
    ReadEmbeddedGraphFor(path, character);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": template_vertices: expected 23"));
  }
}

TEST(GraphIo, WriterRefusesAnInconsistentGraphAndLeavesNoFile) {
  const std::string dir = testing::TempDir("graph_io_refuse");
  EmbeddedGraph graph = StripGraph();
  graph.vertex_node[0] = 9;
  EXPECT_THROW(WriteEmbeddedGraph(dir + "/g.json", graph), Error);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace deepcap
