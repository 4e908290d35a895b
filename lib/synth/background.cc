#include "synth/background.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace deepcap {
namespace {

std::string Resolve(const std::string& recipe, const std::string& value) {
  if (value.empty() || std::filesystem::path(value).is_absolute()) return value;
  return (std::filesystem::path(recipe).parent_path() / value).lexically_normal().string();
}

GreenScreenOptions ReadGreenScreen(const nlohmann::json& j, const std::string& path) {
  const std::string where = path + ": \"background\": \"green_screen\": ";
  if (!j.is_object()) throw Error(where + "expected an object");
  GreenScreenOptions o;
  auto number = [&](const char* key, double lo, double hi, double* value) {
    if (!j.contains(key)) return;
    if (!j[key].is_number() || !(j[key].get<double>() >= lo && j[key].get<double>() <= hi))
      throw Error(where + "\"" + key + "\": expected a number in [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "]");
    *value = j[key].get<double>();
  };
  if (j.contains("colour_bgr")) {
    const nlohmann::json& c = j["colour_bgr"];
    bool ok = c.is_array() && c.size() == 3;
    for (size_t k = 0; ok && k < 3; ++k)
      ok = c[k].is_number() && c[k].get<double>() >= 0 && c[k].get<double>() <= 255;
    if (!ok) throw Error(where + "\"colour_bgr\": expected three numbers in [0, 255]");
    o.colour_bgr = Eigen::Vector3d(c[0].get<double>(), c[1].get<double>(), c[2].get<double>());
  }
  number("falloff", 0, 0.9, &o.falloff);
  number("unevenness", 0, 0.5, &o.unevenness);
  number("hue_shift", 0, 0.5, &o.hue_shift);
  number("noise_sigma", 0, 50, &o.noise_sigma);
  number("spill", 0, 1, &o.spill);
  number("spill_width_px", 0.1, 100, &o.spill_width_px);
  for (const auto& [key, value] : j.items()) {
    static const char* kKeys[] = {"colour_bgr",  "falloff", "unevenness",    "hue_shift",
                                  "noise_sigma", "spill",   "spill_width_px"};
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys))
      throw Error(where + "unknown key \"" + key + "\"");
  }
  return o;
}

}  // namespace

BackgroundOptions ReadBackground(const nlohmann::json& j, const std::string& path) {
  BackgroundOptions b;
  if (j.is_string()) {
    const std::string value = j.get<std::string>();
    if (value == "green") return b;
    b.kind = BackgroundOptions::Kind::kPhotos;
    b.folder = Resolve(path, value);
    return b;
  }
  const std::string expected =
      path +
      ": \"background\": expected \"green\", a folder of photos, "
      "{\"photos\": DIR, \"per_camera\": true} or {\"green_screen\": {...}}";
  if (!j.is_object() || j.size() == 0) throw Error(expected);
  if (j.contains("green_screen")) {
    if (j.size() != 1) throw Error(expected);
    b.kind = BackgroundOptions::Kind::kGreenScreen;
    b.screen = ReadGreenScreen(j["green_screen"], path);
    return b;
  }
  if (!j.contains("photos") || !j["photos"].is_string()) throw Error(expected);
  b.kind = BackgroundOptions::Kind::kPhotos;
  b.folder = Resolve(path, j["photos"].get<std::string>());
  if (j.contains("per_camera")) {
    if (!j["per_camera"].is_boolean())
      throw Error(path + ": \"background\": \"per_camera\": expected true or false");
    b.per_camera = j["per_camera"].get<bool>();
  }
  for (const auto& [key, value] : j.items()) {
    if (key != "photos" && key != "per_camera") throw Error(expected);
  }
  return b;
}

