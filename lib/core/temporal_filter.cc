#include "core/temporal_filter.h"

#include <algorithm>
#include <climits>
#include <cmath>

#include "core/error.h"

namespace deepcap {
namespace {

using Trajectories = std::vector<std::vector<Eigen::Vector3d>>;

// [begin, end) index ranges of the runs of consecutive frames.
std::vector<std::pair<size_t, size_t>> Runs(const std::vector<int>& ids) {
  int step = INT_MAX;
  for (size_t i = 1; i < ids.size(); ++i) step = std::min(step, ids[i] - ids[i - 1]);
  std::vector<std::pair<size_t, size_t>> runs;
  size_t begin = 0;
  for (size_t i = 1; i <= ids.size(); ++i) {
    if (i == ids.size() || ids[i] - ids[i - 1] > step) {
      runs.emplace_back(begin, i);
      begin = i;
    }
  }
  return runs;
}

void GaussianRun(const Trajectories& in, size_t begin, size_t end, const TemporalFilterOptions& o,
                 Trajectories* out) {
  const int h = (o.window - 1) / 2;
  const double sigma = o.online ? (o.window - 1) / 2.0 : (o.window - 1) / 4.0;
  std::vector<double> w(o.window);
  for (int k = 0; k < o.window; ++k) w[k] = std::exp(-0.5 * k * k / (sigma * sigma));
  const size_t points = in[begin].size();
  for (size_t i = begin; i < end; ++i) {
    // Offsets -reach..reach (offline, symmetric) or -reach..0 (online).
    const int reach = o.online
                          ? static_cast<int>(std::min<size_t>(o.window - 1, i - begin))
                          : static_cast<int>(std::min<size_t>({size_t(h), i - begin, end - 1 - i}));
    const int last = o.online ? 0 : reach;
    double total = 0;
    for (int k = -reach; k <= last; ++k) total += w[std::abs(k)];
    for (size_t p = 0; p < points; ++p) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int k = -reach; k <= last; ++k) sum += w[std::abs(k)] * in[i + k][p];
      (*out)[i][p] = sum / total;
    }
  }
}

double Alpha(double cutoff_hz, double dt) {
  const double tau = 1.0 / (2.0 * M_PI * cutoff_hz);
  return 1.0 / (1.0 + tau / dt);
}

void OneEuroRun(const std::vector<int>& ids, const Trajectories& in, size_t begin, size_t end,
                const TemporalFilterOptions& o, Trajectories* out) {
  const size_t points = in[begin].size();
  std::vector<Eigen::Vector3d> velocity(points, Eigen::Vector3d::Zero());
  (*out)[begin] = in[begin];
  for (size_t i = begin + 1; i < end; ++i) {
    const double dt = (ids[i] - ids[i - 1]) / o.fps;
    const double a_d = Alpha(o.derivative_cutoff_hz, dt);
    for (size_t p = 0; p < points; ++p) {
      const Eigen::Vector3d& previous = (*out)[i - 1][p];
      velocity[p] = a_d * (in[i][p] - previous) / dt + (1 - a_d) * velocity[p];
      const double a = Alpha(o.min_cutoff_hz + o.beta * velocity[p].norm(), dt);
      (*out)[i][p] = a * in[i][p] + (1 - a) * previous;
    }
  }
}

}  // namespace

SmoothingFilter ParseSmoothingFilter(const std::string& name) {
  if (name == "gaussian") return SmoothingFilter::kGaussian;
  if (name == "one_euro") return SmoothingFilter::kOneEuro;
  throw Error("--smooth_filter: expected gaussian or one_euro, found '" + name + "'");
}

Trajectories FilterTrajectories(const std::vector<int>& frame_ids, const Trajectories& frames,
                                const TemporalFilterOptions& options) {
  if (frame_ids.size() != frames.size())
    throw Error("FilterTrajectories: expected one frame number per frame");
  for (size_t i = 1; i < frame_ids.size(); ++i) {
    if (frame_ids[i] <= frame_ids[i - 1])
      throw Error("FilterTrajectories: expected ascending frame numbers, found " +
                  std::to_string(frame_ids[i - 1]) + " then " + std::to_string(frame_ids[i]));
    if (frames[i].size() != frames[0].size())
      throw Error("FilterTrajectories: frame " + std::to_string(frame_ids[i]) + " has " +
                  std::to_string(frames[i].size()) + " points, expected " +
                  std::to_string(frames[0].size()));
  }
  if (options.filter == SmoothingFilter::kGaussian &&
      (options.window < 1 || options.window % 2 == 0))
    throw Error("Gaussian filter: expected an odd window of frames (5: the paper's), found " +
                std::to_string(options.window));
  if (options.filter == SmoothingFilter::kOneEuro &&
      !(options.fps > 0 && options.min_cutoff_hz > 0 && options.beta >= 0 &&
        options.derivative_cutoff_hz > 0))
    throw Error("One Euro filter: expected fps, cutoffs > 0 and beta >= 0");
  Trajectories out = frames;
  if (frames.empty() || (options.filter == SmoothingFilter::kGaussian && options.window == 1))
    return out;
  for (const auto& [begin, end] : Runs(frame_ids)) {
    if (options.filter == SmoothingFilter::kGaussian) {
      GaussianRun(frames, begin, end, options, &out);
    } else {
      OneEuroRun(frame_ids, frames, begin, end, options, &out);
    }
  }
  return out;
}

}  // namespace deepcap
