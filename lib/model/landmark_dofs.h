// Which DOFs the landmarks observe: those whose change moves some landmark. A joint's own
// rotation leaves a landmark at its origin in place, and so does a twist about a bone that runs
// through it, so DOFs above a landmark in the chain need not move it (a wrist landmark does not
// see the wrist's DOFs or the forearm's roll).
#pragma once

#include <vector>

#include "model/landmarks.h"
#include "model/skeleton.h"

namespace deepcap {

// Per DOF, whether it moves a landmark at any of a few seeded random poses (revolute DOFs drawn
// within their limits, at most 1 unit from rest, prismatic ones at rest), by a one-sided
// difference of 1e-3 DOF units that must move a landmark by more than 1e-6 mm. Random poses, not
// the rest pose alone: a twist about a straight limb moves the wrist only once the elbow bends.
std::vector<bool> DofsMovingLandmarks(const Skeleton& skeleton, const LandmarkSet& landmarks);

}  // namespace deepcap
