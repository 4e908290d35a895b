// Embedded deformation graph files (JSON), so a graph is built once per character and reused.
//
// {
//  "format": "deepcap embedded graph v1",
//  "template_vertices": N,          // vertex count of the character's template
//  "unconnected_vertices": U,       // optional: vertices that needed the fallback at build time
//  "nodes": [                       // K nodes, in node order
//   {"vertex": i, "position": [x, y, z], "radius": r, "rigidity": s},
//   ...],                           // i: template vertex; position mm (= that vertex at rest);
//                                   // r: radius in hops (integer >= 1); s: mean vertex rigidity
//  "edges": [[k, l, u], ...],       // node neighbours, k < l, sorted, unique; u: ARAP weight
//  "vertex_nodes": [                // N entries, one per template vertex, in vertex order:
//   [[k, w], ...],                  // its nodes (ascending) and weights (> 0, summing to 1)
//   ...],
//  "landmark_nodes": [k, ...]       // optional: per landmark its node (weight 1)
// }
//
// Numbers are written with 17 significant digits, so reading back gives the same doubles. The
// writer puts one node, edge or vertex per line. Readers throw Error naming the file, the entry
// ("nodes[3].vertex") and what was expected.
#pragma once

#include <string>

#include "model/character.h"
#include "model/embedded_graph.h"

namespace deepcap {

void WriteEmbeddedGraph(const std::string& path, const EmbeddedGraph& graph);

// `expected_template_vertices` < 0 accepts any count.
EmbeddedGraph ReadEmbeddedGraph(const std::string& path, int expected_template_vertices = -1);
EmbeddedGraph ParseEmbeddedGraph(const std::string& name, const std::string& contents,
                                 int expected_template_vertices = -1);

// Reads a graph for `character`: the template vertex count must match, every node position must
// be its template vertex's (within 1e-6 mm per mm of template size), and the landmark count must
// match the character's; a file without landmark nodes gets them attached from the character's
// rest pose.
EmbeddedGraph ReadEmbeddedGraphFor(const std::string& path, const Character& character);

}  // namespace deepcap
