#include "render/keying.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace deepcap {
namespace {

cv::Mat Ellipse(int radius) {
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
}

// The components of `candidate` (CV_8U) that hold a pixel of `sure`, as 0/255.
cv::Mat Hysteresis(const cv::Mat& sure, const cv::Mat& candidate) {
  cv::Mat labels;
  const int count = cv::connectedComponents(candidate, labels, 8, CV_32S);
  std::vector<uchar> keep(count, 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const uchar* s = sure.ptr<uchar>(y);
    for (int x = 0; x < labels.cols; ++x)
      if (s[x] && l[x] > 0) keep[l[x]] = 255;
  }
  cv::Mat out(labels.size(), CV_8U);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    uchar* o = out.ptr<uchar>(y);
    for (int x = 0; x < labels.cols; ++x) o[x] = keep[l[x]];
  }
  return out;
}

// Screen excess of each pixel (CV_32F): the screen channel minus the larger of the other two.
cv::Mat ScreenExcess(const cv::Mat& bgr, ScreenColour screen) {
  const int key = screen == ScreenColour::kGreen ? 1 : 0;
  const int a = key == 1 ? 0 : 1, b = 2;
  cv::Mat excess(bgr.size(), CV_32F);
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    float* e = excess.ptr<float>(y);
    for (int x = 0; x < bgr.cols; ++x)
      e[x] = static_cast<float>(p[x][key]) - static_cast<float>(std::max(p[x][a], p[x][b]));
  }
  return excess;
}

// A smooth model of the screen's colour: per-cell means (CV_32FC3, one cell of `cell` pixels
// each) of the pixels `is_screen(x, y)` accepts, cells the person covers filled from their
// neighbours. Empty when no cell has enough screen.
template <typename IsScreen>
cv::Mat ScreenGrid(const cv::Mat& bgr, int cell, const IsScreen& is_screen) {
  const int gw = (bgr.cols + cell - 1) / cell, gh = (bgr.rows + cell - 1) / cell;
  std::vector<double> sum(3 * gw * gh, 0.0);
  std::vector<int> count(gw * gh, 0), pixels(gw * gh, 0);
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    const int row = (y / cell) * gw;
    for (int x = 0; x < bgr.cols; ++x) {
      const int g = row + x / cell;
      ++pixels[g];
      if (!is_screen(x, y)) continue;
      ++count[g];
      for (int c = 0; c < 3; ++c) sum[3 * g + c] += p[x][c];
    }
  }
  cv::Mat grid(gh, gw, CV_32FC3, cv::Scalar::all(0));
  std::vector<char> known(gw * gh, 0);
  int filled = 0;
  for (int g = 0; g < gw * gh; ++g) {
    if (count[g] < 0.25 * pixels[g]) continue;  // too little screen in the cell to trust its mean
    for (int c = 0; c < 3; ++c)
      grid.at<cv::Vec3f>(g / gw, g % gw)[c] = static_cast<float>(sum[3 * g + c] / count[g]);
    known[g] = 1;
    ++filled;
  }
  if (filled == 0) return cv::Mat();
  // Fill the cells the person covers by growing the known ones, one ring at a time.
  while (filled < gw * gh) {
    std::vector<char> next = known;
    for (int y = 0; y < gh; ++y) {
      for (int x = 0; x < gw; ++x) {
        if (known[y * gw + x]) continue;
        cv::Vec3f total(0, 0, 0);
        int n = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int yy = y + dy, xx = x + dx;
            if (yy < 0 || xx < 0 || yy >= gh || xx >= gw || !known[yy * gw + xx]) continue;
            total += grid.at<cv::Vec3f>(yy, xx);
            ++n;
          }
        }
        if (n == 0) continue;
        grid.at<cv::Vec3f>(y, x) = total / static_cast<float>(n);
        next[y * gw + x] = 1;
        ++filled;
      }
    }
    known.swap(next);
  }
  cv::GaussianBlur(grid, grid, cv::Size(3, 3), 0.8, 0.8, cv::BORDER_REPLICATE);
  return grid;
}

