#include "io/graph_io.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"
#include "io/json_util.h"

namespace deepcap {
namespace {

constexpr char kFormat[] = "deepcap embedded graph v1";

using Json = nlohmann::json;

// Reads fields of one JSON file, naming the file and the entry in its errors.
class GraphJsonReader {
 public:
  explicit GraphJsonReader(std::string name) : name_(std::move(name)) {}

  [[noreturn]] void Fail(const std::string& where, const std::string& expected,
                         const Json* found = nullptr) const {
    std::string message =
        name_ + ": " + (where.empty() ? "" : where + ": ") + "expected " + expected;
    if (found) message += ", found '" + DescribeJson(*found) + "'";
    throw Error(message);
  }

  const Json& Field(const Json& object, const std::string& where, const char* key) const {
    const auto it = object.find(key);
    if (it == object.end()) Fail(where, std::string("a field \"") + key + "\"");
    return *it;
  }

  const Json& Array(const Json& value, const std::string& where, size_t size = 0) const {
    if (!value.is_array() || (size > 0 && value.size() != size))
      Fail(where, size > 0 ? "an array of " + std::to_string(size) : "an array", &value);
    return value;
  }

  int Int(const Json& value, const std::string& where, int lo, int hi, const char* what) const {
    if (!value.is_number_integer() || value.get<long long>() < lo || value.get<long long>() >= hi)
      Fail(where,
           std::string(what) + " in [" + std::to_string(lo) + ", " + std::to_string(hi) + ")",
           &value);
    return value.get<int>();
  }

  double Double(const Json& value, const std::string& where) const {
    if (!value.is_number()) Fail(where, "a number", &value);
    return value.get<double>();
  }

