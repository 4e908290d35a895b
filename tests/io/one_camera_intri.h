// One EasyMocap camera ("01", 1280 x 720, five distortion terms) as intri.yml text, shared by
// the tests of the YAML reader and of the camera reader.
#pragma once

namespace deepcap::testing {

inline constexpr char kOneCameraIntri[] = R"(%YAML:1.0
---
names:
  - "01"
K_01: !!opencv-matrix
  rows: 3
  cols: 3
  dt: d
  data: [1000., 0., 640., 0., 1001., 360., 0., 0., 1.]
dist_01: !!opencv-matrix
  rows: 1
  cols: 5
  dt: d
  data: [-0.1, 0.02, 0.001, 0.0, 0.0]
H_01: 720
W_01: 1280
)";

}  // namespace deepcap::testing
