#include "model/embedded_graph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.h"
#include "model/kinematics.h"
#include "model/landmarks.h"
#include "model/mesh_topology.h"

namespace deepcap {
namespace {

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw Error(source + ": " + what);
}

std::vector<Eigen::Vector2i> SortedUniqueEdges(std::vector<Eigen::Vector2i> edges) {
  for (Eigen::Vector2i& e : edges)
    if (e[0] > e[1]) std::swap(e[0], e[1]);
  const auto less = [](const Eigen::Vector2i& a, const Eigen::Vector2i& b) {
    return a[0] != b[0] ? a[0] < b[0] : a[1] < b[1];
  };
  std::sort(edges.begin(), edges.end(), less);
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  edges.erase(std::remove_if(edges.begin(), edges.end(),
                             [](const Eigen::Vector2i& e) { return e[0] == e[1]; }),
              edges.end());
  return edges;
}

void CheckInputs(const Mesh& template_mesh, const std::vector<double>& vertex_rigidity) {
  template_mesh.Validate("embedded graph template");
  if (!vertex_rigidity.empty() &&
      static_cast<int>(vertex_rigidity.size()) != template_mesh.NumVertices())
    throw Error("embedded graph: expected " + std::to_string(template_mesh.NumVertices()) +
                " vertex rigidities (one per template vertex), found " +
                std::to_string(vertex_rigidity.size()));
}

// Everything after the nodes and their neighbours are chosen (DESIGN.md 4.2): hop radii,
// Gaussian vertex weights, the nearest-node fallback, normalisation, rigidities, landmarks.
EmbeddedGraph CompleteGraph(const Mesh& mesh, const VertexAdjacency& adjacency,
                            std::vector<int> node_vertex, std::vector<Eigen::Vector2i> edges,
                            const std::vector<double>& vertex_rigidity,
                            const std::vector<Eigen::Vector3d>& landmarks_at_rest) {
  const int n = mesh.NumVertices();
  const int num_nodes = static_cast<int>(node_vertex.size());
  EmbeddedGraph graph;
  graph.num_template_vertices = n;
  graph.node_vertex = std::move(node_vertex);
  graph.node_position.reserve(num_nodes);
  for (int v : graph.node_vertex) graph.node_position.push_back(mesh.vertices[v]);
  graph.edges = SortedUniqueEdges(std::move(edges));
  graph.RebuildAdjacency();

  // Node -> vertex links in node order, so that a stable sort by vertex keeps nodes ascending.
  std::vector<int> link_vertex, link_node;
  std::vector<double> link_weight;
  graph.node_radius.resize(num_nodes);
  HopSearch search(adjacency);
  std::vector<int> target_of(n, -1);  // == k where vertex is a neighbour node's vertex of node k
  for (int k = 0; k < num_nodes; ++k) {
    const int source = graph.node_vertex[k];
    int remaining = 0;
    for (int a = graph.neighbor_begin[k]; a < graph.neighbor_begin[k + 1]; ++a) {
      const int v = graph.node_vertex[graph.neighbor_node[a]];
      if (target_of[v] != k && v != source) {
        target_of[v] = k;
        ++remaining;
      }
    }
    // Radius = floor(max hops to the neighbours' vertices / 2), at least 3; expand until every
    // neighbour is found and the radius is covered.
    int max_hops = 0;
    size_t checked = 0;
    search.Run(source, [&](int depth) {
      const std::vector<int>& visited = search.Visited();
      for (; checked < visited.size(); ++checked) {
        const int v = visited[checked];
        if (target_of[v] == k) {
          --remaining;
          max_hops = std::max(max_hops, search.Hops(v));
        }
      }
      return remaining > 0 || depth < std::max(3, max_hops / 2);
    });
    const int radius = std::max(3, max_hops / 2);
    graph.node_radius[k] = radius;
    for (int v : search.Visited()) {
      const int hops = search.Hops(v);
      if (hops > radius) continue;
      const double d = static_cast<double>(hops) / radius;
      link_vertex.push_back(v);
      link_node.push_back(k);
      link_weight.push_back(std::exp(-0.5 * d * d));
    }
  }

  // Vertices no node reaches take their nearest node by hops (else by distance) with weight 1.
  std::vector<int> count(n, 0);
  for (int v : link_vertex) ++count[v];
  graph.unconnected_vertices = static_cast<int>(std::count(count.begin(), count.end(), 0));
  if (graph.unconnected_vertices > 0) {
    std::vector<int> hops, nearest;
    NearestSourceByHops(adjacency, graph.node_vertex, &hops, &nearest);
    for (int v = 0; v < n; ++v) {
      if (count[v] > 0) continue;
      int node = nearest[v];
      if (node < 0) {
        double best = std::numeric_limits<double>::infinity();
        for (int k = 0; k < num_nodes; ++k) {
          const double d2 = (graph.node_position[k] - mesh.vertices[v]).squaredNorm();
          if (d2 < best) best = d2, node = k;
        }
      }
      link_vertex.push_back(v);
      link_node.push_back(node);
      link_weight.push_back(1.0);
      count[v] = 1;
    }
  }

  // Links by vertex (counting sort, stable), then normalise each vertex's weights.
  graph.vertex_begin.assign(n + 1, 0);
  for (int v = 0; v < n; ++v) graph.vertex_begin[v + 1] = graph.vertex_begin[v] + count[v];
  graph.vertex_node.resize(link_vertex.size());
  graph.vertex_weight.resize(link_vertex.size());
  std::vector<int> fill(graph.vertex_begin.begin(), graph.vertex_begin.end() - 1);
  // Fallback links come last but are the only link of their vertex, so nodes stay ascending.
  for (size_t q = 0; q < link_vertex.size(); ++q) {
    const int slot = fill[link_vertex[q]]++;
    graph.vertex_node[slot] = link_node[q];
    graph.vertex_weight[slot] = link_weight[q];
  }
  for (int v = 0; v < n; ++v) {
    double sum = 0.0;
    for (int q = graph.vertex_begin[v]; q < graph.vertex_begin[v + 1]; ++q)
      sum += graph.vertex_weight[q];
    for (int q = graph.vertex_begin[v]; q < graph.vertex_begin[v + 1]; ++q)
      graph.vertex_weight[q] /= sum;
  }

  // s_k = mean rigidity of the vertices connected to node k; u_kl = (s_k + s_l) / 2.
  std::vector<double> rigidity_sum(num_nodes, 0.0);
  std::vector<int> connected(num_nodes, 0);
  for (int v = 0; v < n; ++v) {
    const double s = vertex_rigidity.empty() ? 1.0 : vertex_rigidity[v];
    for (int q = graph.vertex_begin[v]; q < graph.vertex_begin[v + 1]; ++q) {
      rigidity_sum[graph.vertex_node[q]] += s;
      ++connected[graph.vertex_node[q]];
    }
  }
  graph.node_rigidity.resize(num_nodes);
  for (int k = 0; k < num_nodes; ++k)
    graph.node_rigidity[k] = connected[k] > 0 ? rigidity_sum[k] / connected[k] : 1.0;
  graph.edge_weight.resize(graph.edges.size());
  for (size_t e = 0; e < graph.edges.size(); ++e)
    graph.edge_weight[e] =
        0.5 * (graph.node_rigidity[graph.edges[e][0]] + graph.node_rigidity[graph.edges[e][1]]);

  AttachLandmarks(landmarks_at_rest, &graph);
  return graph;
}

}  // namespace

