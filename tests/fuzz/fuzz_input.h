// Shared pieces of the libFuzzer targets (one per reader): an input as a string or a temporary
// file, and a small skeleton for the readers that need one. A reader may throw deepcap::Error,
// the documented answer to bad input; any other exception, a crash, a leak, a sanitizer report
// or a slow input is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "core/error.h"
#include "io/skeletool_skeleton.h"
#include "model/skeleton.h"

namespace deepcap::fuzz {

inline std::string AsString(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// The input written to a per-process temporary file named with `extension` (for path readers).
inline std::string AsFile(const uint8_t* data, size_t size, const std::string& extension) {
  const std::string path = "/tmp/deepcap_fuzz_" + std::to_string(::getpid()) + extension;
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), size);
  return path;
}

// Root (3 translations, 3 rotations), a spine and two arms: enough for skins and landmarks.
inline const Skeleton& SmallSkeleton() {
  static const Skeleton skeleton =
      ParseSkeletoolSkeleton("fuzz.skeleton", R"(Skeletool Skeleton Definition V1.0
joints: 8
  Root_tx    prismatic none      0 900 0  1 0 0 1.0
  Root_ty    prismatic Root_tx   0 0 0    0 1 0 1.0
  Root_tz    prismatic Root_ty   0 0 0    0 0 1 1.0
  Root_ry    revolute  Root_tz   0 0 0    0 1 0 1.0
  Spine_rx   revolute  Root_ry   0 200 0  1 0 0 1.0
  LeftArm_rz revolute  Spine_rx  150 300 0 0 0 1 1.0
  RightArm_rz revolute Spine_rx  -150 300 0 0 0 1 1.0
  Head_rx    revolute  Spine_rx  0 400 0  1 0 0 1.0
markers: 0
scaling joints: 0
dofs: 5
  translate_x 1
      nolimits
      Root_tx 1000
  translate_y 1
      nolimits
      Root_ty 1000
  rotate_y 1
      nolimits
      Root_ry 1
  spine 1
      limits -1.5 1.5
      Spine_rx 1
  arms 2
      limits -2 2
      LeftArm_rz 1
      RightArm_rz -1
textureEntries: 0
)");
  return skeleton;
}

}  // namespace deepcap::fuzz

// The body runs on the input; deepcap::Error is the expected answer to bad input.
#define DEEPCAP_FUZZ_TARGET(...)                                            \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { \
    try {                                                                   \
      __VA_ARGS__;                                                          \
    } catch (const deepcap::Error&) {                                       \
    }                                                                       \
    return 0;                                                               \
  }
