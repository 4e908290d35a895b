#include "learn/loss_plot.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"

namespace deepcap {

void WriteLossPlot(const std::string& log_csv, const std::string& png) {
  std::ifstream in(log_csv);
  if (!in) throw Error(log_csv + ": cannot read");
  std::string line;
  std::getline(in, line);                       // header: iteration,loss_total,term...,lr,seconds
  std::vector<std::vector<double>> columns(3);  // loss_total and the first two terms
  std::vector<double> iterations;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::vector<double> values;
    for (std::string cell; std::getline(row, cell, ',');) values.push_back(std::atof(cell.c_str()));
    if (values.size() < 4) continue;
    iterations.push_back(values[0]);
    for (int c = 0; c < 3; ++c) columns[c].push_back(values[1 + c]);
  }
  const int width = 800, height = 500, margin = 60;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& column : columns)
    for (double v : column)
      if (v > 0) lo = std::min(lo, std::log10(v)), hi = std::max(hi, std::log10(v));
  if (iterations.size() >= 2 && hi > lo) {
    const double x0 = iterations.front(), x1 = std::max(iterations.back(), x0 + 1);
    const cv::Scalar colours[3] = {{0, 0, 0}, {200, 80, 0}, {0, 120, 220}};
    const char* names[3] = {"loss_total", "keypoint", "limit"};
    for (int c = 0; c < 3; ++c) {
      std::vector<cv::Point> points;
      for (size_t i = 0; i < iterations.size(); ++i) {
        if (!(columns[c][i] > 0)) continue;
        points.emplace_back(
            margin + static_cast<int>((iterations[i] - x0) / (x1 - x0) * (width - 2 * margin)),
            height - margin -
                static_cast<int>((std::log10(columns[c][i]) - lo) / (hi - lo) *
                                 (height - 2 * margin)));
      }
      cv::polylines(image, points, false, colours[c], c == 0 ? 2 : 1, cv::LINE_AA);
      cv::putText(image, names[c], {width - 200, 30 + 20 * c}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  colours[c], 1, cv::LINE_AA);
    }
    char label[64];
    std::snprintf(label, sizeof(label), "log10 loss %.2f .. %.2f, iterations %.0f .. %.0f", lo, hi,
                  x0, x1);
    cv::putText(image, label, {margin, height - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1,
                cv::LINE_AA);
  }
  cv::rectangle(image, {margin, margin}, {width - margin, height - margin}, {128, 128, 128});
  // Encoded as PNG whatever the name's extension (a caller may pick any name).
  std::vector<uchar> encoded;
  if (!cv::imencode(".png", image, encoded)) throw Error(png + ": cannot encode the plot");
  WriteStringAtomically(png, std::string(encoded.begin(), encoded.end()));
}

}  // namespace deepcap
