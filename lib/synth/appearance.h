// Appearance options of the synthetic studio, for domain-shifted recipes (the in-the-wild test of
// Sec. 3.4): the light, and a camera response applied to each whole image after compositing —
// white balance, gamma and sensor noise — as a different camera and light would give.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <random>

#include <nlohmann/json.hpp>

namespace deepcap {

struct AppearanceOptions {
  // Towards the light, world frame; empty: the recipe seed's random overhead light.
  std::optional<Eigen::Vector3d> light_in_world;
  double ambient = 0.35, diffuse = 0.65;
  Eigen::Vector3d white_balance = Eigen::Vector3d::Ones();  // R, G, B gains
  double gamma = 1.0;                                       // out = in^(1 / gamma), in [0, 1]
  double noise_sigma = 0.0;  // Gaussian sensor noise, in 8-bit levels
  bool IsIdentityResponse() const;
};

// Reads the recipe's "appearance" object (absent keys keep the defaults); throws Error naming
// `path` and the key for a bad value.
AppearanceOptions ReadAppearance(const nlohmann::json& appearance, const std::string& path);

// White balance, gamma, then noise (drawn from `rng`), in place on a CV_8UC3 BGR image.
void ApplyCameraResponse(const AppearanceOptions& options, std::mt19937* rng, cv::Mat* bgr);

}  // namespace deepcap
