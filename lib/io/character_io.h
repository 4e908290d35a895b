// Loading characters: a Skeletool `.character` (skeleton, mesh, skin, rest pose; rigidity from a
// `segmentation.txt` beside it) or any assimp-loadable rigged file. Landmarks come from a JSON
// file (io/landmarks_io.h).
#pragma once

#include <string>
#include <vector>

#include "model/character.h"

namespace deepcap {

enum class MarkerConvention {
  kAuto,         // whichever reading puts the markers closer to the template at rest
  kParentLocal,  // offsets in the parent joint's frame (the original code's reading)
  kRestGlobal,   // world positions in the definition pose, all DOFs zero (the sample file)
};

struct CharacterOptions {
  std::string landmarks_path;  // empty: the default landmark file for the character, if any
  MarkerConvention marker_convention = MarkerConvention::kAuto;
  std::string segmentation_path;  // empty: segmentation.txt beside a .character, if present
};

Character LoadCharacter(const std::string& path, const CharacterOptions& options = {});
Character ReadSkeletoolCharacter(const std::string& path, const CharacterOptions& options = {});

// The convention chosen when loading (kParentLocal or kRestGlobal); set by LoadCharacter.
MarkerConvention ResolveMarkerConvention(Skeleton* skeleton, const Eigen::VectorXd& rest_dofs,
                                         const Mesh& mesh, MarkerConvention requested);

// One human-parsing label per line -> rigidity per vertex (model/rigidity.h).
std::vector<double> ReadSegmentationRigidity(const std::string& path, int expected_vertices);

// Landmark file used when none is given: datasets/characters/<stem>.landmarks.json of the
// project, then <path without extension>.landmarks.json; empty when neither exists.
std::string DefaultLandmarksPath(const std::string& character_path);

}  // namespace deepcap
