#include "solve/mvbl_init.h"

#include <Eigen/Dense>
#include <cmath>

#include "core/error.h"
#include "core/rotation.h"
#include "io/prediction_io.h"
#include "layers/deformation_layer.h"
#include "model/kinematics.h"

namespace deepcap {
namespace {

// The joints from the root up to the first branching joint (RootChainDofs' chain) and that last
// joint, whose transform every other joint inherits. False for a skeleton with several roots.
bool RootChainEnd(const Skeleton& skeleton, int* end) {
  std::vector<int> children(skeleton.NumJoints(), 0);
  int roots = 0;
  for (const Joint& joint : skeleton.joints) {
    if (joint.parent >= 0) ++children[joint.parent];
    roots += joint.parent < 0;
  }
  if (roots != 1) return false;
  std::vector<bool> chain(skeleton.NumJoints(), false);
  *end = -1;
  for (int j = 0; j < skeleton.NumJoints(); ++j) {
    const int parent = skeleton.joints[j].parent;
    chain[j] = parent < 0 || (chain[parent] && children[parent] == 1);
    if (chain[j]) *end = j;
  }
  return *end >= 0;
}

}  // namespace

bool FoldWorldFromModelIntoDofs(const Skeleton& skeleton, const RigidTransformd& world_from_model,
                                Eigen::VectorXd* dofs, Eigen::Vector3d* translation) {
  int end = -1;
  if (!RootChainEnd(skeleton, &end)) return false;
  // The chain's revolute DOFs and, per DOF, its angle per unit (for the restarts' offsets).
  std::vector<int> rotation_dofs;
  std::vector<double> angle_per_unit;
  for (int d : RootChainDofs(skeleton)) {
    for (const DofJoint& dj : skeleton.dofs[d].joints) {
      if (dj.weight == 0.0 || skeleton.joints[dj.joint].type != JointType::kRevolute) continue;
      rotation_dofs.push_back(d);
      angle_per_unit.push_back(dj.weight);
      break;
    }
  }
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(skeleton, dofs->data(), &world_from_joint);
  const RigidTransformd target = world_from_model * world_from_joint[end];
  const int n = static_cast<int>(rotation_dofs.size());
  Eigen::VectorXd trial = *dofs;
  // The rotation error of the chain's end, as an axis-angle vector (rad).
  const auto error = [&](const Eigen::VectorXd& g) {
    for (int i = 0; i < n; ++i) trial[rotation_dofs[i]] = g[i];
    ComputeWorldFromJoint(skeleton, trial.data(), &world_from_joint);
    return Eigen::Vector3d(
        RotationMatrixToAxisAngle(world_from_joint[end].rotation * target.rotation.transpose()));
  };
  Eigen::VectorXd start(n);
  for (int i = 0; i < n; ++i) start[i] = (*dofs)[rotation_dofs[i]];
  // Levenberg-Marquardt on the 3 rotation residuals from the DOFs' values, then, should that end
  // in a local minimum (gimbal, a half turn), from quarter-turn offsets of every DOF.
  const auto solve = [&](Eigen::VectorXd g) {
    Eigen::Vector3d r = error(g);
    double lambda = 1e-6;
    for (int iteration = 0; iteration < 100 && r.norm() > 1e-12; ++iteration) {
      Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian(3, n);
      for (int i = 0; i < n; ++i) {
        const double h = 1e-7;
        Eigen::VectorXd plus = g, minus = g;
        plus[i] += h, minus[i] -= h;
        jacobian.col(i) = (error(plus) - error(minus)) / (2 * h);
      }
      Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
      normal.diagonal().array() += lambda * (1.0 + normal.diagonal().array());
      const Eigen::VectorXd step = normal.ldlt().solve(-jacobian.transpose() * r);
      const Eigen::Vector3d moved = error(g + step);
      if (moved.norm() < r.norm()) {
        g += step, r = moved, lambda = std::max(lambda / 10, 1e-12);
      } else {
        lambda *= 10;
        if (lambda > 1e8) break;
      }
    }
    return std::make_pair(r.norm(), g);
  };
  auto [residual, best] = solve(start);
  const int combinations = n > 0 && n <= 4 ? 1 << (2 * n) : 1;
  for (int c = 1; c < combinations && residual > 1e-9; ++c) {
    Eigen::VectorXd offset = start;
    for (int i = 0, code = c; i < n; ++i, code >>= 2)
      offset[i] += (code & 3) * (M_PI / 2) / angle_per_unit[i];
    const auto [r, g] = solve(offset);
    if (r < residual) residual = r, best = g;
  }
  if (!(residual <= 1e-9)) return false;
  for (int i = 0; i < n; ++i) (*dofs)[rotation_dofs[i]] = best[i];
  ComputeWorldFromJoint(skeleton, dofs->data(), &world_from_joint);
  // The chain's end where the prediction puts it: FK(dofs')_end + t' = world_from_model(FK_end).
  *translation = target.translation - world_from_joint[end].translation;
  return true;
}

void FitNodeDeformation(const Character& character, const EmbeddedGraph& graph,
                        const Eigen::VectorXd& dofs, const Eigen::Vector3d& translation,
                        const std::vector<Eigen::Vector3d>& surface_in_world,
                        std::vector<double>* node_euler, std::vector<double>* node_translation) {
  const int num_vertices = character.mesh.NumVertices();
  if (static_cast<int>(surface_in_world.size()) != num_vertices)
    throw Error("FitNodeDeformation: expected one surface point per template vertex");
  const DeformationLayer layer(character, graph);
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(character.skeleton, dofs.data(), &world_from_joint);
  DeformationOutput<double> posed;
  layer.Evaluate(world_from_joint, nullptr, nullptr, nullptr, false, &posed);

  // Unposed (deformed template) positions: each vertex's skinning is y -> M y + b, the blend of
  // its nodes' skinning transforms (DeformationLayer, Eq. 10).
  std::vector<Eigen::Vector3d> unposed(num_vertices);
  for (int i = 0; i < num_vertices; ++i) {
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (int e = graph.vertex_begin[i]; e < graph.vertex_begin[i + 1]; ++e) {
      const RigidTransformd& skinning = posed.node_skinning[graph.vertex_node[e]];
      m += graph.vertex_weight[e] * skinning.rotation;
      b += graph.vertex_weight[e] * skinning.translation;
    }
    const Eigen::Vector3d local = surface_in_world[i] - translation - b;
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(m);
    // A blend of opposed rotations can be singular: that vertex stays where the template has it.
    unposed[i] = lu.isInvertible() ? Eigen::Vector3d(lu.solve(local)) : character.mesh.vertices[i];
  }

  // Per node: the weighted rigid fit of its vertices' template positions to the unposed ones
  // (y = R(A_k)(x - G_k) + G_k + T_k, Eq. 9).
  const int num_nodes = graph.NumNodes();
  std::vector<double> weight_sum(num_nodes, 0.0);
  std::vector<Eigen::Vector3d> from_mean(num_nodes, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> to_mean(num_nodes, Eigen::Vector3d::Zero());
  std::vector<int> count(num_nodes, 0);
  for (int i = 0; i < num_vertices; ++i) {
    for (int e = graph.vertex_begin[i]; e < graph.vertex_begin[i + 1]; ++e) {
      const int k = graph.vertex_node[e];
      const double w = graph.vertex_weight[e];
      weight_sum[k] += w, ++count[k];
      from_mean[k] += w * character.mesh.vertices[i];
      to_mean[k] += w * unposed[i];
    }
  }
  std::vector<Eigen::Matrix3d> covariance(num_nodes, Eigen::Matrix3d::Zero());
  for (int k = 0; k < num_nodes; ++k) {
    if (weight_sum[k] <= 0) continue;
    from_mean[k] /= weight_sum[k];
    to_mean[k] /= weight_sum[k];
  }
  for (int i = 0; i < num_vertices; ++i) {
    for (int e = graph.vertex_begin[i]; e < graph.vertex_begin[i + 1]; ++e) {
      const int k = graph.vertex_node[e];
      covariance[k] += graph.vertex_weight[e] * (unposed[i] - to_mean[k]) *
                       (character.mesh.vertices[i] - from_mean[k]).transpose();
    }
  }
  node_euler->assign(3 * num_nodes, 0.0);
  node_translation->assign(3 * num_nodes, 0.0);
  for (int k = 0; k < num_nodes; ++k) {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    if (weight_sum[k] <= 0) continue;
    // Fewer than 3 vertices fix no rotation: the node only moves.
    if (count[k] >= 3) rotation = NearestRotation(covariance[k]);
    const Eigen::Vector3d& g = graph.node_position[k];
    const Eigen::Vector3d t = to_mean[k] - g - rotation * (from_mean[k] - g);
    const Eigen::Vector3d euler = RotationMatrixToEulerZYX(rotation);
    for (int c = 0; c < 3; ++c) {
      (*node_euler)[3 * k + c] = euler[c];
      (*node_translation)[3 * k + c] = t[c];
    }
  }
}

MvblStarts ReadMvblStarts(const std::string& dir, const Character& character,
                          const EmbeddedGraph* graph) {
  const PredictionMotion prediction = ReadPredictionMotion(dir, character.skeleton.NumDofs());
  const Motion& motion = prediction.motion;
  MeshSequence meshes;
  if (graph) meshes = ReadPredictionMeshes(dir, motion, character.mesh.NumVertices());
  MvblStarts starts;
  starts.kind = prediction.kind;
  for (int f = 0; f < motion.NumFrames(); ++f) {
    MvblFrameResult start;
    start.dofs = motion.frames[f];
    if (!FoldWorldFromModelIntoDofs(character.skeleton, prediction.world_from_model[f], &start.dofs,
                                    &start.translation))
      throw Error(dir + "/motion.motion: frame " + std::to_string(motion.frame_ids[f]) +
                  ": expected a pose the root chain's rotation DOFs can place in the world");
    if (graph)
      FitNodeDeformation(character, *graph, start.dofs, start.translation, meshes.frames[f],
                         &start.node_euler, &start.node_translation);
    starts.frames[motion.frame_ids[f]] = std::move(start);
  }
  return starts;
}

}  // namespace deepcap
