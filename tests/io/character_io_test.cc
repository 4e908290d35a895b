#include "io/character_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "model/kinematics.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

// Ray-parity test along +x against every triangle: true when `p` is inside a closed mesh.
bool InsideMesh(const Mesh& mesh, const Eigen::Vector3d& p) {
  int crossings = 0;
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 1e-3, 2e-3).normalized();  // avoid edges
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[f[0]], b = mesh.vertices[f[1]], c = mesh.vertices[f[2]];
    const Eigen::Vector3d e1 = b - a, e2 = c - a, h = dir.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-12) continue;
    const Eigen::Vector3d s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = dir.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    if (e2.dot(q) / det > 0) ++crossings;
  }
  return crossings % 2 == 1;
}

double DistanceToVertices(const Mesh& mesh, const Eigen::Vector3d& p) {
  double best = 1e300;
  for (const Eigen::Vector3d& v : mesh.vertices) best = std::min(best, (v - p).norm());
  return best;
}

void ExpectLandmarksOnTemplate(const Character& character) {
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(character.skeleton, character.rest_dofs.data(), &world_from_joint);
  std::vector<Eigen::Vector3d> landmarks;
  LandmarkPositions(character.skeleton, character.landmarks, world_from_joint, &landmarks);
  ASSERT_EQ(character.landmarks.Size(), kNumDeepCapLandmarks);
  for (int m = 0; m < character.landmarks.Size(); ++m) {
    EXPECT_EQ(character.landmarks.landmarks[m].name, kDeepCapLandmarkNames[m]);
    const bool inside = InsideMesh(character.mesh, landmarks[m]);
    const double distance = DistanceToVertices(character.mesh, landmarks[m]);
    EXPECT_TRUE(inside || distance <= 30.0) << character.landmarks.landmarks[m].name << " is "
                                            << distance << " mm outside the template";
  }
  int eval14 = 0;
  for (const Landmark& l : character.landmarks.landmarks) eval14 += l.in_eval14;
  EXPECT_EQ(eval14, 14);
}

TEST(CharacterIo, LoadsTheDdcCharacter) {
  const std::string path = testing::DdcPath("ddc.character");
  DEEPCAP_REQUIRE_FILE(path);
  const Character c = LoadCharacter(path);
  EXPECT_EQ(c.mesh.NumVertices(), 5514);
  EXPECT_EQ(c.mesh.NumFaces(), 11024);
  EXPECT_TRUE(c.mesh.HasTexcoords());
  EXPECT_THAT(c.mesh.texture_path, HasSubstr("ddc.png"));
  EXPECT_EQ(c.skeleton.NumJoints(), 173);
  EXPECT_EQ(c.skeleton.NumDofs(), 107);
  EXPECT_EQ(c.skeleton.NumMarkers(), 97);
  EXPECT_EQ(c.skin.NumVertices(), 5514);
  EXPECT_EQ(c.skin.MaxInfluences(), 6);
  ASSERT_EQ(c.vertex_rigidity.size(), 5514u);
  const Eigen::AlignedBox3d box = c.mesh.Bounds();
  EXPECT_NEAR(box.min().y(), 1.0, 2.0);
  EXPECT_NEAR(box.max().y(), 1765.0, 2.0);
  ExpectLandmarksOnTemplate(c);
}

