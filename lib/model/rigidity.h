// Per-vertex rigidity from human-parsing labels (DESIGN.md 4.1): clothing is soft, skin stiff.
#pragma once

namespace deepcap {

constexpr int kMaxSegmentationLabel = 19;

// Rigidity of a label in [0, 19]; returns a negative value for an unknown label.
double RigidityOfLabel(int label);

}  // namespace deepcap
