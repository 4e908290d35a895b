// The crop cache of a training run: every (training frame, camera) crop decoded, cropped around
// the camera's detections, background-removed and resized once, so that training is bound by the
// network, not by JPEG decoding. RUN/crops.bin holds the crops (size x size BGR bytes each, in
// item order) and RUN/crops.json the items and their boxes; a killed build resumes from the
// crops already in RUN/crops.bin.partial. Items without usable detections have no crop.
#pragma once

#include <opencv2/core.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "io/sequence.h"
#include "learn/crop.h"
#include "losses/observations.h"

namespace deepcap {

struct CropItem {
  int frame_index = 0;  // into the frames the cache was built for
  int frame = 0;        // the sequence's frame number
  int camera = 0;       // index into the sequence's rig
  bool valid = false;   // has a crop
  CropBox box;
};

struct CropCache {
  int size = 0;
  std::vector<CropItem> items;
  std::vector<int> valid;          // indices of the items with a crop
  std::vector<unsigned char> bgr;  // items.size() crops of size * size * 3 bytes
  // The crop of item i (a view into `bgr`).
  cv::Mat Crop(int i) const;
};

// Builds (or resumes, or loads) the cache in `run_dir` for `frames` (their observations in the
// same order) and every camera of the sequence; the background is removed with the sequence's
// masks unless `use_masks` is false (footage without masks, as in the wild).
CropCache BuildCropCache(const Sequence& sequence, const std::vector<int>& frames,
                         const std::vector<FrameObservations>& observations, int size,
                         double margin, const std::string& run_dir, std::ostream& progress,
                         bool use_masks = true);

}  // namespace deepcap
