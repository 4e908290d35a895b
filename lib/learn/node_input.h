// A node-head DefNet's per-node input (`train --net=defnet --node_head`, learn/defnet.h): for
// each embedded-graph node of the undeformed template at the pose DefNet's output will deform,
// where it lies in the crop and how its neighbourhood is turned from the rest frame into the
// camera's. The network samples its feature maps there, so each node's A and T come from the
// image around it rather than from one globally pooled vector, and it writes T in the camera's
// frame, turned back into the rest frame by that rotation. This header keeps torch out.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "model/camera.h"
#include "model/embedded_graph.h"

namespace deepcap {

// Per node, in this order:
//  [0, 2)  its projection into the crop, normalised as grid_sample (align_corners false) reads
//          it: (2 p + 1) / size - 1 for crop pixel p (pixel centres at integers), so the crop's
//          area is [-1, 1];
//  [2, 11) camera_from_rest, row-major: the camera's rotation times the rotation that best maps
//          the node's rest offsets to its graph neighbours onto their posed ones (Kabsch);
//  11      its depth in the camera minus the mean depth of all nodes, in metres.
constexpr int kNodeInputValues = 12;

// Writes graph.NumNodes() * kNodeInputValues floats to `out` for the template's vertices
// `vertices_in_world` (posed, undeformed, world mm) seen by `camera` (distortion included) and
// mapped into a size x size crop by `crop_from_image` (image pixels to crop pixels).
void ComputeNodeInputs(const EmbeddedGraph& graph,
                       const std::vector<Eigen::Vector3d>& vertices_in_world, const Camera& camera,
                       const cv::Matx23d& crop_from_image, int size, float* out);

// The rotation R minimising sum_i |R from[i] - to[i]|^2 (a proper rotation; the identity for
// fewer than one pair).
Eigen::Matrix3d BestRotation(const std::vector<Eigen::Vector3d>& from,
                             const std::vector<Eigen::Vector3d>& to);

}  // namespace deepcap
