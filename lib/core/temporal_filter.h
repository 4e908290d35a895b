// Temporal smoothing of point trajectories (test time, Sec. 4: the output vertices filtered over
// time). Each point's coordinates are filtered independently along the frames; units are the
// points' own (mm) and time is given by frame numbers and frames per second.
//
// A run of frames is "consecutive" when their frame numbers step by the smallest step of the
// sequence (1 for every frame, 20 for every 20th); a larger step (a skipped frame) ends a run and
// runs are filtered separately, so nothing is smoothed across a gap.
//
// Filters:
//  - Gaussian over `window` frames (odd): weights exp(-k^2 / (2 sigma^2)), sigma = (window-1)/4,
//    so the window spans +-2 sigma. Offline it is centred (k = -h..h, h = (window-1)/2); near
//    the ends of a run the window shrinks symmetrically (a run's first and last frames stay as
//    they are), so a linear motion is reproduced exactly everywhere.
//    Online (causal, for live use) it uses the current and past frames only (k = 0..window-1,
//    sigma = (window-1)/2): output lags behind motion by about 0.8 sigma frames.
//  - One Euro (Casiez et al., CHI 2012), causal by construction: an exponential smoother whose
//    cutoff rises with speed, f_c = min_cutoff + beta |dx/dt|, the derivative itself smoothed at
//    derivative_cutoff, applied to each point as a 3-vector (the cutoff follows its speed, the
//    norm of its smoothed velocity). Units: Hz, and Hz per (mm/s) for beta. A run starts at its
//    first frame as it is.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace deepcap {

enum class SmoothingFilter { kGaussian, kOneEuro };

// "gaussian" or "one_euro"; throws Error otherwise.
SmoothingFilter ParseSmoothingFilter(const std::string& name);

struct TemporalFilterOptions {
  SmoothingFilter filter = SmoothingFilter::kGaussian;
  int window = 5;       // Gaussian: frames (odd, >= 1; 1 = off)
  bool online = false;  // Gaussian: causal
  double fps = 25.0;    // One Euro: frames per second of the frame numbers
  double min_cutoff_hz = 1.0;
  double beta = 0.01;  // Hz per mm/s
  double derivative_cutoff_hz = 1.0;
};

// frames[i][p]: point p at frame frame_ids[i] (ascending); every frame the same point count.
// Returns the filtered trajectories in the same layout. Throws Error on bad options or layout.
std::vector<std::vector<Eigen::Vector3d>> FilterTrajectories(
    const std::vector<int>& frame_ids, const std::vector<std::vector<Eigen::Vector3d>>& frames,
    const TemporalFilterOptions& options);

}  // namespace deepcap
