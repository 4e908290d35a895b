#include "io/skeletool_meshes.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"
#include "io/skeletool_text.h"

namespace deepcap {
namespace {

constexpr const char* kHeader = "Skeletool Meshes file v2.1";

MeshSequence ParseMeshes(TextFile* file, int expected_vertices) {
  MeshSequence sequence;
  ExpectSkeletoolHeader(file, kHeader);
  std::vector<std::string_view> tokens;
  int num_vertices = expected_vertices;
  while (file->NextTokens(&tokens)) {
    const int numbers = static_cast<int>(tokens.size()) - 1;
    if (numbers % 3 != 0) {
      file->Fail("'frameId' followed by x y z triples", std::to_string(numbers) + " coordinates");
    }
    if (num_vertices < 0) num_vertices = numbers / 3;  // the first frame sets the count
    if (numbers / 3 != num_vertices) {
      file->Fail(std::to_string(num_vertices) + " vertices (x y z each) after the frame id",
                 std::to_string(numbers / 3) + " vertices");
    }
    sequence.frame_ids.push_back(ParseFrameIndex(*file, tokens[0]));
    if (sequence.frame_ids.back() < 0) file->Fail("a frame index >= 0", tokens[0]);
    std::vector<Eigen::Vector3d> frame(num_vertices);
    for (int v = 0; v < num_vertices; ++v) {
      for (int c = 0; c < 3; ++c) {
        frame[v][c] = file->ParseDouble(tokens[1 + 3 * v + c], "vertex coordinate");
      }
    }
    sequence.frames.push_back(std::move(frame));
  }
  return sequence;
}

}  // namespace

MeshSequence ReadSkeletoolMeshes(const std::string& path, int expected_vertices) {
  TextFile file(path);
  return ParseMeshes(&file, expected_vertices);
}

MeshSequence ParseSkeletoolMeshes(const std::string& name, std::string contents,
                                  int expected_vertices) {
  TextFile file(name, std::move(contents));
  return ParseMeshes(&file, expected_vertices);
}

void WriteSkeletoolMeshes(const std::string& path, const MeshSequence& sequence) {
  if (sequence.frame_ids.size() != sequence.frames.size()) {
    throw Error(path + ": cannot write meshes: " + std::to_string(sequence.frame_ids.size()) +
                " frame ids for " + std::to_string(sequence.frames.size()) + " frames");
  }
  std::string out = std::string(kHeader) + "\n";
  for (size_t f = 0; f < sequence.frames.size(); ++f) {
    const std::vector<Eigen::Vector3d>& frame = sequence.frames[f];
    if (frame.size() != sequence.frames[0].size()) {
      throw Error(path + ": cannot write meshes: frame " + std::to_string(f) + " has " +
                  std::to_string(frame.size()) + " vertices, frame 0 has " +
                  std::to_string(sequence.frames[0].size()));
    }
    out += std::to_string(sequence.frame_ids[f]);
    for (const Eigen::Vector3d& p : frame) {
      for (int c = 0; c < 3; ++c) {
        out += ' ';
        AppendDouble(&out, p[c]);
      }
    }
    out += '\n';
  }
  WriteStringAtomically(path, out);
}

}  // namespace deepcap
