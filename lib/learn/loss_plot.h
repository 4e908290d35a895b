// The loss curve of a run: log.csv's loss_total (and each term) against the iteration, on a log
// scale, drawn with OpenCV into a PNG (written atomically).
#pragma once

#include <string>

namespace deepcap {

void WriteLossPlot(const std::string& log_csv, const std::string& png);

}  // namespace deepcap
