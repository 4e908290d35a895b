// The embedded deformation graph (Sumner et al. 2007) of a character: K nodes on template
// vertices, their neighbours (ARAP edges with weights u_kl), and per template vertex the nodes
// that move it with normalised weights. Built as the original does from a decimated graph mesh
// (DESIGN.md 4.2), or from the template alone by geodesic farthest-point sampling.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "model/character.h"
#include "model/mesh.h"

namespace deepcap {

struct EmbeddedGraphStats {
  int nodes = 0;
  int edges = 0;
  int min_nodes_per_vertex = 0;
  int max_nodes_per_vertex = 0;
  double mean_nodes_per_vertex = 0.0;
  int unconnected_vertices = 0;  // reached by no node before the nearest-node fallback
};

struct EmbeddedGraph {
  int num_template_vertices = 0;

  // Per node k.
  std::vector<int> node_vertex;                // template vertex the node sits on
  std::vector<Eigen::Vector3d> node_position;  // G_k: that vertex's rest position, mm
  std::vector<int> node_radius;                // r_k, in hops over template edges
  std::vector<double> node_rigidity;           // s_k: mean rigidity of its connected vertices

  // Node neighbours: each pair once with k < l, sorted; ARAP weight u_kl = (s_k + s_l) / 2.
  std::vector<Eigen::Vector2i> edges;
  std::vector<double> edge_weight;
  // Both directions: the neighbours of node k are neighbor_node[neighbor_begin[k] ..
  // neighbor_begin[k + 1]) (ascending), reached through edge neighbor_edge[...]. Rebuilt from
  // `edges` by RebuildAdjacency().
  std::vector<int> neighbor_begin;
  std::vector<int> neighbor_node;
  std::vector<int> neighbor_edge;

  // Per template vertex i: nodes vertex_node[vertex_begin[i] .. vertex_begin[i + 1]) (ascending)
  // with weights vertex_weight[...] summing to 1.
  std::vector<int> vertex_begin;
  std::vector<int> vertex_node;
  std::vector<double> vertex_weight;

  // Per landmark the node it is attached to with weight 1 (closest node to its rest position).
  std::vector<int> landmark_node;

  int unconnected_vertices = 0;  // from the build, before the fallback; 0 when read from a file

  int NumNodes() const { return static_cast<int>(node_vertex.size()); }
  int NumEdges() const { return static_cast<int>(edges.size()); }
  int NumVertexNodes(int i) const { return vertex_begin[i + 1] - vertex_begin[i]; }

  EmbeddedGraphStats Stats() const;
  void RebuildAdjacency();
  // Throws Error (prefixed by `source`) unless sizes, indices and weights are consistent.
  void Validate(const std::string& source) const;
};

// From a decimated graph mesh exactly as the original (DESIGN.md 4.2). `vertex_rigidity` may be
// empty (all 1). `landmarks_at_rest` (mm) may be empty.
EmbeddedGraph BuildEmbeddedGraphFromGraphMesh(
    const Mesh& template_mesh, const Mesh& graph_mesh,
    const std::vector<double>& vertex_rigidity = {},
    const std::vector<Eigen::Vector3d>& landmarks_at_rest = {});

// About `num_nodes` nodes spread evenly over the surface by farthest-point sampling with
// Dijkstra distances over edge lengths, every connected component getting at least one node
// (so there are max(num_nodes, components) nodes); `seed` picks the first node. Node regions are
// the geodesic Voronoi cells; nodes whose cells share a mesh edge are neighbours. Radii,
// weights and the fallback as in the graph-mesh build.
EmbeddedGraph BuildEmbeddedGraphFromTemplate(
    const Mesh& template_mesh, int num_nodes = 500, const std::vector<double>& vertex_rigidity = {},
    uint32_t seed = 0, const std::vector<Eigen::Vector3d>& landmarks_at_rest = {});

// Sets graph->landmark_node: per landmark the node whose position is closest (ties: lowest).
void AttachLandmarks(const std::vector<Eigen::Vector3d>& landmarks_at_rest, EmbeddedGraph* graph);

// The character's landmark positions at its rest pose (mm), for AttachLandmarks.
std::vector<Eigen::Vector3d> LandmarkRestPositions(const Character& character);

}  // namespace deepcap
