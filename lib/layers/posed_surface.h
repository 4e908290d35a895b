// The one posed surface of a character: what `deepcap pose` writes, what MVBL reports for a
// fitted frame and what evaluation compares with the masks.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "layers/deformation_layer.h"
#include "layers/skinning.h"
#include "model/character.h"

namespace deepcap {

// World vertices (mm) of `character` at `dofs` (Skeletool DOFs, skeleton.NumDofs() values),
// then moved by `translation` (t, world mm).
//  - With `layer` (built for this character): the deformation layer (Eq. 9-10) with node
//    rotations `node_euler` (A, Euler ZYX radians) and translations `node_translation` (T, mm),
//    3K values each, node-major; an empty one is zero (an empty pair: the undeformed graph).
//  - Without: the template skinned by `skinning` (dual quaternions unless asked otherwise); A
//    and T must then be empty.
// Throws Error for a DOF count or an A/T length that does not fit.
std::vector<Eigen::Vector3d> PosedSurface(
    const Character& character, const DeformationLayer* layer, const Eigen::VectorXd& dofs,
    const Eigen::Vector3d& translation, const std::vector<double>& node_euler,
    const std::vector<double>& node_translation,
    SkinningMethod skinning = SkinningMethod::kDualQuaternion);

}  // namespace deepcap
