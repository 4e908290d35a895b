// A person-specific character: template mesh, skeleton, skin, rest pose, per-vertex rigidity and
// landmarks. Loaded by io/character_io.h from a Skeletool .character or an assimp rigged file.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "model/landmarks.h"
#include "model/mesh.h"
#include "model/skeleton.h"
#include "model/skin.h"

namespace deepcap {

struct Character {
  std::string source_path;
  Mesh mesh;  // template at the rest pose, world mm
  Skeleton skeleton;
  Skin skin;                            // one entry per mesh vertex
  Eigen::VectorXd rest_dofs;            // the pose the mesh was modelled in
  std::vector<double> vertex_rigidity;  // per vertex; empty when unknown
  LandmarkSet landmarks;                // empty when no landmark file was given

  // Throws Error when the parts disagree (vertex counts, DOF counts).
  void Validate() const;
};

}  // namespace deepcap
