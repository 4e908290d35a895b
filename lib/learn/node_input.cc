#include "learn/node_input.h"

#include "core/error.h"
#include "core/rotation.h"

namespace deepcap {

Eigen::Matrix3d BestRotation(const std::vector<Eigen::Vector3d>& from,
                             const std::vector<Eigen::Vector3d>& to) {
  if (from.empty()) return Eigen::Matrix3d::Identity();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < from.size(); ++i) covariance += to[i] * from[i].transpose();
  return NearestRotation(covariance);
}

void ComputeNodeInputs(const EmbeddedGraph& graph,
                       const std::vector<Eigen::Vector3d>& vertices_in_world, const Camera& camera,
                       const cv::Matx23d& crop_from_image, int size, float* out) {
  if (static_cast<int>(vertices_in_world.size()) != graph.num_template_vertices)
    throw Error("ComputeNodeInputs: expected one position per template vertex");
  const int nodes = graph.NumNodes();
  const cv::Matx23d& a = crop_from_image;
  const Eigen::Matrix3d& cam_from_world = camera.cam_from_world.rotation;
  std::vector<Eigen::Vector3d> rest_offsets, posed_offsets;
  double mean_depth = 0;
  for (int k = 0; k < nodes; ++k)
    mean_depth += camera.Depth(vertices_in_world[graph.node_vertex[k]]);
  mean_depth /= nodes;
  for (int k = 0; k < nodes; ++k) {
    float* o = out + k * kNodeInputValues;
    const Eigen::Vector3d& posed = vertices_in_world[graph.node_vertex[k]];
    const Eigen::Vector2d pixel = camera.Project(posed);
    const double x = a(0, 0) * pixel.x() + a(0, 1) * pixel.y() + a(0, 2);
    const double y = a(1, 0) * pixel.x() + a(1, 1) * pixel.y() + a(1, 2);
    o[0] = static_cast<float>((2 * x + 1) / size - 1);
    o[1] = static_cast<float>((2 * y + 1) / size - 1);
    // The neighbours, and theirs too when one alone leaves the rotation about it undetermined.
    rest_offsets.clear();
    posed_offsets.clear();
    auto add_neighbours = [&](int of) {
      for (int n = graph.neighbor_begin[of]; n < graph.neighbor_begin[of + 1]; ++n) {
        const int l = graph.neighbor_node[n];
        if (l == k) continue;
        rest_offsets.push_back(graph.node_position[l] - graph.node_position[k]);
        posed_offsets.push_back(vertices_in_world[graph.node_vertex[l]] - posed);
      }
    };
    add_neighbours(k);
    if (rest_offsets.size() < 2)
      for (int n = graph.neighbor_begin[k]; n < graph.neighbor_begin[k + 1]; ++n)
        add_neighbours(graph.neighbor_node[n]);
    const Eigen::Matrix3d camera_from_rest =
        cam_from_world * BestRotation(rest_offsets, posed_offsets);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) o[2 + 3 * r + c] = static_cast<float>(camera_from_rest(r, c));
    o[11] = static_cast<float>((camera.Depth(posed) - mean_depth) / 1000.0);
  }
}

}  // namespace deepcap