EmbeddedGraphStats EmbeddedGraph::Stats() const {
  EmbeddedGraphStats stats;
  stats.nodes = NumNodes();
  stats.edges = NumEdges();
  stats.unconnected_vertices = unconnected_vertices;
  if (num_template_vertices == 0) return stats;
  stats.min_nodes_per_vertex = std::numeric_limits<int>::max();
  for (int i = 0; i < num_template_vertices; ++i) {
    stats.min_nodes_per_vertex = std::min(stats.min_nodes_per_vertex, NumVertexNodes(i));
    stats.max_nodes_per_vertex = std::max(stats.max_nodes_per_vertex, NumVertexNodes(i));
  }
  stats.mean_nodes_per_vertex = static_cast<double>(vertex_node.size()) / num_template_vertices;
  return stats;
}

void EmbeddedGraph::RebuildAdjacency() {
  const int num_nodes = NumNodes();
  neighbor_begin.assign(num_nodes + 1, 0);
  for (const Eigen::Vector2i& e : edges) {
    ++neighbor_begin[e[0] + 1];
    ++neighbor_begin[e[1] + 1];
  }
  for (int k = 0; k < num_nodes; ++k) neighbor_begin[k + 1] += neighbor_begin[k];
  neighbor_node.resize(2 * edges.size());
  neighbor_edge.resize(2 * edges.size());
  std::vector<int> fill(neighbor_begin.begin(), neighbor_begin.end() - 1);
  // Edges are sorted by (k, l): node k sees its lower neighbours from earlier edges (as second
  // entries) before its higher ones, so each list comes out ascending.
  for (int e = 0; e < NumEdges(); ++e) {
    const int k = edges[e][0], l = edges[e][1];
    neighbor_node[fill[k]] = l;
    neighbor_edge[fill[k]++] = e;
    neighbor_node[fill[l]] = k;
    neighbor_edge[fill[l]++] = e;
  }
}

