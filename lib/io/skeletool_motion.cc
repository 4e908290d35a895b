#include "io/skeletool_motion.h"

#include <cmath>
#include <unordered_set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"
#include "io/skeletool_text.h"

namespace deepcap {
namespace {

constexpr const char* kHeader = "Skeletool Motion File V1.0";

Motion ParseMotion(TextFile* file, int expected_dofs) {
  Motion motion;
  ExpectSkeletoolHeader(file, kHeader);
  std::vector<std::string_view> tokens;
  int num_dofs = expected_dofs;
  std::unordered_set<int> seen;
  while (file->NextTokens(&tokens)) {
    const int found = static_cast<int>(tokens.size()) - 1;
    if (num_dofs < 0) num_dofs = found;  // the first frame sets the count
    if (found != num_dofs) {
      file->Fail("'frameIdx' and " + std::to_string(num_dofs) + " DOF values",
                 std::to_string(found) + " DOF values");
    }
    const int frame_id = ParseFrameIndex(*file, tokens[0]);
    if (frame_id < 0) file->Fail("a frame index >= 0", tokens[0]);
    if (!seen.insert(frame_id).second)
      file->Fail("a frame index not used by an earlier line", tokens[0]);
    motion.frame_ids.push_back(frame_id);
    Eigen::VectorXd frame(num_dofs);
    for (int d = 0; d < num_dofs; ++d) {
      frame[d] = file->ParseDouble(tokens[d + 1], "DOF value");
      if (!(std::abs(frame[d]) <= kMaxMotionDofValue))
        file->Fail("DOF value " + std::to_string(d) + " within +-1e6 (radians or mm)",
                   tokens[d + 1]);
    }
    motion.frames.push_back(std::move(frame));
  }
  return motion;
}

}  // namespace

Motion ReadSkeletoolMotion(const std::string& path, int expected_dofs) {
  TextFile file(path);
  return ParseMotion(&file, expected_dofs);
}

Motion ParseSkeletoolMotion(const std::string& name, std::string contents, int expected_dofs) {
  TextFile file(name, std::move(contents));
  return ParseMotion(&file, expected_dofs);
}

void WriteSkeletoolMotion(const std::string& path, const Motion& motion) {
  if (motion.frame_ids.size() != motion.frames.size()) {
    throw Error(path + ": cannot write motion: " + std::to_string(motion.frame_ids.size()) +
                " frame ids for " + std::to_string(motion.frames.size()) + " frames");
  }
  const int num_dofs = motion.NumDofs();
  std::string out = std::string(kHeader) + "\n";
  out.reserve(out.size() + motion.frames.size() * (8 + 20 * num_dofs));
  for (size_t f = 0; f < motion.frames.size(); ++f) {
    const Eigen::VectorXd& frame = motion.frames[f];
    if (frame.size() != num_dofs) {
      throw Error(path + ": cannot write motion: frame " + std::to_string(f) + " has " +
                  std::to_string(frame.size()) + " DOFs, frame 0 has " + std::to_string(num_dofs));
    }
    out += std::to_string(motion.frame_ids[f]);
    for (int d = 0; d < num_dofs; ++d) {
      out += ' ';
      AppendDouble(&out, frame[d]);
    }
    out += '\n';
  }
  WriteStringAtomically(path, out);
}

}  // namespace deepcap
