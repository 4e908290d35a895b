#include "io/frame_files.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/error.h"

namespace deepcap {
namespace fs = std::filesystem;
namespace {

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int FrameNumberFromFileName(const std::string& file_name) {
  std::string stem = fs::path(file_name).filename().string();
  const size_t dot = stem.find('.');
  if (dot != std::string::npos) stem = stem.substr(0, dot);
  // The last run of digits.
  size_t end = stem.size();
  while (end > 0 && !std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
  if (end == 0) return -1;
  size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
  const std::string digits = stem.substr(begin, end - begin);
  if (digits.size() > 9) return -1;  // beyond int
  return std::stoi(digits);
}

std::map<std::string, CameraFrameFiles> ScanCameraFolders(const std::string& dir,
                                                          const std::vector<std::string>& suffixes,
                                                          std::vector<UnusableFile>* unusable) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) throw Error(dir + ": expected a folder with one per camera");
  std::map<std::string, CameraFrameFiles> cameras;
  std::vector<fs::directory_entry> entries;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) entries.push_back(entry);
  std::sort(entries.begin(), entries.end());
  for (const fs::directory_entry& entry : entries) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory()) {
      unusable->push_back({entry.path().string(), "not in a camera folder"});
      continue;
    }
    CameraFrameFiles& files = cameras[name];
    std::vector<fs::path> paths;
    for (const fs::directory_entry& file : fs::directory_iterator(entry.path()))
      paths.push_back(file.path());
    std::sort(paths.begin(), paths.end());
    for (const fs::path& path : paths) {
      const std::string file_name = path.filename().string();
      const std::string lower = Lower(file_name);
      if (!fs::is_regular_file(path)) {
        files.unusable.push_back({path.string(), "not a regular file"});
        continue;
      }
      const bool known = std::any_of(suffixes.begin(), suffixes.end(), [&](const std::string& s) {
        return EndsWith(lower, Lower(s));
      });
      if (!known) {
        std::string expected;
        for (const std::string& s : suffixes) expected += (expected.empty() ? "" : ", ") + s;
        files.unusable.push_back({path.string(), "expected a name ending in " + expected});
        continue;
      }
      const int frame = FrameNumberFromFileName(file_name);
      if (frame < 0) {
        files.unusable.push_back({path.string(), "no frame number in the name"});
        continue;
      }
      const auto [it, inserted] = files.by_frame.emplace(frame, path.string());
      if (!inserted) {
        files.unusable.push_back(
            {path.string(), "frame " + std::to_string(frame) + " also in " + it->second});
      }
    }
  }
  return cameras;
}

}  // namespace deepcap
