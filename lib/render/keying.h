// Foreground masks from colour images, for studios that give no masks: chroma keying of
// green- (or blue-) screen footage, and background subtraction for static cameras against a
// clean plate or a background model (the per-pixel median of the camera's frames). Masks are
// CV_8U, 0 or 255, as the sequence layout stores them; images CV_8UC3 BGR.
//
// Chroma key: a pixel's screen excess e = G - max(R, B) (B - max(R, G) for blue), relative to
// the excess of the screen behind it, k = e / e_screen. The screen's colour varies over the image
// (light fall-off, uneven cloth), so it is a smooth model estimated from the image itself: cell
// means of the pixels that are clearly screen, filled in where the person covers the screen.
// k >= screen_level is screen; k < spill_level is surely the person; in between (the green light
// the screen spills onto the person's rim, pixels mixing both) is the person where it touches sure
// person pixels (hysteresis), so spill neither eats the outline nor lets noisy screen in.
// JPEG and most video codecs store colour at half resolution, so at the outline a person's pixel
// can carry half the screen's chroma; its brightness is its own, so a screen-coloured pixel beside
// the person whose luma is far from the screen's there is the person too.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace deepcap {

// Morphological clean-up of a binary mask, in this order: opening (removes specks thinner than
// the structuring element), closing (bridges cracks), blobs far smaller than the largest
// dropped, small enclosed background holes filled.
struct MaskCleanup {
  int open_radius_px = 0;            // 0: no opening (an ellipse of 2r + 1 pixels)
  int close_radius_px = 0;           // 0: no closing
  double min_blob_fraction = 0.002;  // blobs under this fraction of the largest are dropped
  int max_hole_px = 64;              // enclosed background holes up to this area are filled
};

// In place; `mask` CV_8U, non-zero = foreground; leaves 0 or 255.
void CleanMask(const MaskCleanup& options, cv::Mat* mask);

enum class ScreenColour { kGreen, kBlue };

struct ChromaKeyOptions {
  ScreenColour screen = ScreenColour::kGreen;
  double screen_level = 0.5;  // k at or above which a pixel is screen
  double spill_level = 0.3;   // k below which a pixel is surely foreground
  int screen_cell_px = 32;    // cell size of the screen colour model
  // Outline pixels (next to the person) whose luma differs from the screen's by more than this
  // (8-bit levels) are the person whatever their chroma; 0: off.
  double luma_tolerance = 24.0;
  MaskCleanup cleanup;
};

// The foreground mask of a screen image; `screen_model` (optional) receives the estimated
// screen colour behind every pixel (CV_8UC3). Throws Error for an image that is not CV_8UC3 or
// shows too little screen to model (under 5 % of its pixels).
cv::Mat ChromaKey(const cv::Mat& bgr, const ChromaKeyOptions& options,
                  cv::Mat* screen_model = nullptr);

// Spill suppression: in the foreground pixels of `bgr` (in place), the screen channel limited to
// the larger of the other two, the keyer's classic despill, so the person loses the screen's cast.
void SuppressSpill(const cv::Mat& mask, ScreenColour screen, cv::Mat* bgr);

struct BackgroundKeyOptions {
  // A pixel whose colour is farther from the background's (Euclidean, 8-bit BGR) than
  // threshold_sigmas noise sigmas is surely foreground; farther than low_sigmas, foreground where
  // it touches sure foreground. The noise sigma is estimated per image from the distances (most
  // pixels are background). The lower threshold is at least min_difference levels, the sure one
  // twice that (compression ringing at the outline stays below).
  double threshold_sigmas = 6.0;
  double low_sigmas = 3.0;
  double min_difference = 12.0;
  // Outline pixels whose luma is within half the lower threshold of the background's are
  // background (compression spreads the person's chroma one pixel out; luma stays sharp).
  bool outline_by_luma = true;
  MaskCleanup cleanup{1, 2, 0.002, 400};
};

// The foreground mask of `bgr` against `background` (both CV_8UC3, one size; throws Error
// otherwise).
cv::Mat BackgroundKey(const cv::Mat& bgr, const cv::Mat& background,
                      const BackgroundKeyOptions& options);

// The per-pixel, per-channel median of `frames` (CV_8UC3, one size, at least one): a background
// model of a static camera wherever the person stays less than half of the frames.
cv::Mat MedianBackground(const std::vector<cv::Mat>& frames);

}  // namespace deepcap