// A grid upsampled to `size`: cell centres sit at (i + 0.5) * cell, where a resize by the cell
// size puts them; the image is the top-left part of the whole cells. A ring of cells extrapolated
// linearly from the outer two keeps the slope up to the image's edges (a resize alone holds the
// outer half cells flat).
cv::Mat Upsample(const cv::Mat& grid, int cell, cv::Size size) {
  cv::Mat padded;
  cv::copyMakeBorder(grid, padded, 1, 1, 1, 1, cv::BORDER_REPLICATE);
  const int w = grid.cols, h = grid.rows;
  auto extrapolate = [](const cv::Mat& edge, const cv::Mat& inner, cv::Mat out) {
    cv::Mat value = 2 * edge - inner;
    value.copyTo(out);
  };
  if (w >= 2) {
    extrapolate(padded.col(1), padded.col(2), padded.col(0));
    extrapolate(padded.col(w), padded.col(w - 1), padded.col(w + 1));
  }
  if (h >= 2) {
    extrapolate(padded.row(1), padded.row(2), padded.row(0));
    extrapolate(padded.row(h), padded.row(h - 1), padded.row(h + 1));
  }
  cv::Mat full;
  cv::resize(padded, full, cv::Size((w + 2) * cell, (h + 2) * cell), 0, 0, cv::INTER_LINEAR);
  return full(cv::Rect(cell, cell, size.width, size.height));
}

// The screen excess of each cell's colour (CV_32F), at least 8 levels (no division blow-up).
cv::Mat GridExcess(const cv::Mat& grid, ScreenColour screen) {
  const int key = screen == ScreenColour::kGreen ? 1 : 0, a = key == 1 ? 0 : 1;
  cv::Mat excess(grid.size(), CV_32F);
  for (int y = 0; y < grid.rows; ++y) {
    for (int x = 0; x < grid.cols; ++x) {
      const cv::Vec3f& c = grid.at<cv::Vec3f>(y, x);
      excess.at<float>(y, x) = std::max(8.0f, c[key] - std::max(c[a], c[2]));
    }
  }
  return excess;
}

// Adds to `mask` the background pixels next to it whose luma is more than `tolerance` from the
// screen model's (CV_32FC3): the person's outline pixels that chroma subsampling greened.
void AddOutlineByLuma(const cv::Mat& bgr, const cv::Mat& model, float tolerance, cv::Mat* mask) {
  cv::Mat grown;
  cv::dilate(*mask, grown, cv::Mat::ones(3, 3, CV_8U));
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    const cv::Vec3f* s = model.ptr<cv::Vec3f>(y);
    const uchar* g = grown.ptr<uchar>(y);
    uchar* m = mask->ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      if (m[x] || !g[x]) continue;
      const float luma = 0.114f * p[x][0] + 0.587f * p[x][1] + 0.299f * p[x][2];
      const float screen = 0.114f * s[x][0] + 0.587f * s[x][1] + 0.299f * s[x][2];
      if (std::abs(luma - screen) > tolerance) m[x] = 255;
    }
  }
}

// Removes from `mask` its outline pixels (those with a background 4-neighbour) whose luma is
// within `tolerance` of the background's: background pixels that took on the person's colour
// from the half-resolution chroma of the compression.
void RemoveOutlineByLuma(const cv::Mat& bgr, const cv::Mat& background, float tolerance,
                         cv::Mat* mask) {
  const cv::Mat before = mask->clone();
  auto luma = [](const cv::Vec3b& p) { return 0.114f * p[0] + 0.587f * p[1] + 0.299f * p[2]; };
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    const cv::Vec3b* q = background.ptr<cv::Vec3b>(y);
    const uchar* b = before.ptr<uchar>(y);
    const uchar* up = y > 0 ? before.ptr<uchar>(y - 1) : nullptr;
    const uchar* down = y + 1 < bgr.rows ? before.ptr<uchar>(y + 1) : nullptr;
    uchar* m = mask->ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      if (!b[x]) continue;
      const bool outline = (x > 0 && !b[x - 1]) || (x + 1 < bgr.cols && !b[x + 1]) ||
                           (up && !up[x]) || (down && !down[x]);
      if (outline && std::abs(luma(p[x]) - luma(q[x])) < tolerance) m[x] = 0;
    }
  }
}

void RequireColour(const cv::Mat& image, const char* what) {
  if (image.empty() || image.type() != CV_8UC3)
    throw Error(std::string(what) + ": expected a CV_8UC3 colour image");
}

}  // namespace

