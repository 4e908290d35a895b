#include "synth/appearance.h"

#include <cmath>

#include "core/error.h"

namespace deepcap {

bool AppearanceOptions::IsIdentityResponse() const {
  return white_balance == Eigen::Vector3d::Ones() && gamma == 1.0 && noise_sigma == 0.0;
}

AppearanceOptions ReadAppearance(const nlohmann::json& j, const std::string& path) {
  AppearanceOptions a;
  if (!j.is_object()) throw Error(path + ": \"appearance\": expected an object");
  auto number = [&](const char* key, double lo, double hi, double* value) {
    if (!j.contains(key)) return;
    if (!j[key].is_number() || !(j[key].get<double>() >= lo && j[key].get<double>() <= hi))
      throw Error(path + ": \"appearance\": \"" + key + "\": expected a number in [" +
                  std::to_string(lo) + ", " + std::to_string(hi) + "]");
    *value = j[key].get<double>();
  };
  auto triple = [&](const char* key, Eigen::Vector3d* value) {
    if (!j.contains(key)) return;
    const nlohmann::json& v = j[key];
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
        !v[2].is_number())
      throw Error(path + ": \"appearance\": \"" + key + "\": expected three numbers");
    *value = Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    if (!value->allFinite()) throw Error(path + ": \"appearance\": \"" + key + "\": not finite");
  };
  number("ambient", 0, 1, &a.ambient);
  number("diffuse", 0, 1, &a.diffuse);
  number("gamma", 0.1, 10, &a.gamma);
  number("noise_sigma", 0, 100, &a.noise_sigma);
  triple("white_balance", &a.white_balance);
  if ((a.white_balance.array() < 0).any())
    throw Error(path + ": \"appearance\": \"white_balance\": expected gains >= 0");
  if (j.contains("light_direction")) {
    Eigen::Vector3d light;
    triple("light_direction", &light);
    if (light.norm() == 0)
      throw Error(path + ": \"appearance\": \"light_direction\": expected a non-zero vector");
    a.light_in_world = light.normalized();
  }
  return a;
}

void ApplyCameraResponse(const AppearanceOptions& o, std::mt19937* rng, cv::Mat* bgr) {
  if (bgr->type() != CV_8UC3) throw Error("ApplyCameraResponse: expected a CV_8UC3 image");
  if (o.IsIdentityResponse()) return;
  // One look-up table per channel for white balance and gamma (BGR order).
  cv::Mat lut(1, 256, CV_8UC3);
  for (int v = 0; v < 256; ++v) {
    for (int c = 0; c < 3; ++c) {
      const double balanced = std::min(1.0, v / 255.0 * o.white_balance[2 - c]);
      lut.at<cv::Vec3b>(0, v)[c] =
          cv::saturate_cast<uchar>(255.0 * std::pow(balanced, 1.0 / o.gamma));
    }
  }
  cv::LUT(*bgr, lut, *bgr);
  if (o.noise_sigma > 0) {
    std::normal_distribution<float> noise(0.f, static_cast<float>(o.noise_sigma));
    cv::Mat f;
    bgr->convertTo(f, CV_32FC3);
    for (int y = 0; y < f.rows; ++y) {
      float* row = f.ptr<float>(y);
      for (int x = 0; x < f.cols * 3; ++x) row[x] += noise(*rng);
    }
    f.convertTo(*bgr, CV_8UC3);  // saturating
  }
}

}  // namespace deepcap
