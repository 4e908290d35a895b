// Backgrounds of the synthetic studio: a flat green, photos (a new one per frame and camera, or
// one per camera for the whole sequence, as a static camera sees a static scene), or a green
// screen as studios have it: unevenly lit (a brighter centre, a fall-off to the edges and the
// top, low-frequency blotches where the cloth folds or the paint is uneven), noisy, and spilling
// green light onto the person near the outline, so a chroma keyer is really exercised.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

namespace deepcap {

struct GreenScreenOptions {
  Eigen::Vector3d colour_bgr{40.0, 175.0, 30.0};  // the screen at its brightest (8-bit BGR)
  // Relative brightness lost from the lit centre to the image corners (vignetting of the lights).
  double falloff = 0.3;
  double unevenness = 0.08;  // relative amplitude of the low-frequency blotches
  double hue_shift = 0.06;   // relative shift of the blotches towards blue or yellow
  double noise_sigma = 3.0;  // per-pixel noise of the screen (8-bit levels), per frame
  // Green light the screen throws onto the person: the fraction of the screen's colour blended
  // into a foreground pixel at the outline, falling off as exp(-d / spill_width_px) inside.
  double spill = 0.3;
  double spill_width_px = 6.0;
};

struct BackgroundOptions {
  enum class Kind { kFlatGreen, kGreenScreen, kPhotos };
  Kind kind = Kind::kFlatGreen;
  std::string folder;         // kPhotos: a folder of images
  bool per_camera = false;    // kPhotos: one photo per camera for every frame (static cameras)
  GreenScreenOptions screen;  // kGreenScreen
  // Whether the background a camera sees is the same in every frame (the synthesiser then writes
  // clean plates).
  bool IsStatic() const { return kind != Kind::kPhotos || per_camera; }
};

// Reads the recipe's "background": "green" (flat), a folder of photos (absolute, or relative to
// the recipe), {"photos": DIR, "per_camera": true}, or {"green_screen": {"colour_bgr": [B, G, R],
// "falloff", "unevenness", "hue_shift", "noise_sigma", "spill", "spill_width_px"}} (absent keys
// keep the defaults). Throws Error naming `path` and the key for a bad value.
BackgroundOptions ReadBackground(const nlohmann::json& background, const std::string& path);

// The green screen as camera `camera_seed` sees it in every frame, without noise: CV_8UC3 BGR.
cv::Mat RenderGreenScreen(const GreenScreenOptions& options, int width, int height,
                          uint32_t camera_seed);

// The screen with a frame's noise from `rng`, as CV_8UC3.
cv::Mat NoisyGreenScreen(const GreenScreenOptions& options, const cv::Mat& screen,
                         std::mt19937* rng);

// Blends the screen's colour (CV_8UC3, noise-free) into the foreground pixels of `image` (CV_8UC3)
// near the outline of `coverage` (CV_8U, non-zero = foreground), in place.
void ApplyGreenSpill(const GreenScreenOptions& options, const cv::Mat& coverage,
                     const cv::Mat& screen, cv::Mat* image);

}  // namespace deepcap
