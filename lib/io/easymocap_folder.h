// A sequence written as an EasyMocap-style folder, the layout `deepcap import` reads:
//   images/<cam>/<frame:06d>.jpg, openpose/<cam>/<frame:06d>_keypoints.json,
//   [mask/<cam>/<frame:06d>.png], intri.yml, extri.yml (translation in metres).
// For running other tools on deepcap's synthetic sequences, and for testing the import path.
#pragma once

#include <string>

#include "io/sequence.h"

namespace deepcap {

struct EasyMocapFolderOptions {
  bool masks = false;        // also write mask/ (real footage has none: `key` makes them)
  bool copy_images = false;  // symlink the JPEGs unless set
};

// Throws Error naming the missing input file or the output that cannot be written.
void WriteEasyMocapFolder(const Sequence& sequence, const std::string& out,
                          const EasyMocapFolderOptions& options = {});

}  // namespace deepcap
