// Learned initialisation of MVBL (`deepcap mvbl --init=PRED`): each frame's solve starts from a
// prediction folder (io/prediction_io.h: what `infer`, `mvbl` or `merge` wrote, or a sequence's
// gt/) instead of the previous frame's solution, with the solver's parameterisation:
//  - pose: world = FK(dofs) + t. An infer prediction places FK(dofs) by its world_from_model
//    rotation W (relative to its input camera); W is folded into the root chain's revolute DOFs
//    so that FK(dofs') + t' = W FK(dofs) + t for every joint.
//  - deformation (with a graph): A, T of MVBL's graph that reproduce the predicted surface,
//    whatever graph the prediction used. The surface is unposed through the graph's node
//    skinning at that pose (exact: each vertex's skinning is an affine map), then each node's
//    A_k, T_k is the weighted rigid fit (Procrustes) of the template vertices it moves to their
//    unposed positions.
// Units: mm and radians, the world frame of the sequence.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "core/rigid_transform.h"
#include "model/character.h"
#include "model/embedded_graph.h"
#include "solve/mvbl.h"

namespace deepcap {

struct MvblStarts {
  std::string kind;                       // the prediction's: "infer", "mvbl", "ground truth"
  std::map<int, MvblFrameResult> frames;  // by frame number: dofs, translation, node A and T
};

// The starts of every frame of the prediction in `dir`. Throws Error naming the file for what
// ReadPredictionMotion and ReadPredictionMeshes refuse, and for a frame whose pose cannot be
// expressed with the root chain's DOFs.
MvblStarts ReadMvblStarts(const std::string& dir, const Character& character,
                          const EmbeddedGraph* graph);

// DOFs and t with FK(dofs') + t' = world_from_model * FK(dofs) for every joint: the root chain's
// revolute DOFs take the rotation (its prismatic DOFs stay), t' the rest. Returns false (dofs
// and t unchanged) when no values of those DOFs give the rotation to 1e-9 rad.
bool FoldWorldFromModelIntoDofs(const Skeleton& skeleton, const RigidTransformd& world_from_model,
                                Eigen::VectorXd* dofs, Eigen::Vector3d* translation);

// A and T (3 per node, node-major) of `graph` whose deformed template, posed by `dofs` and
// moved by `translation`, approximates `surface_in_world` (one point per template vertex, mm).
void FitNodeDeformation(const Character& character, const EmbeddedGraph& graph,
                        const Eigen::VectorXd& dofs, const Eigen::Vector3d& translation,
                        const std::vector<Eigen::Vector3d>& surface_in_world,
                        std::vector<double>* node_euler, std::vector<double>* node_translation);

}  // namespace deepcap