void EmbeddedGraph::Validate(const std::string& source) const {
  const int num_nodes = NumNodes();
  const int n = num_template_vertices;
  if (node_position.size() != node_vertex.size() || node_radius.size() != node_vertex.size() ||
      node_rigidity.size() != node_vertex.size())
    Fail(source, "expected one position, radius and rigidity per node");
  for (int k = 0; k < num_nodes; ++k) {
    if (node_vertex[k] < 0 || node_vertex[k] >= n)
      Fail(source, "node " + std::to_string(k) + ": expected a template vertex in [0, " +
                       std::to_string(n) + "), found " + std::to_string(node_vertex[k]));
    if (node_radius[k] < 1) Fail(source, "node " + std::to_string(k) + ": expected a radius >= 1");
    if (!std::isfinite(node_rigidity[k]) || !node_position[k].allFinite())
      Fail(source, "node " + std::to_string(k) + ": expected finite position and rigidity");
  }
  if (edge_weight.size() != edges.size()) Fail(source, "expected one weight per edge");
  for (int e = 0; e < NumEdges(); ++e) {
    if (edges[e][0] < 0 || edges[e][0] >= edges[e][1] || edges[e][1] >= num_nodes)
      Fail(source, "edge " + std::to_string(e) + ": expected nodes 0 <= k < l < " +
                       std::to_string(num_nodes));
    if (e > 0 && (edges[e - 1][0] > edges[e][0] ||
                  (edges[e - 1][0] == edges[e][0] && edges[e - 1][1] >= edges[e][1])))
      Fail(source, "edge " + std::to_string(e) + ": expected edges sorted and unique");
  }
  if (static_cast<int>(neighbor_begin.size()) != num_nodes + 1 ||
      neighbor_node.size() != 2 * edges.size() || neighbor_edge.size() != 2 * edges.size())
    Fail(source, "expected the node adjacency to match the edges (call RebuildAdjacency)");
  if (static_cast<int>(vertex_begin.size()) != n + 1 || vertex_begin[0] != 0 ||
      vertex_begin[n] != static_cast<int>(vertex_node.size()) ||
      vertex_weight.size() != vertex_node.size())
    Fail(source, "expected vertex links for " + std::to_string(n) + " template vertices");
  for (int i = 0; i < n; ++i) {
    if (vertex_begin[i + 1] <= vertex_begin[i])
      Fail(source, "vertex " + std::to_string(i) + ": expected at least one node");
    double sum = 0.0;
    for (int q = vertex_begin[i]; q < vertex_begin[i + 1]; ++q) {
      if (vertex_node[q] < 0 || vertex_node[q] >= num_nodes ||
          (q > vertex_begin[i] && vertex_node[q] <= vertex_node[q - 1]))
        Fail(source, "vertex " + std::to_string(i) + ": expected ascending nodes in [0, " +
                         std::to_string(num_nodes) + ")");
      if (!(vertex_weight[q] > 0.0) || !std::isfinite(vertex_weight[q]))
        Fail(source, "vertex " + std::to_string(i) + ": expected positive weights");
      sum += vertex_weight[q];
    }
    if (std::abs(sum - 1.0) > 1e-9)
      Fail(source, "vertex " + std::to_string(i) + ": expected weights summing to 1");
  }
  for (size_t m = 0; m < landmark_node.size(); ++m)
    if (landmark_node[m] < 0 || landmark_node[m] >= num_nodes)
      Fail(source, "landmark " + std::to_string(m) + ": expected a node in [0, " +
                       std::to_string(num_nodes) + ")");
}

EmbeddedGraph BuildEmbeddedGraphFromGraphMesh(
    const Mesh& template_mesh, const Mesh& graph_mesh, const std::vector<double>& vertex_rigidity,
    const std::vector<Eigen::Vector3d>& landmarks_at_rest) {
  CheckInputs(template_mesh, vertex_rigidity);
  graph_mesh.Validate("embedded graph mesh");
  // Far beyond any capture volume (the readers' kMaxMeshCoordinate): such a vertex is corrupt
  // input, and its squared distances overflow to inf, so no template vertex would be closest.
  constexpr double kMaxGraphCoordinate = 1e7;
  for (int k = 0; k < graph_mesh.NumVertices(); ++k) {
    const Eigen::Vector3d& p = graph_mesh.vertices[k];
    if (!p.allFinite() ||
        !(p.cwiseAbs().maxCoeff() <= kMaxGraphCoordinate))  // maxCoeff may skip nan
      throw Error(
          "embedded graph mesh: expected vertex coordinates finite and within +-1e7 mm, "
          "found vertex " +
          std::to_string(k) + " at (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
          ", " + std::to_string(p.z()) + ")");
  }
  const VertexAdjacency adjacency = ComputeVertexAdjacency(template_mesh);
  int usable = 0;
  for (int v = 0; v < template_mesh.NumVertices(); ++v) usable += adjacency.Degree(v) > 0;
  if (graph_mesh.NumVertices() > usable)
    throw Error("embedded graph: expected at most " + std::to_string(usable) +
                " graph mesh vertices (the template's vertices in faces), found " +
                std::to_string(graph_mesh.NumVertices()));

  // Graph vertices in order, each on the closest template vertex not taken yet.
  const PointGrid grid(template_mesh.vertices);
  std::vector<char> used(template_mesh.NumVertices(), 0);
  std::vector<int> node_vertex(graph_mesh.NumVertices());
  for (int k = 0; k < graph_mesh.NumVertices(); ++k) {
    const int v = grid.Closest(graph_mesh.vertices[k],
                               [&](int i) { return !used[i] && adjacency.Degree(i) > 0; });
    // -1 when every distance is inf or nan (a huge template): never an index.
    if (v < 0)
      throw Error("embedded graph mesh: expected a template vertex closest to graph vertex " +
                  std::to_string(k) + ", found none (non-finite distances)");
    used[v] = 1;
    node_vertex[k] = v;
  }
  std::vector<Eigen::Vector2i> edges;
  for (const Eigen::Vector3i& f : graph_mesh.faces)
    for (int c = 0; c < 3; ++c) edges.emplace_back(f[c], f[(c + 1) % 3]);
  return CompleteGraph(template_mesh, adjacency, std::move(node_vertex), std::move(edges),
                       vertex_rigidity, landmarks_at_rest);
}

