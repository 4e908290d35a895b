// Skeletool skeleton files (`Skeletool Skeleton Definition V1.0`, DESIGN.md 4.1).
#pragma once

#include <string>

#include "model/skeleton.h"

namespace deepcap {

// Reads joints, markers and DOFs. Marker offsets are stored as written (the parent-local
// reading); io/character_io.h converts them when the file holds rest-pose global positions.
// DOF joint names resolve exactly first, then by the original's prefix rule (first match).
// Throws Error naming the file, the line and what was expected.
Skeleton ReadSkeletoolSkeleton(const std::string& path);
Skeleton ParseSkeletoolSkeleton(const std::string& name, std::string contents);

// Writes the V1.0 format (LF line ends); markers as parent-local offsets.
void WriteSkeletoolSkeleton(const std::string& path, const Skeleton& skeleton);

}  // namespace deepcap
