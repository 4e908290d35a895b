#include "io/easymocap_folder.h"

#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"
#include "io/opencv_cameras.h"

namespace deepcap {
namespace fs = std::filesystem;
namespace {

void Place(const std::string& source, const std::string& target, bool copy) {
  if (!fs::exists(source)) throw Error(source + ": expected the sequence's file, file not found");
  if (copy) {
    // Read and written by our writer, not fs::copy_file: its sendfile reports a full disk as
    // "Input/output error" and leaves the part it copied.
    WriteStringAtomically(target, ReadFileToString(source));
    return;
  }
  const std::string temporary = TemporaryPathFor(target);
  std::error_code error;
  fs::create_symlink(fs::absolute(source).lexically_normal(), temporary, error);
  if (error) throw Error(target + ": cannot write (" + error.message() + ")");
  RenameFile(temporary, target);
}

std::string FramePath(const std::string& out, const char* folder, const std::string& camera,
                      int frame, const char* suffix) {
  char name[40];
  std::snprintf(name, sizeof(name), "%06d%s", frame, suffix);
  const fs::path dir = fs::path(out) / folder / camera;
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw Error(dir.string() + ": cannot create the folder (" + error.message() + ")");
  return (dir / name).string();
}

}  // namespace

void WriteEasyMocapFolder(const Sequence& sequence, const std::string& out,
                          const EasyMocapFolderOptions& options) {
  for (int c = 0; c < sequence.NumCameras(); ++c) {
    const std::string& camera = sequence.rig().cameras[c].name;
    for (int frame : sequence.info().frames) {
      Place(sequence.ImagePath(c, frame), FramePath(out, "images", camera, frame, ".jpg"),
            options.copy_images);
      // Keypoints are small: always copied, so the folder stands alone.
      Place(sequence.KeypointsPath(c, frame),
            FramePath(out, "openpose", camera, frame, "_keypoints.json"), /*copy=*/true);
      if (options.masks) {
        Place(sequence.MaskPath(c, frame), FramePath(out, "mask", camera, frame, ".png"),
              /*copy=*/true);
      }
    }
  }
  WriteOpenCvCameras((fs::path(out) / "intri.yml").string(), (fs::path(out) / "extri.yml").string(),
                     sequence.rig());
}

}  // namespace deepcap
