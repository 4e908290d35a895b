#include "io/retarget.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>

#include "core/error.h"
#include "io/assimp_character.h"
#include "model/kinematics.h"
#include "test_data.h"

namespace deepcap {
namespace {

using ::testing::HasSubstr;

const std::string kMapPath = testing::SourcePath("datasets/retarget/cmu_to_bcn_epileptic.json");

const Character& Bcn() {
  static const Character* character =
      new Character(ReadAssimpCharacter(testing::AssimpModelPath("X/BCN_Epileptic.X")));
  return *character;
}

std::vector<Eigen::Vector3d> Positions(const Skeleton& skeleton, const Eigen::VectorXd& dofs) {
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(skeleton, dofs.data(), &world_from_joint);
  std::vector<Eigen::Vector3d> positions;
  JointPositions(world_from_joint, &positions);
  return positions;
}

double AngleDegrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

class RetargetCmuTest : public ::testing::TestWithParam<const char*> {};

TEST_P(RetargetCmuTest, FollowsSourceBoneDirectionsWithTargetBoneLengths) {
  const std::string bvh_path = testing::AssimpModelPath(std::string("BVH/") + GetParam());
  DEEPCAP_REQUIRE_FILE(bvh_path);
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  const Bvh bvh = ReadBvh(bvh_path);
  const Character& bcn = Bcn();
  const RetargetMap map = ReadRetargetMap(kMapPath);

  RetargetReport report;
  const auto start = std::chrono::steady_clock::now();
  const Motion motion = RetargetMotion(bvh, bcn, map, {}, &report);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(motion.NumFrames(), bvh.motion.NumFrames() - 1);
  ASSERT_EQ(motion.NumDofs(), bcn.skeleton.NumDofs());
  EXPECT_NEAR(motion.fps, bvh.motion.fps, 1e-12);
  EXPECT_EQ(motion.frame_ids.front(), 1);

  const int n = static_cast<int>(map.bones.size());
  std::vector<int> source_joint(n), target_joint(n);
  for (int i = 0; i < n; ++i) {
    const auto it =
        std::find(bvh.bvh_joint_names.begin(), bvh.bvh_joint_names.end(), map.bones[i].first);
    source_joint[i] = bvh.bvh_joint_last[it - bvh.bvh_joint_names.begin()];
    target_joint[i] = bcn.skeleton.FindJoint(map.bones[i].second);
  }
  auto pair = [&](const std::string& source_name) {
    for (int i = 0; i < n; ++i)
      if (map.bones[i].first == source_name) return i;
    ADD_FAILURE() << source_name;
    return 0;
  };
  int aimed = 0;
  for (int i = 0; i < n; ++i) aimed += report.aim[i] >= 0;
  // Legs 3 + 3, LowerBack, Spine, Neck1, shoulders to hands 4 + 4 (CMU's Spine1, Neck and
  // LeftShoulder start where their children do, so they have no direction of their own).
  EXPECT_EQ(aimed, 17);
  EXPECT_EQ(report.aim[pair("LeftUpLeg")], pair("LeftLeg"));
  EXPECT_EQ(report.aim[pair("Spine1")], -1);
  // The rest alignments: small for the legs (both skeletons stand straight), large for the arms
  // (CMU's T-pose against BCN's hanging arms).
  auto alignment_degrees = [&](const std::string& name) {
    return Eigen::AngleAxisd(report.alignment[pair(name)]).angle() * 180.0 / M_PI;
  };
  for (const char* leg : {"LeftUpLeg", "LeftLeg", "RightUpLeg", "RightLeg"})
    EXPECT_LT(alignment_degrees(leg), 15.0) << leg;
  for (const char* arm : {"LeftArm", "RightArm", "LeftForeArm", "RightForeArm"})
    EXPECT_GT(alignment_degrees(arm), 50.0) << arm;
  std::printf("alignment angles (deg): LeftUpLeg %.1f LeftLeg %.1f LeftArm %.1f LeftForeArm %.1f\n",
              alignment_degrees("LeftUpLeg"), alignment_degrees("LeftLeg"),
              alignment_degrees("LeftArm"), alignment_degrees("LeftForeArm"));

  const std::vector<Eigen::Vector3d> rest = Positions(bcn.skeleton, bcn.rest_dofs);
  double sum = 0, max_error = 0, max_length_change = 0, max_jump = 0;
  long count = 0;
  // Left/right and facing: the ankles' left-minus-right offsets of source and target agree
  // (a mirrored map would still match bone directions exactly, by the alignments).
  double agreement = 0, norms_source = 0, norms_target = 0;
  const int left_ankle = pair("LeftFoot"), right_ankle = pair("RightFoot");
  // Root translation: the lowest mapped joint stays near the rest floor (BCN's toes).
  double rest_floor = INFINITY;
  for (int j : target_joint) rest_floor = std::min(rest_floor, rest[j].y());
  std::vector<double> floor_offsets;
  for (int f = 0; f < motion.NumFrames(); ++f) {
    const std::vector<Eigen::Vector3d> target = Positions(bcn.skeleton, motion.frames[f]);
    const std::vector<Eigen::Vector3d> source =
        Positions(bvh.skeleton, bvh.motion.frames[motion.frame_ids[f]]);
    for (int i = 0; i < n; ++i) {
      if (report.parent[i] >= 0) {
        const int p = target_joint[report.parent[i]];
        const double length = (target[target_joint[i]] - target[p]).norm();
        const double rest_length = (rest[target_joint[i]] - rest[p]).norm();
        max_length_change = std::max(max_length_change, std::abs(length - rest_length));
      }
      const int c = report.aim[i];
      if (c < 0) continue;
      const double error = AngleDegrees(source[source_joint[c]] - source[source_joint[i]],
                                        target[target_joint[c]] - target[target_joint[i]]);
      sum += error;
      max_error = std::max(max_error, error);
      ++count;
    }
    const Eigen::Vector3d source_offset =
        source[source_joint[left_ankle]] - source[source_joint[right_ankle]];
    const Eigen::Vector3d target_offset =
        target[target_joint[left_ankle]] - target[target_joint[right_ankle]];
    agreement += source_offset.dot(target_offset);
    double floor = INFINITY;
    for (int j : target_joint) floor = std::min(floor, target[j].y());
    floor_offsets.push_back(floor - rest_floor);
    norms_source += source_offset.squaredNorm();
    norms_target += target_offset.squaredNorm();
    if (f > 0)
      max_jump =
          std::max(max_jump, (motion.frames[f] - motion.frames[f - 1]).cwiseAbs().maxCoeff());
  }
  const double mean = sum / count;
  std::printf(
      "%s: %d frames in %.3f s, translation scale %.4f, direction error mean %.2e max %.2e"
      " deg, max bone length change %.2e mm, max DOF jump %.4f\n",
      GetParam(), motion.NumFrames(), seconds, report.translation_scale, mean, max_error,
      max_length_change, max_jump);
  const double correlation = agreement / std::sqrt(norms_source * norms_target);
  std::printf("left-right ankle offset correlation %.4f\n", correlation);
  EXPECT_GT(correlation, 0.9);
  std::sort(floor_offsets.begin(), floor_offsets.end());
  const double median_floor = floor_offsets[floor_offsets.size() / 2];
  std::printf("lowest joint above the rest floor: median %.1f mm, min %.1f mm\n", median_floor,
              floor_offsets.front());
  EXPECT_LT(std::abs(median_floor), 80.0);  // measured 38 (01_01), 46 (01_03)
  EXPECT_LT(max_length_change, 1e-6);
  EXPECT_LE(mean, 5.0);
  EXPECT_LT(max_jump, M_PI);
  // Hip height ratio of a 1.75 m character to CMU subject 1.
  EXPECT_GT(report.translation_scale, 0.9);
  EXPECT_LT(report.translation_scale, 1.3);
}

INSTANTIATE_TEST_SUITE_P(Cmu, RetargetCmuTest, ::testing::Values("01_01.bvh", "01_03.bvh"));

TEST(RetargetTest, FirstFrameReferenceGivesRestRotationsForUnalignedBones) {
  const std::string bvh_path = testing::AssimpModelPath("BVH/01_01.bvh");
  DEEPCAP_REQUIRE_FILE(bvh_path);
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  const Bvh bvh = ReadBvh(bvh_path);
  const Character& bcn = Bcn();
  RetargetOptions options;
  options.drop_first_frame = false;
  options.unwrap_euler = false;
  const Motion motion = RetargetMotion(bvh, bcn, ReadRetargetMap(kMapPath), options);
  ASSERT_EQ(motion.NumFrames(), bvh.motion.NumFrames());
  EXPECT_EQ(motion.frame_ids.front(), 0);
  // At the reference frame the root keeps its rest pose exactly (identity alignment, zero
  // displacement) and unmapped DOFs (the face, fingers 2-3) stay at rest in every frame.
  const Eigen::VectorXd& first = motion.frames[0];
  for (const char* name : {"root_tx", "root_ty", "root_tz", "B_Root_Pelvis_L_rx",
                           "B_Root_Pelvis_L_ry", "B_Root_Pelvis_L_rz"}) {
    const int d = bcn.skeleton.FindDof(name);
    ASSERT_GE(d, 0) << name;
    EXPECT_NEAR(first[d], bcn.rest_dofs[d], 1e-9) << name;
  }
  for (const char* name : {"B_Jaw_rx", "B_Finger2_Left_rz", "B_Eye_Right_ry"}) {
    const int d = bcn.skeleton.FindDof(name);
    ASSERT_GE(d, 0) << name;
    for (const Eigen::VectorXd& frame : motion.frames) EXPECT_EQ(frame[d], bcn.rest_dofs[d]);
  }
  // Without unwrapping, every angle is a principal ZYX solution.
  for (const Eigen::VectorXd& frame : motion.frames) {
    for (int d = 0; d < bcn.skeleton.NumDofs(); ++d) {
      if (bcn.skeleton.dofs[d].name.rfind("root_t", 0) == 0) continue;
      EXPECT_LE(std::abs(frame[d]), M_PI + 1e-12);
    }
  }
}

TEST(RetargetMapTest, RoundTrip) {
  RetargetMap map;
  map.source_root = "Hips";
  map.target_root = "B_Root_Pelvis_L";
  map.bones = {{"Hips", "B_Root_Pelvis_L"}, {"Left Up Leg", "B_Hip_Left"}};
  const std::string path = testing::TempDir("retarget_round_trip") + "/map.json";
  WriteRetargetMap(path, map);
  const RetargetMap read = ReadRetargetMap(path);
  EXPECT_EQ(read.source_root, map.source_root);
  EXPECT_EQ(read.target_root, map.target_root);
  EXPECT_EQ(read.bones, map.bones);
  EXPECT_EQ(read.path, path);
}

TEST(RetargetMapTest, ShippedMapIsValidForCmuAndBcn) {
  const std::string bvh_path = testing::AssimpModelPath("BVH/01_01.bvh");
  DEEPCAP_REQUIRE_FILE(bvh_path);
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  EXPECT_NO_THROW(ValidateRetargetMap(ReadRetargetMap(kMapPath), ReadBvh(bvh_path), Bcn()));
}

std::string WriteMap(const std::string& dir, const std::string& contents) {
  const std::string path = testing::TempDir(dir) + "/map.json";
  std::ofstream(path) << contents;
  return path;
}

TEST(RetargetMapTest, BadInputNamesFileAndProblem) {
  const std::string bvh_path = testing::AssimpModelPath("BVH/01_01.bvh");
  DEEPCAP_REQUIRE_FILE(bvh_path);
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  const Bvh bvh = ReadBvh(bvh_path);
  const std::string head = R"({"source_root": "Hips", "target_root": "B_Root_Pelvis_L", "bones": [
    {"source": "Hips", "target": "B_Root_Pelvis_L"},
)";
  struct Case {
    const char* dir;
    std::string bones;
    std::vector<std::string> expected;
  };
  const Case cases[] = {
      {"retarget_bad_target",
       R"({"source": "LeftUpLeg", "target": "B_Hip_Lfet"}]})",
       {"bones[1]", "unknown target bone 'B_Hip_Lfet'"}},
      {"retarget_bad_source",
       R"({"source": "LeftUpLge", "target": "B_Hip_Left"}]})",
       {"bones[1]", "unknown source joint 'LeftUpLge'"}},
      {"retarget_not_chain",
       R"({"source": "LeftUpLeg", "target": "root_ty"}]})",
       {"bones[1]", "'root_ty' is not a chain"}},
      {"retarget_twice",
       R"({"source": "LeftUpLeg", "target": "B_Root_Pelvis_L"}]})",
       {"bones[1]", "'B_Root_Pelvis_L' mapped twice"}},
  };
  for (const Case& c : cases) {
    const std::string path = WriteMap(c.dir, head + c.bones);
    const std::string error = ErrorOf([&] { RetargetMotion(bvh, Bcn(), ReadRetargetMap(path)); });
    EXPECT_THAT(error, HasSubstr(path)) << c.dir;
    for (const std::string& e : c.expected) EXPECT_THAT(error, HasSubstr(e)) << c.dir;
  }
  // Roots that are not a mapped pair.
  {
    const std::string path =
        WriteMap("retarget_no_root",
                 R"({"source_root": "Hips", "target_root": "B_Spine1", "bones": [
             {"source": "Hips", "target": "B_Root_Pelvis_L"}]})");
    const std::string error = ErrorOf([&] { RetargetMotion(bvh, Bcn(), ReadRetargetMap(path)); });
    EXPECT_THAT(error, HasSubstr(path));
    EXPECT_THAT(error, HasSubstr("'Hips' -> 'B_Spine1'"));
  }
}

TEST(RetargetMapTest, MalformedFiles) {
  struct Case {
    const char* dir;
    const char* contents;
    const char* expected;
  };
  const Case cases[] = {
      {"retarget_json", "{\"source_root\": \"Hips\",\n \"bones\": [}", ":2: expected valid JSON"},
      {"retarget_no_target_root", R"({"source_root": "Hips", "bones": []})", "\"target_root\""},
      {"retarget_no_bones", R"({"source_root": "Hips", "target_root": "X"})",
       "\"bones\": an array"},
      {"retarget_bone_shape", R"({"source_root": "a", "target_root": "b", "bones": [["a", "b"]]})",
       "bones[0]: {\"source\": NAME, \"target\": NAME}"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteMap(c.dir, c.contents);
    const std::string error = ErrorOf([&] { ReadRetargetMap(path); });
    EXPECT_THAT(error, HasSubstr(path)) << c.dir;
    EXPECT_THAT(error, HasSubstr(c.expected)) << c.dir;
  }
}

}  // namespace
}  // namespace deepcap