cv::Mat RenderGreenScreen(const GreenScreenOptions& o, int width, int height,
                          uint32_t camera_seed) {
  std::mt19937 rng(camera_seed * 2246822519u + 3266489917u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Where the lights point (the brightest spot), and two fields of blotches: a few plane waves
  // of 1 to 3 cycles across the image each, with random directions and phases. A wave
  // sin(kx x + ky y + phase) is sin(kx x) cos(ky y + phase) + cos(kx x) sin(ky y + phase): per
  // column and per row tables.
  const double cx = width * (0.5 + 0.3 * (unit(rng) - 0.5));
  const double cy = height * (0.45 + 0.3 * (unit(rng) - 0.5));
  constexpr int kWaves = 4;
  struct Field {
    std::vector<double> sin_x, cos_x, sin_y, cos_y;  // [wave * size + pixel]
  };
  auto make_field = [&] {
    Field f;
    f.sin_x.resize(kWaves * width);
    f.cos_x.resize(kWaves * width);
    f.sin_y.resize(kWaves * height);
    f.cos_y.resize(kWaves * height);
    for (int w = 0; w < kWaves; ++w) {
      const double cycles = 1.0 + 2.0 * unit(rng), angle = 2 * M_PI * unit(rng);
      const double kx = 2 * M_PI * cycles * std::cos(angle) / width;
      const double ky = 2 * M_PI * cycles * std::sin(angle) / width;
      const double phase = 2 * M_PI * unit(rng);
      for (int x = 0; x < width; ++x) {
        f.sin_x[w * width + x] = std::sin(kx * x);
        f.cos_x[w * width + x] = std::cos(kx * x);
      }
      for (int y = 0; y < height; ++y) {
        f.sin_y[w * height + y] = std::sin(ky * y + phase);
        f.cos_y[w * height + y] = std::cos(ky * y + phase);
      }
    }
    return f;
  };
  const Field brightness = make_field(), hue = make_field();
  auto value = [&](const Field& f, int x, int y) {
    double sum = 0;
    for (int w = 0; w < kWaves; ++w)
      sum += f.sin_x[w * width + x] * f.cos_y[w * height + y] +
             f.cos_x[w * width + x] * f.sin_y[w * height + y];
    return sum / std::sqrt(0.5 * kWaves);  // about unit standard deviation
  };
  cv::Mat screen(height, width, CV_8UC3);
  const double half_diagonal_sq = 0.25 * (double(width) * width + double(height) * height);
  for (int y = 0; y < height; ++y) {
    cv::Vec3b* row = screen.ptr<cv::Vec3b>(y);
    for (int x = 0; x < width; ++x) {
      const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / half_diagonal_sq;
      const double light =
          (1.0 - o.falloff * std::min(r2, 1.5)) * (1.0 + o.unevenness * value(brightness, x, y));
      const double shift = o.hue_shift * value(hue, x, y) * o.colour_bgr[1];
      const double c[3] = {o.colour_bgr[0] + shift, o.colour_bgr[1], o.colour_bgr[2] - shift};
      for (int k = 0; k < 3; ++k) row[x][k] = cv::saturate_cast<uchar>(light * std::max(c[k], 0.0));
    }
  }
  return screen;
}

cv::Mat NoisyGreenScreen(const GreenScreenOptions& o, const cv::Mat& screen, std::mt19937* rng) {
  if (o.noise_sigma <= 0) return screen.clone();
  cv::Mat noisy(screen.size(), CV_8UC3);
  std::normal_distribution<float> noise(0.f, static_cast<float>(o.noise_sigma));
  for (int y = 0; y < screen.rows; ++y) {
    const uchar* in = screen.ptr<uchar>(y);
    uchar* out = noisy.ptr<uchar>(y);
    for (int x = 0; x < screen.cols * 3; ++x)
      out[x] = cv::saturate_cast<uchar>(in[x] + noise(*rng));
  }
  return noisy;
}

void ApplyGreenSpill(const GreenScreenOptions& o, const cv::Mat& coverage, const cv::Mat& screen,
                     cv::Mat* image) {
  if (o.spill <= 0) return;
  if (image->type() != CV_8UC3 || screen.type() != CV_8UC3 || coverage.type() != CV_8U ||
      image->size() != coverage.size() || screen.size() != coverage.size())
    throw Error("ApplyGreenSpill: expected CV_8UC3 image and screen and a CV_8U coverage");
  cv::Mat inside = coverage != 0, distance;
  // Distance of each foreground pixel to the nearest background pixel (1 at the outline).
  cv::distanceTransform(inside, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const float reach = static_cast<float>(6.0 * o.spill_width_px);
  for (int y = 0; y < image->rows; ++y) {
    cv::Vec3b* row = image->ptr<cv::Vec3b>(y);
    const float* d = distance.ptr<float>(y);
    const cv::Vec3b* s = screen.ptr<cv::Vec3b>(y);
    for (int x = 0; x < image->cols; ++x) {
      if (d[x] <= 0 || d[x] > reach) continue;
      const float w = static_cast<float>(o.spill * std::exp(-(d[x] - 1.0) / o.spill_width_px));
      for (int k = 0; k < 3; ++k)
        row[x][k] = cv::saturate_cast<uchar>((1 - w) * row[x][k] + w * s[x][k]);
    }
  }
}

}  // namespace deepcap