void CleanMask(const MaskCleanup& o, cv::Mat* mask) {
  if (mask->type() != CV_8U) throw Error("CleanMask: expected a CV_8U mask");
  cv::Mat m = *mask != 0;
  if (o.open_radius_px > 0) cv::morphologyEx(m, m, cv::MORPH_OPEN, Ellipse(o.open_radius_px));
  if (o.close_radius_px > 0) {
    cv::morphologyEx(m, m, cv::MORPH_CLOSE, Ellipse(o.close_radius_px), cv::Point(-1, -1), 1,
                     cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  // Blobs: drop those far smaller than the largest.
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
  int largest = 0;
  for (int l = 1; l < count; ++l) largest = std::max(largest, stats.at<int>(l, cv::CC_STAT_AREA));
  std::vector<uchar> keep(count, 0);
  for (int l = 1; l < count; ++l)
    keep[l] = stats.at<int>(l, cv::CC_STAT_AREA) >= o.min_blob_fraction * largest ? 255 : 0;
  // Holes: background components that do not touch the border and are small.
  cv::Mat background = m == 0, hole_labels, hole_stats;
  const int holes =
      cv::connectedComponentsWithStats(background, hole_labels, hole_stats, centroids, 4, CV_32S);
  std::vector<uchar> fill(holes, 0);
  for (int l = 1; l < holes; ++l) {
    const int x = hole_stats.at<int>(l, cv::CC_STAT_LEFT),
              y = hole_stats.at<int>(l, cv::CC_STAT_TOP);
    const int w = hole_stats.at<int>(l, cv::CC_STAT_WIDTH),
              h = hole_stats.at<int>(l, cv::CC_STAT_HEIGHT);
    const bool touches_border = x == 0 || y == 0 || x + w == m.cols || y + h == m.rows;
    fill[l] = !touches_border && hole_stats.at<int>(l, cv::CC_STAT_AREA) <= o.max_hole_px;
  }
  for (int y = 0; y < m.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const int* h = hole_labels.ptr<int>(y);
    uchar* out = m.ptr<uchar>(y);
    for (int x = 0; x < m.cols; ++x) out[x] = (keep[l[x]] || fill[h[x]]) ? 255 : 0;
  }
  *mask = m;
}

cv::Mat ChromaKey(const cv::Mat& bgr, const ChromaKeyOptions& o, cv::Mat* screen_model) {
  RequireColour(bgr, "ChromaKey");
  if (!(o.spill_level < o.screen_level))
    throw Error("ChromaKey: expected spill_level < screen_level");
  const cv::Mat excess = ScreenExcess(bgr, o.screen);
  // First guess of the screen: pixels with at least half the excess most pixels have (the
  // screen fills most of a studio image; spill and mixed pixels stay below half).
  std::vector<float> values;
  values.reserve(excess.total() / 7 + 1);
  for (int y = 0; y < excess.rows; y += 7) {
    const float* e = excess.ptr<float>(y);
    for (int x = y % 7; x < excess.cols; x += 7) values.push_back(e[x]);
  }
  const size_t at = values.size() * 3 / 4;
  std::nth_element(values.begin(), values.begin() + at, values.end());
  const float first_level = std::max(8.0f, 0.5f * values[at]);
  const int cell = o.screen_cell_px;
  cv::Mat grid =
      ScreenGrid(bgr, cell, [&](int x, int y) { return excess.at<float>(y, x) > first_level; });
  if (grid.empty()) throw Error("ChromaKey: too little screen in the image to model its colour");
  // Once more with the pixels the first model calls screen.
  cv::Mat screen_excess = Upsample(GridExcess(grid, o.screen), cell, bgr.size());
  const float screen_level = static_cast<float>(o.screen_level);
  const float spill_level = static_cast<float>(o.spill_level);
  const cv::Mat refined = ScreenGrid(bgr, cell, [&](int x, int y) {
    return excess.at<float>(y, x) >= screen_level * screen_excess.at<float>(y, x);
  });
  if (!refined.empty()) {
    grid = refined;
    screen_excess = Upsample(GridExcess(grid, o.screen), cell, bgr.size());
  }
  cv::Mat sure(bgr.size(), CV_8U), candidate(bgr.size(), CV_8U);
  int screen_pixels = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    const float* e = excess.ptr<float>(y);
    const float* s = screen_excess.ptr<float>(y);
    uchar* su = sure.ptr<uchar>(y);
    uchar* ca = candidate.ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      su[x] = e[x] < spill_level * s[x] ? 255 : 0;
      ca[x] = e[x] < screen_level * s[x] ? 255 : 0;
      screen_pixels += !ca[x];
    }
  }
  if (screen_pixels < 0.05 * bgr.total())
    throw Error("ChromaKey: too little screen in the image to model its colour");
  cv::Mat mask = Hysteresis(sure, candidate);
  const cv::Mat model = Upsample(grid, cell, bgr.size());
  if (o.luma_tolerance > 0)
    AddOutlineByLuma(bgr, model, static_cast<float>(o.luma_tolerance), &mask);
  CleanMask(o.cleanup, &mask);
  if (screen_model) model.convertTo(*screen_model, CV_8UC3);
  return mask;
}