TEST(CharacterIo, DdcMarkersSitOnTheTemplateOnlyAsRestGlobalPositions) {
  const std::string path = testing::DdcPath("ddc.character");
  DEEPCAP_REQUIRE_FILE(path);
  auto mean_marker_distance = [](const Character& c) {
    std::vector<RigidTransformd> world_from_joint;
    ComputeWorldFromJoint(c.skeleton, c.rest_dofs.data(), &world_from_joint);
    std::vector<Eigen::Vector3d> markers;
    MarkerPositions(c.skeleton, world_from_joint, &markers);
    double total = 0;
    for (const Eigen::Vector3d& m : markers) total += DistanceToVertices(c.mesh, m);
    return total / markers.size();
  };
  CharacterOptions options;
  const double automatic = mean_marker_distance(LoadCharacter(path, options));
  options.marker_convention = MarkerConvention::kRestGlobal;
  const double global = mean_marker_distance(LoadCharacter(path, options));
  options.marker_convention = MarkerConvention::kParentLocal;
  const double local = mean_marker_distance(LoadCharacter(path, options));
  EXPECT_DOUBLE_EQ(automatic, global);
  EXPECT_LT(global, 40.0);
  EXPECT_GT(local, 2 * global);
}

TEST(CharacterIo, LoadsBcnEpilepticWithItsLandmarks) {
  const std::string path = testing::AssimpModelPath("X/BCN_Epileptic.X");
  DEEPCAP_REQUIRE_FILE(path);
  const Character c = LoadCharacter(path);
  EXPECT_EQ(c.skin.NumBones(), 54);
  ExpectLandmarksOnTemplate(c);
}

class CharacterFileTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  std::string dir_ = testing::TempDir("character_io");
};

TEST_F(CharacterFileTest, BadCharacterFilesNameFileLineAndExpectation) {
  try {
    LoadCharacter(Write("a.character", "not a character\n"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("a.character:1"));
    EXPECT_THAT(e.what(), HasSubstr("expected header"));
  }
  try {
    LoadCharacter(
        Write("b.character", "skeletool character file v1.0\nskeleton\n x.skeleton\nbogus\n"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("b.character:4"));
    EXPECT_THAT(e.what(), HasSubstr("'bogus'"));
  }
  try {
    LoadCharacter(Write("c.character", "skeletool character file v1.0\nskeleton\n"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.character:3"));
    EXPECT_THAT(e.what(), HasSubstr("a path after 'skeleton'"));
  }
  EXPECT_THROW(LoadCharacter(dir_ + "/missing.character"), Error);
}

// Mutation check: a .character naming a file that is not there was reported by the missing
// file's name alone ("PATH: cannot open file for reading"), without the .character or its line.
TEST_F(CharacterFileTest, MissingReferencedFileNamesTheCharacterLine) {
  Write("here.skeleton", "not read: the mesh is missing first\n");
  const std::string path = Write("d.character",
                                 "skeletool character file v1.0\nskeleton\n  here.skeleton\n"
                                 "mesh\n  gone.obj\nskin\n  here.skeleton\n");
  try {
    LoadCharacter(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ":5: expected a mesh file that exists (relative to the "
                                           ".character file), found 'gone.obj'"));
  }
  const std::string far = Write("e.character",
                                "skeletool character file v1.0\nskeleton\n  here.skeleton\n"
                                "mesh\n  here.skeleton\nskin\n  here.skeleton\npose\n  " +
                                    std::string(1000, '(') + "\n");
  try {
    LoadCharacter(far);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(far + ":9: expected a pose file that exists"));
    EXPECT_LT(std::string(e.what()).size(), far.size() + 200u);  // the name is cut short
  }
}

TEST_F(CharacterFileTest, SegmentationLabelsAndErrors) {
  const std::vector<double> r = ReadSegmentationRigidity(Write("s.txt", "0\n18\n9\n8\n"), 4);
  EXPECT_EQ(r, (std::vector<double>{10, 200, 15, 50}));
  try {
    ReadSegmentationRigidity(Write("bad.txt", "0\n42\n"), 2);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.txt:2"));
    EXPECT_THAT(e.what(), HasSubstr("a label in [0, 19]"));
  }
  EXPECT_THROW(ReadSegmentationRigidity(Write("short.txt", "0\n"), 2), Error);
  EXPECT_THROW(ReadSegmentationRigidity(Write("nan.txt", "0\nx\n"), 2), Error);
}

}  // namespace
}  // namespace deepcap
