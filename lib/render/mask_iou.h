// Agreement of two foreground masks (CV_8U, non-zero = foreground: the sequence layout's masks,
// rendered coverage): the one IoU of evaluation, label checks and the synthesiser's statistics.
// It lives in render, with the masks it compares, below eval, solve and synth.
#pragma once

#include <opencv2/core.hpp>

namespace deepcap {

// Intersection over union (%) of the non-zero pixels of two CV_8U masks of one size (throws
// Error otherwise). Two empty masks agree perfectly: 100.
double MaskIoU(const cv::Mat& a, const cv::Mat& b);

}  // namespace deepcap