void SuppressSpill(const cv::Mat& mask, ScreenColour screen, cv::Mat* bgr) {
  RequireColour(*bgr, "SuppressSpill");
  if (mask.type() != CV_8U || mask.size() != bgr->size())
    throw Error("SuppressSpill: expected a CV_8U mask of the image's size");
  const int key = screen == ScreenColour::kGreen ? 1 : 0;
  const int a = key == 1 ? 0 : 1, b = 2;
  for (int y = 0; y < bgr->rows; ++y) {
    cv::Vec3b* p = bgr->ptr<cv::Vec3b>(y);
    const uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < bgr->cols; ++x)
      if (m[x]) p[x][key] = std::min(p[x][key], std::max(p[x][a], p[x][b]));
  }
}

cv::Mat BackgroundKey(const cv::Mat& bgr, const cv::Mat& background,
                      const BackgroundKeyOptions& o) {
  RequireColour(bgr, "BackgroundKey");
  RequireColour(background, "BackgroundKey: background");
  if (bgr.size() != background.size())
    throw Error("BackgroundKey: expected a background of the image's size");
  if (!(o.low_sigmas <= o.threshold_sigmas))
    throw Error("BackgroundKey: expected low_sigmas <= threshold_sigmas");
  cv::Mat distance(bgr.size(), CV_32F);
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    const cv::Vec3b* q = background.ptr<cv::Vec3b>(y);
    float* d = distance.ptr<float>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      float sum = 0;
      for (int c = 0; c < 3; ++c) {
        const float v = static_cast<float>(p[x][c]) - static_cast<float>(q[x][c]);
        sum += v * v;
      }
      d[x] = std::sqrt(sum);
    }
  }
  // The noise: the median distance of a pixel showing the background is 1.54 sigma (the median
  // of a chi distribution with 3 degrees of freedom), and most pixels show the background.
  std::vector<float> values(distance.begin<float>(), distance.end<float>());
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  const double sigma = values[values.size() / 2] / 1.54;
  const double low = std::max(o.min_difference, o.low_sigmas * sigma);
  const double high = std::max(2 * o.min_difference, std::max(low, o.threshold_sigmas * sigma));
  cv::Mat mask = Hysteresis(distance > high, distance > low);
  if (o.outline_by_luma) RemoveOutlineByLuma(bgr, background, static_cast<float>(0.5 * low), &mask);
  CleanMask(o.cleanup, &mask);
  return mask;
}

cv::Mat MedianBackground(const std::vector<cv::Mat>& frames) {
  if (frames.empty()) throw Error("MedianBackground: expected at least one frame");
  for (const cv::Mat& f : frames) {
    RequireColour(f, "MedianBackground");
    if (f.size() != frames[0].size()) throw Error("MedianBackground: expected frames of one size");
  }
  const int n = static_cast<int>(frames.size());
  cv::Mat median(frames[0].size(), CV_8UC3);
  std::vector<uchar> v(n);
  for (int y = 0; y < median.rows; ++y) {
    uchar* out = median.ptr<uchar>(y);
    for (int x = 0; x < median.cols * 3; ++x) {
      for (int i = 0; i < n; ++i) v[i] = frames[i].ptr<uchar>(y)[x];
      std::nth_element(v.begin(), v.begin() + n / 2, v.end());
      out[x] = v[n / 2];
    }
  }
  return median;
}

}  // namespace deepcap