 private:
  std::string name_;
};

constexpr int kIntMax = std::numeric_limits<int>::max();

std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

}  // namespace

void WriteEmbeddedGraph(const std::string& path, const EmbeddedGraph& graph) {
  graph.Validate(path);
  std::string out;
  out.reserve(64 * graph.NumNodes() + 32 * graph.vertex_node.size());
  out += "{\n \"format\": \"" + std::string(kFormat) + "\",\n";
  out += " \"template_vertices\": " + std::to_string(graph.num_template_vertices) + ",\n";
  out += " \"unconnected_vertices\": " + std::to_string(graph.unconnected_vertices) + ",\n";
  out += " \"nodes\": [";
  for (int k = 0; k < graph.NumNodes(); ++k) {
    const Eigen::Vector3d& p = graph.node_position[k];
    out += std::string(k ? "," : "") + "\n  {\"vertex\": " + std::to_string(graph.node_vertex[k]) +
           ", \"position\": [" + Number(p.x()) + ", " + Number(p.y()) + ", " + Number(p.z()) +
           "], \"radius\": " + std::to_string(graph.node_radius[k]) +
           ", \"rigidity\": " + Number(graph.node_rigidity[k]) + "}";
  }
  out += "\n ],\n \"edges\": [";
  for (int e = 0; e < graph.NumEdges(); ++e)
    out += std::string(e ? "," : "") + "\n  [" + std::to_string(graph.edges[e][0]) + ", " +
           std::to_string(graph.edges[e][1]) + ", " + Number(graph.edge_weight[e]) + "]";
  out += "\n ],\n \"vertex_nodes\": [";
  for (int i = 0; i < graph.num_template_vertices; ++i) {
    out += std::string(i ? "," : "") + "\n  [";
    for (int q = graph.vertex_begin[i]; q < graph.vertex_begin[i + 1]; ++q)
      out += std::string(q > graph.vertex_begin[i] ? ", " : "") + "[" +
             std::to_string(graph.vertex_node[q]) + ", " + Number(graph.vertex_weight[q]) + "]";
    out += "]";
  }
  out += "\n ],\n \"landmark_nodes\": [";
  for (size_t m = 0; m < graph.landmark_node.size(); ++m)
    out += (m ? ", " : "") + std::to_string(graph.landmark_node[m]);
  out += "]\n}\n";
  WriteStringAtomically(path, out);
}

EmbeddedGraph ParseEmbeddedGraph(const std::string& name, const std::string& contents,
                                 int expected_template_vertices) try {
  const Json json = ParseJson(name, contents);
  const GraphJsonReader r(name);
  if (!json.is_object()) r.Fail("", "a JSON object");
  const Json& format = r.Field(json, "", "format");
  if (format != kFormat) r.Fail("format", std::string("\"") + kFormat + "\"", &format);

  EmbeddedGraph graph;
  graph.num_template_vertices =
      r.Int(r.Field(json, "", "template_vertices"), "template_vertices", 1, kIntMax, "a count");
  const int n = graph.num_template_vertices;
  if (expected_template_vertices >= 0 && n != expected_template_vertices)
    r.Fail("template_vertices",
           std::to_string(expected_template_vertices) + " (the character's template vertices)",
           &json["template_vertices"]);
  if (json.contains("unconnected_vertices"))
    graph.unconnected_vertices =
        r.Int(json["unconnected_vertices"], "unconnected_vertices", 0, n + 1, "a count");

  const Json& nodes = r.Array(r.Field(json, "", "nodes"), "nodes");
  const int num_nodes = static_cast<int>(nodes.size());
  for (int k = 0; k < num_nodes; ++k) {
    const std::string where = "nodes[" + std::to_string(k) + "]";
    const Json& node = nodes[k];
    if (!node.is_object()) r.Fail(where, "an object", &node);
    graph.node_vertex.push_back(
        r.Int(r.Field(node, where, "vertex"), where + ".vertex", 0, n, "a template vertex"));
    const Json& p = r.Array(r.Field(node, where, "position"), where + ".position", 3);
    graph.node_position.emplace_back(r.Double(p[0], where + ".position"),
                                     r.Double(p[1], where + ".position"),
                                     r.Double(p[2], where + ".position"));
    graph.node_radius.push_back(
        r.Int(r.Field(node, where, "radius"), where + ".radius", 1, kIntMax, "a hop count"));
    graph.node_rigidity.push_back(r.Double(r.Field(node, where, "rigidity"), where + ".rigidity"));
  }

  const Json& edges = r.Array(r.Field(json, "", "edges"), "edges");
  for (size_t e = 0; e < edges.size(); ++e) {
    const std::string where = "edges[" + std::to_string(e) + "]";
    const Json& edge = r.Array(edges[e], where, 3);
    const int k = r.Int(edge[0], where, 0, num_nodes, "a node");
    const int l = r.Int(edge[1], where, 0, num_nodes, "a node");
    if (k >= l) r.Fail(where, "k < l", &edge);
    if (e > 0 &&
        (graph.edges.back()[0] > k || (graph.edges.back()[0] == k && graph.edges.back()[1] >= l)))
      r.Fail(where, "edges sorted by (k, l) without repeats", &edge);
    graph.edges.emplace_back(k, l);
    graph.edge_weight.push_back(r.Double(edge[2], where));
  }
  graph.RebuildAdjacency();

  const Json& vertex_nodes = r.Array(r.Field(json, "", "vertex_nodes"), "vertex_nodes");
  if (static_cast<int>(vertex_nodes.size()) != n)
    r.Fail("vertex_nodes", std::to_string(n) + " entries (template_vertices), found " +
                               std::to_string(vertex_nodes.size()));
  graph.vertex_begin.assign(1, 0);
  for (int i = 0; i < n; ++i) {
    const std::string where = "vertex_nodes[" + std::to_string(i) + "]";
    const Json& links = r.Array(vertex_nodes[i], where);
    if (links.empty()) r.Fail(where, "at least one [node, weight]", &links);
    double sum = 0.0;
    for (size_t q = 0; q < links.size(); ++q) {
      const Json& link = r.Array(links[q], where, 2);
      const int k = r.Int(link[0], where, 0, num_nodes, "a node");
      if (q > 0 && k <= graph.vertex_node.back()) r.Fail(where, "ascending nodes", &links);
      const double w = r.Double(link[1], where);
      if (!(w > 0.0)) r.Fail(where, "positive weights", &link);
      graph.vertex_node.push_back(k);
      graph.vertex_weight.push_back(w);
      sum += w;
    }
    if (std::abs(sum - 1.0) > 1e-9) r.Fail(where, "weights summing to 1", &links);
    graph.vertex_begin.push_back(static_cast<int>(graph.vertex_node.size()));
  }

  if (json.contains("landmark_nodes")) {
    const Json& landmarks = r.Array(json["landmark_nodes"], "landmark_nodes");
    for (size_t m = 0; m < landmarks.size(); ++m)
      graph.landmark_node.push_back(
          r.Int(landmarks[m], "landmark_nodes[" + std::to_string(m) + "]", 0, num_nodes, "a node"));
  }
  graph.Validate(name);
  return graph;
} catch (const nlohmann::json::exception& e) {
  ThrowJsonValueError(name, e);
}

EmbeddedGraph ReadEmbeddedGraph(const std::string& path, int expected_template_vertices) {
  return ParseEmbeddedGraph(path, ReadFileToString(path), expected_template_vertices);
}

EmbeddedGraph ReadEmbeddedGraphFor(const std::string& path, const Character& character) {
  EmbeddedGraph graph = ReadEmbeddedGraph(path, character.mesh.NumVertices());
  const GraphJsonReader r(path);
  const double tolerance = 1e-6 * std::max(1.0, character.mesh.Bounds().sizes().maxCoeff());
  for (int k = 0; k < graph.NumNodes(); ++k) {
    const Eigen::Vector3d& expected = character.mesh.vertices[graph.node_vertex[k]];
    if ((graph.node_position[k] - expected).norm() > tolerance) {
      const Json found = {graph.node_position[k].x(), graph.node_position[k].y(),
                          graph.node_position[k].z()};
      r.Fail("nodes[" + std::to_string(k) + "].position",
             "the position of template vertex " + std::to_string(graph.node_vertex[k]) + " (" +
                 Number(expected.x()) + ", " + Number(expected.y()) + ", " + Number(expected.z()) +
                 ") of " + character.source_path,
             &found);
    }
  }
  const int landmarks = character.landmarks.Size();
  if (graph.landmark_node.empty() && landmarks > 0) {
    AttachLandmarks(LandmarkRestPositions(character), &graph);
  } else if (!graph.landmark_node.empty() &&
             static_cast<int>(graph.landmark_node.size()) != landmarks) {
    r.Fail("landmark_nodes", std::to_string(landmarks) +
                                 " entries (the character's landmarks), found " +
                                 std::to_string(graph.landmark_node.size()));
  }
  return graph;
}

}  // namespace deepcap
