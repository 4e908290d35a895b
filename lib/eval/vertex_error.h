// Per-vertex surface error against the true meshes: for each vertex v of each frame f the
// Euclidean distance || predicted_f[v] - truth_f[v] || in world mm, with no alignment of any kind
// (a global offset counts in full, unlike AMVIoU, which moves the surface to the true root, or
// MPJPE-PA's Procrustes). Prediction and truth must share the vertex order (the character's).
//
// Summaries pool all vertices of all frames. Percentiles are nearest-rank: of N values sorted
// e_1 <= ... <= e_N, the p-th percentile is e_k with k = ceil(p / 100 * N); the median is the
// 50th (the lower middle value for even N), the maximum the 100th. No interpolation.
//
// Hand vertices (HandVertices): a joint is a wrist when its name, lower-cased, contains "hand" or
// "wrist" (Skeletool's LeftHand_rx, Mixamo's mixamorig:LeftHand, SMPL's L_Wrist, Blender's
// hand.L); the hand joints are the wrists and every joint below one in the skeleton. A vertex is
// a hand vertex when its dominant skin influence (the largest weight; the first listed on a tie)
// is bound to a hand joint. On the DDC character that is the LeftHand/RightHand chains (wrist
// rotations, hand scale, fingers): the forearm and its roll stay out. A skeleton without such a
// name has no hand vertices, and the hand figures are NaN (null in JSON).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "model/character.h"

namespace deepcap {

struct VertexErrorSummary {
  int frames = 0;    // frames pooled
  int vertices = 0;  // vertices per frame
  double mean_mm = 0, median_mm = 0, p95_mm = 0, max_mm = 0;
  int hand_vertices = 0;  // per frame; 0: NaN hand figures
  double hand_mean_mm = 0, hand_median_mm = 0, hand_p95_mm = 0, hand_max_mm = 0;
};

// `predicted[f]` and `truth[f]` are frame f's vertices (world mm, the same count and order);
// `hand_vertices` indexes them (e.g. HandVertices(character); duplicates count once). Throws Error
// for no frames, unequal frame or vertex counts, a hand index out of range, a non-finite vertex
// or a distance that overflows.
VertexErrorSummary SummariseVertexErrors(const std::vector<std::vector<Eigen::Vector3d>>& predicted,
                                         const std::vector<std::vector<Eigen::Vector3d>>& truth,
                                         const std::vector<int>& hand_vertices);

// The character's hand vertices by the rule above, ascending; empty without a hand joint.
std::vector<int> HandVertices(const Character& character);

// The nearest-rank percentile (0 < percent <= 100) of `values`, which it reorders; NaN if empty.
double NearestRankPercentile(std::vector<double>* values, double percent);

}  // namespace deepcap