EmbeddedGraph BuildEmbeddedGraphFromTemplate(
    const Mesh& template_mesh, int num_nodes, const std::vector<double>& vertex_rigidity,
    uint32_t seed, const std::vector<Eigen::Vector3d>& landmarks_at_rest) {
  CheckInputs(template_mesh, vertex_rigidity);
  if (num_nodes < 1)
    throw Error("embedded graph: expected at least one node, found " + std::to_string(num_nodes));
  const int n = template_mesh.NumVertices();
  const VertexAdjacency adjacency = ComputeVertexAdjacency(template_mesh);
  std::vector<int> usable;  // vertices in faces; isolated ones only get the fallback
  for (int v = 0; v < n; ++v)
    if (adjacency.Degree(v) > 0) usable.push_back(v);
  if (usable.empty()) throw Error("embedded graph: expected a template with faces");

  // Farthest-point sampling; unreached vertices are infinitely far, so every component is
  // seeded (at its lowest vertex) before any component gets a second node.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> distance(n, kInf);
  std::vector<int> label(n, -1);
  std::vector<int> node_vertex;
  std::mt19937 rng(seed);
  int next = usable[std::uniform_int_distribution<int>(0, usable.size() - 1)(rng)];
  while (true) {
    LowerGeodesicDistances(template_mesh, adjacency, next, static_cast<int>(node_vertex.size()),
                           &distance, &label);
    node_vertex.push_back(next);
    next = -1;
    double farthest = 0.0;
    for (int v : usable)
      if (distance[v] > farthest) farthest = distance[v], next = v;
    if (next < 0) break;  // every vertex is a node
    if (farthest != kInf && static_cast<int>(node_vertex.size()) >= num_nodes) break;
  }

  // Neighbours: nodes whose geodesic Voronoi cells share a mesh edge.
  std::vector<Eigen::Vector2i> edges;
  for (int v = 0; v < n; ++v)
    for (int e = adjacency.begin[v]; e < adjacency.begin[v + 1]; ++e) {
      const int w = adjacency.neighbor[e];
      if (v < w && label[v] != label[w]) edges.emplace_back(label[v], label[w]);
    }
  return CompleteGraph(template_mesh, adjacency, std::move(node_vertex), std::move(edges),
                       vertex_rigidity, landmarks_at_rest);
}

void AttachLandmarks(const std::vector<Eigen::Vector3d>& landmarks_at_rest, EmbeddedGraph* graph) {
  graph->landmark_node.assign(landmarks_at_rest.size(), -1);
  for (size_t m = 0; m < landmarks_at_rest.size(); ++m) {
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < graph->NumNodes(); ++k) {
      const double d2 = (graph->node_position[k] - landmarks_at_rest[m]).squaredNorm();
      if (d2 < best) best = d2, graph->landmark_node[m] = k;
    }
  }
}

std::vector<Eigen::Vector3d> LandmarkRestPositions(const Character& character) {
  Eigen::VectorXd dofs = character.rest_dofs;
  if (dofs.size() != character.skeleton.NumDofs())
    dofs = Eigen::VectorXd::Zero(character.skeleton.NumDofs());
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(character.skeleton, dofs.data(), &world_from_joint);
  std::vector<Vector3<double>> positions;
  LandmarkPositions(character.skeleton, character.landmarks, world_from_joint, &positions);
  return {positions.begin(), positions.end()};
}

}  // namespace deepcap
