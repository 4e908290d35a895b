// Per-camera folders of per-frame files, as capture tools write them (EasyMocap:
// images/<cam>/000800.jpg, openpose/<cam>/000800_keypoints.json, annots/<cam>/000800.json).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace deepcap {

// The frame number of a file name: the last run of digits in its stem, the name up to its first
// '.' ("000800.jpg", "000800_keypoints.json" and "cam01_000800.png" are 800: a camera prefix does
// not count). -1 when the stem has no digits or more than 9.
int FrameNumberFromFileName(const std::string& file_name);

struct UnusableFile {
  std::string path;
  std::string reason;
};

// The files of one camera folder, by frame number.
struct CameraFrameFiles {
  std::map<int, std::string> by_frame;  // frame number -> path
  std::vector<UnusableFile> unusable;   // no frame number, a duplicate number, another extension
};

// Scans `dir`/<camera>/ for regular files whose names end (case-insensitively) in one of
// `suffixes` (e.g. {".jpg", ".jpeg", ".png"} or {"_keypoints.json"}). Sub-folders are the
// cameras; files directly in `dir` are unusable. Throws Error naming `dir` when it is not a
// folder.
std::map<std::string, CameraFrameFiles> ScanCameraFolders(const std::string& dir,
                                                          const std::vector<std::string>& suffixes,
                                                          std::vector<UnusableFile>* unusable);

}  // namespace deepcap
