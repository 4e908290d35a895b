#include "io/skeletool_meshes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/text_file.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// As the original's Python writer emits it: a trailing space after the header and each value.
constexpr const char* kMeshes =
    "Skeletool Meshes file v2.1 \n"    // 1
    "10 1.0 2.0 3.0 4.5 5.5 -6.5 \n"   // 2
    "11 1.5 2.5 3.5 4.0 5.0 -6.0 \n";  // 3

std::string ParseError(const std::string& contents, int expected_vertices = -1) {
  try {
    ParseSkeletoolMeshes("seq.meshes", contents, expected_vertices);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

void ExpectSameSequence(const MeshSequence& a, const MeshSequence& b) {
  EXPECT_EQ(a.frame_ids, b.frame_ids);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t f = 0; f < a.frames.size(); ++f) EXPECT_EQ(a.frames[f], b.frames[f]);  // exact
}

TEST(SkeletoolMeshes, ParsesFrames) {
  const MeshSequence seq = ParseSkeletoolMeshes("seq.meshes", kMeshes);
  EXPECT_EQ(seq.frame_ids, (std::vector<int>{10, 11}));
  ASSERT_EQ(seq.frames.size(), 2u);
  ASSERT_EQ(seq.frames[0].size(), 2u);
  EXPECT_EQ(seq.frames[0][1], Eigen::Vector3d(4.5, 5.5, -6.5));
  EXPECT_EQ(seq.frames[1][0], Eigen::Vector3d(1.5, 2.5, 3.5));
  EXPECT_EQ(ParseSkeletoolMeshes("seq.meshes", kMeshes, 2).frames.size(), 2u);
  // Frame ids written from a float tensor ("12.0") are accepted.
  EXPECT_EQ(ParseSkeletoolMeshes("f", "Skeletool Meshes file v2.1\n12.0 1 2 3\n").frame_ids[0], 12);
}

TEST(SkeletoolMeshes, CrlfAndLfParseIdentically) {
  std::string crlf;
  for (char ch : std::string(kMeshes)) {
    if (ch == '\n') crlf += '\r';
    crlf += ch;
  }
  ExpectSameSequence(ParseSkeletoolMeshes("lf", kMeshes), ParseSkeletoolMeshes("crlf", crlf));
}

TEST(SkeletoolMeshes, RoundTripIsExact) {
  MeshSequence seq;
  seq.frame_ids = {0, 5, 9};
  for (int f = 0; f < 3; ++f) {
    std::vector<Eigen::Vector3d> frame;
    for (int v = 0; v < 100; ++v) {
      frame.emplace_back(v / 3.0 + f, -v * 0.1, 1e-7 * v * v + 1765.123456789);
    }
    seq.frames.push_back(frame);
  }
  const std::string path = testing::TempDir("skeletool_meshes") + "/seq.meshes";
  WriteSkeletoolMeshes(path, seq);
  ExpectSameSequence(seq, ReadSkeletoolMeshes(path, 100));
}

TEST(SkeletoolMeshes, WriterRefusesRaggedFrames) {
  const std::string path = testing::TempDir("skeletool_meshes_ragged") + "/seq.meshes";
  MeshSequence seq;
  seq.frame_ids = {0, 1};
  seq.frames = {{Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}, {Eigen::Vector3d::Zero()}};
  EXPECT_THROW(WriteSkeletoolMeshes(path, seq), Error);
  seq.frame_ids = {0};
  EXPECT_THROW(WriteSkeletoolMeshes(path, seq), Error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(SkeletoolMeshes, WrongHeader) {
  EXPECT_THAT(ParseError("Skeletool Meshes file v2.0\n0 1 2 3\n"),
              AllOf(HasSubstr("seq.meshes:1:"),
                    HasSubstr("expected header 'Skeletool Meshes file v2.1'"), HasSubstr("v2.0")));
}

TEST(SkeletoolMeshes, WrongVertexCount) {
  EXPECT_THAT(ParseError(std::string(kMeshes) + "12 1 2 3\n"),
              AllOf(HasSubstr("seq.meshes:4:"), HasSubstr("expected 2 vertices"),
                    HasSubstr("found '1 vertices'")));
  EXPECT_THAT(ParseError(kMeshes, 5514),
              AllOf(HasSubstr("seq.meshes:2:"), HasSubstr("expected 5514 vertices")));
  // A truncated line: coordinates that are not whole triples.
  EXPECT_THAT(ParseError(std::string(kMeshes) + "12 1 2 3 4 5\n"),
              AllOf(HasSubstr("seq.meshes:4:"), HasSubstr("x y z triples"),
                    HasSubstr("found '5 coordinates'")));
}

TEST(SkeletoolMeshes, BadNumber) {
  EXPECT_THAT(
      ParseError("Skeletool Meshes file v2.1\n0 1 2 3\n1 1 2 nan3\n"),
      AllOf(HasSubstr("seq.meshes:3:"), HasSubstr("vertex coordinate"), HasSubstr("'nan3'")));
  EXPECT_THAT(ParseError("Skeletool Meshes file v2.1\n0.5 1 2 3\n"),
              AllOf(HasSubstr("seq.meshes:2:"), HasSubstr("frame index")));
}

}  // namespace
}  // namespace deepcap
