#include "learn/crop_cache.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "io/json_util.h"

namespace deepcap {

cv::Mat CropCache::Crop(int i) const {
  const size_t bytes = static_cast<size_t>(size) * size * 3;
  return cv::Mat(size, size, CV_8UC3, const_cast<unsigned char*>(bgr.data() + i * bytes));
}

CropCache BuildCropCache(const Sequence& sequence, const std::vector<int>& frames,
                         const std::vector<FrameObservations>& observations, int size,
                         double margin, const std::string& run_dir, std::ostream& progress,
                         bool use_masks) {
  CropCache cache;
  cache.size = size;
  for (size_t f = 0; f < frames.size(); ++f) {
    for (int c = 0; c < sequence.NumCameras(); ++c) {
      CropItem item;
      item.frame_index = static_cast<int>(f);
      item.frame = frames[f];
      item.camera = c;
      item.valid = CropAroundDetections(observations[f].keypoints[c], margin,
                                        kMinKeypointConfidence, &item.box);
      cache.items.push_back(item);
    }
  }
  const size_t bytes = static_cast<size_t>(size) * size * 3, n = cache.items.size();
  const std::string bin = run_dir + "/crops.bin", partial = bin + ".partial",
                    index = run_dir + "/crops.json";
  nlohmann::json description = {{"size", size},
                                {"margin", margin},
                                {"frames", frames},
                                {"cameras", sequence.info().cameras},
                                {"items", n}};
  if (!use_masks) description["masks"] = false;
  for (size_t i = 0; i < n; ++i)
    if (cache.items[i].valid) cache.valid.push_back(static_cast<int>(i));
  cache.bgr.resize(n * bytes);
  if (std::filesystem::exists(bin) && std::filesystem::exists(index) &&
      ReadJsonFile(index) == description && std::filesystem::file_size(bin) == n * bytes) {
    std::ifstream in(bin, std::ios::binary);
    in.read(reinterpret_cast<char*>(cache.bgr.data()), static_cast<std::streamsize>(n * bytes));
    if (!in) throw Error(bin + ": cannot read the crop cache");
    return cache;
  }
  // Resume: whole crops already in the partial file (its description must match).
  size_t done = 0;
  if (std::filesystem::exists(partial) && std::filesystem::exists(index) &&
      ReadJsonFile(index) == description) {
    done = std::min<size_t>(std::filesystem::file_size(partial) / bytes, n);
    std::ifstream in(partial, std::ios::binary);
    in.read(reinterpret_cast<char*>(cache.bgr.data()), static_cast<std::streamsize>(done * bytes));
    std::filesystem::resize_file(partial, done * bytes);
    if (done > 0) progress << "crops: resuming at " << done << "/" << n << "\n";
  } else {
    std::ofstream(partial, std::ios::binary | std::ios::trunc);
    WriteJsonFile(index, description);
  }
  std::ofstream out(partial, std::ios::binary | std::ios::app);
  const auto start = std::chrono::steady_clock::now();
  for (size_t i = done; i < n; ++i) {
    const CropItem& item = cache.items[i];
    cv::Mat crop = cache.Crop(static_cast<int>(i));
    if (item.valid) {
      CropImage(sequence.ReadImage(item.camera, item.frame),
                use_masks ? sequence.ReadMask(item.camera, item.frame) : cv::Mat(), item.box, size)
          .copyTo(crop);
    } else {
      crop.setTo(cv::Scalar::all(0));
    }
    out.write(reinterpret_cast<const char*>(crop.data), static_cast<std::streamsize>(bytes));
    if (!out) throw Error(partial + ": cannot write the crop cache (" + std::strerror(errno) + ")");
    const size_t made = i + 1 - done;
    if (made % 200 == 0 || i + 1 == n) {
      out.flush();
      const double elapsed = SecondsSince(start);
      progress << "crops: " << i + 1 << "/" << n << ", ETA "
               << static_cast<int>(elapsed / made * (n - i - 1)) << " s\n";
    }
  }
  out.close();  // what the last flush left, and a failing close (a full disk), are seen here
  if (out.fail())
    throw Error(partial + ": cannot write the crop cache (" + std::strerror(errno) + ")");
  RenameFile(partial, bin);
  return cache;
}

}  // namespace deepcap
