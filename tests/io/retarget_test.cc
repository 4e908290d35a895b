#include "io/retarget.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <sstream>

#include "core/error.h"
#include "io/assimp_character.h"
#include "io/character_io.h"
#include "model/kinematics.h"
#include "posed_joints.h"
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

  const std::vector<Eigen::Vector3d> rest = testing::PosedJoints(bcn.skeleton, bcn.rest_dofs);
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
    const std::vector<Eigen::Vector3d> target =
        testing::PosedJoints(bcn.skeleton, motion.frames[f]);
    const std::vector<Eigen::Vector3d> source =
        testing::PosedJoints(bvh.skeleton, bvh.motion.frames[motion.frame_ids[f]]);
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
       "bones[0]: {\"source\": NAME, \"target\": NAME"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteMap(c.dir, c.contents);
    const std::string error = ErrorOf([&] { ReadRetargetMap(path); });
    EXPECT_THAT(error, HasSubstr(path)) << c.dir;
    EXPECT_THAT(error, HasSubstr(c.expected)) << c.dir;
  }
}

// --- Conventions: small BVHs built here with each convention's joint names -----------------------

struct BvhJointSpec {
  std::string name, parent;  // parent "" for the root
  Eigen::Vector3d offset;    // BVH units (cm here), y up, facing +z, the subject's left at +x
};

// The Left* joints and their Right* mirror images (x negated): "{S}" becomes Left/Right, "{s}"
// L/R.
void AddSides(std::vector<BvhJointSpec>* joints, const std::vector<BvhJointSpec>& left) {
  for (const char* side : {"Left", "Right"}) {
    const bool right = side[0] == 'R';
    auto name = [&](std::string n) {
      for (const auto& [key, value] :
           {std::pair<std::string, std::string>{"{S}", side}, {"{s}", right ? "R" : "L"}}) {
        for (size_t at = n.find(key); at != std::string::npos; at = n.find(key))
          n.replace(at, key.size(), value);
      }
      return n;
    };
    for (const BvhJointSpec& j : left) {
      const Eigen::Vector3d offset(right ? -j.offset.x() : j.offset.x(), j.offset.y(),
                                   j.offset.z());
      joints->push_back({name(j.name), name(j.parent), offset});
    }
  }
}

std::vector<BvhJointSpec> CmuJoints() {
  std::vector<BvhJointSpec> j = {{"Hips", "", {0, 0, 0}},
                                 {"LowerBack", "Hips", {0, 0, 0}},
                                 {"Spine", "LowerBack", {0, 11.5, -1}},
                                 {"Spine1", "Spine", {0, 11.6, 0}},
                                 {"Neck", "Spine1", {0, 0, 0}},
                                 {"Neck1", "Neck", {0, 9.9, 1}},
                                 {"Head", "Neck1", {0, 9.9, -0.7}}};
  AddSides(&j, {{"{s}HipJoint", "Hips", {0, 0, 0}},
                {"{S}UpLeg", "{s}HipJoint", {7.7, -10, 4.7}},
                {"{S}Leg", "{S}UpLeg", {13.8, -38, 0}},
                {"{S}Foot", "{S}Leg", {14.5, -39.7, 0}},
                {"{S}ToeBase", "{S}Foot", {0.9, -2.4, 13}},
                {"{S}Shoulder", "Spine1", {0, 0, 0}},
                {"{S}Arm", "{S}Shoulder", {19, 6.8, -1.8}},
                {"{S}ForeArm", "{S}Arm", {28, 0, 0}},
                {"{S}Hand", "{S}ForeArm", {19.7, 0, 0}},
                {"{S}FingerBase", "{S}Hand", {0, 0, 0}},
                {"{s}Fingers", "{S}FingerBase", {4, 0, 0}},
                {"{s}Thumb", "{S}Hand", {0, 0, 0}}});
  return j;
}

std::vector<BvhJointSpec> ViconJoints() {
  std::vector<BvhJointSpec> j = {{"Hips", "", {0, 0, 0}},
                                 {"Ab", "Hips", {0, 8.3, 0}},
                                 {"Chest", "Ab", {0, 22.4, 0}},
                                 {"Neck", "Chest", {0, 22.4, 0}},
                                 {"Head", "Neck", {0, 11, 0}}};
  AddSides(&j, {{"{S}Collar", "Chest", {0, 22.4, 0}},
                {"{S}Shoulder", "{S}Collar", {20, 0, 0}},
                {"{S}Elbow", "{S}Shoulder", {25.6, 0, 0}},
                {"{S}Wrist", "{S}Elbow", {23.5, 0, 0}},
                {"{S}Hip", "Hips", {12, 0, 0}},
                {"{S}Knee", "{S}Hip", {0, -42.2, 0}},
                {"{S}Ankle", "{S}Knee", {0, -43.4, 0}},
                {"{S}Toes", "{S}Ankle", {0, -6.5, 15}}});
  return j;
}

std::vector<BvhJointSpec> MixamoJoints(const std::string& prefix, bool fingers) {
  std::vector<BvhJointSpec> j = {{"Hips", "", {0, 0, 0}},
                                 {"Spine", "Hips", {0, 10, 0}},
                                 {"Spine1", "Spine", {0, 12, 0}},
                                 {"Spine2", "Spine1", {0, 14, 0}},
                                 {"Neck", "Spine2", {0, 15, 0}},
                                 {"Head", "Neck", {0, 10, 0}},
                                 {"HeadTop_End", "Head", {0, 18, 0}}};
  std::vector<BvhJointSpec> left = {
      {"{S}Shoulder", "Spine2", {6, 12, 0}},  {"{S}Arm", "{S}Shoulder", {12, 0, 0}},
      {"{S}ForeArm", "{S}Arm", {26, 0, 0}},   {"{S}Hand", "{S}ForeArm", {25, 0, 0}},
      {"{S}UpLeg", "Hips", {9, -6, 0}},       {"{S}Leg", "{S}UpLeg", {0, -42, 0}},
      {"{S}Foot", "{S}Leg", {0, -40, 0}},     {"{S}ToeBase", "{S}Foot", {0, -7, 13}},
      {"{S}Toe_End", "{S}ToeBase", {0, 0, 6}}};
  if (fingers) {
    for (const char* finger : {"Thumb", "Index", "Middle", "Ring", "Pinky"}) {
      std::string parent = "{S}Hand";
      for (int k = 1; k <= 4; ++k) {
        const std::string name = std::string("{S}Hand") + finger + std::to_string(k);
        left.push_back({name, parent, Eigen::Vector3d(k == 1 ? 8 : 3, 0, 0)});
        parent = name;
      }
    }
  }
  AddSides(&j, left);
  for (BvhJointSpec& spec : j) {
    spec.name = prefix + spec.name;
    if (!spec.parent.empty()) spec.parent = prefix + spec.parent;
  }
  return j;
}

// BVH text of `joints` (children in the order given; leaves get an End Site) with `frames`
// frames: the root at (0, 100, 0), every rotation `motion(frame, channel)` degrees (0 without).
std::string BvhText(const std::vector<BvhJointSpec>& joints, int frames,
                    const std::function<double(int, int)>& motion = nullptr) {
  std::ostringstream out;
  int channels = 0;
  std::function<void(const BvhJointSpec&, int)> write = [&](const BvhJointSpec& joint, int depth) {
    const std::string indent(2 * depth, ' ');
    out << indent << (joint.parent.empty() ? "ROOT " : "JOINT ") << joint.name << "\n"
        << indent << "{\n"
        << indent << "  OFFSET " << joint.offset.x() << " " << joint.offset.y() << " "
        << joint.offset.z() << "\n";
    if (joint.parent.empty()) {
      out << indent << "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
      channels += 6;
    } else {
      out << indent << "  CHANNELS 3 Zrotation Xrotation Yrotation\n";
      channels += 3;
    }
    bool leaf = true;
    for (const BvhJointSpec& child : joints) {
      if (child.parent == joint.name) {
        write(child, depth + 1);
        leaf = false;
      }
    }
    if (leaf)
      out << indent << "  End Site\n"
          << indent << "  {\n"
          << indent << "    OFFSET 0 3 0\n"
          << indent << "  }\n";
    out << indent << "}\n";
  };
  out << "HIERARCHY\n";
  write(joints[0], 0);
  out << "MOTION\nFrames: " << frames << "\nFrame Time: 0.04\n";
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < channels; ++c) {
      const double value = c == 1 ? 100.0 : c < 3 ? 0.0 : (motion ? motion(f, c) : 0.0);
      out << value << (c + 1 < channels ? " " : "\n");
    }
  }
  return out.str();
}

std::string WriteBvh(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir(dir) + "/" + name + ".bvh";
  std::ofstream(path) << text;
  return path;
}

// The name of the convention SelectRetargetMap picks for a BVH, or the error.
std::string SelectedConvention(const std::string& path, const Character& target) {
  try {
    return SelectRetargetMap(ReadBvh(path), path, target, ShippedRetargetMaps()).convention;
  } catch (const Error& e) {
    return e.what();
  }
}

const Character* Ddc() {
  if (!std::filesystem::exists(testing::DdcPath("ddc.character"))) return nullptr;
  static const Character* character =
      new Character(LoadCharacter(testing::DdcPath("ddc.character")));
  return character;
}

TEST(RetargetConventionTest, PicksTheMapOfEachConventionForBothCharacters) {
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  const struct {
    const char* name;
    std::vector<BvhJointSpec> joints;
    const char* convention;
  } cases[] = {
      {"cmu", CmuJoints(), "cmu"},
      {"vicon", ViconJoints(), "vicon"},
      {"mixamo_prefixed", MixamoJoints("mixamorig:", true), "mixamo"},
      {"mixamo_plain", MixamoJoints("", false), "mixamo"},
      {"mixamo_other_prefix", MixamoJoints("Character1:", false), "mixamo"},
  };
  std::vector<const Character*> targets = {&Bcn()};
  if (Ddc()) {
    targets.push_back(Ddc());
  } else {
    std::printf("DDC character absent: checking BCN_Epileptic only\n");
  }
  for (const auto& c : cases) {
    const std::string path =
        WriteBvh(std::string("convention_") + c.name, c.name,
                 BvhText(c.joints, 3, [](int f, int ch) { return 10.0 * f * std::sin(0.7 * ch); }));
    for (const Character* target : targets) {
      EXPECT_EQ(SelectedConvention(path, *target), c.convention)
          << c.name << " -> " << target->source_path;
      // And the motion it gives: every frame, the root at the target's rest place in frame 0.
      std::string used;
      const Motion motion = RetargetBvhFile(path, *target, "", &used);
      EXPECT_THAT(used, HasSubstr(std::string(c.convention) + "_to_")) << c.name;
      const bool drops = std::string(c.convention) == "cmu";
      EXPECT_EQ(motion.NumFrames(), drops ? 2 : 3) << c.name;
      for (const Eigen::VectorXd& frame : motion.frames) EXPECT_TRUE(frame.allFinite()) << c.name;
    }
  }
}

TEST(RetargetConventionTest, UnknownConventionIsOneErrorNamingJointsAndMapsTried) {
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  std::vector<BvhJointSpec> joints = {{"pelvis", "", {0, 0, 0}},
                                      {"spine_01", "pelvis", {0, 10, 0}},
                                      {"head", "spine_01", {0, 50, 0}}};
  AddSides(&joints, {{"thigh_{s}", "pelvis", {9, -6, 0}}, {"calf_{s}", "thigh_{s}", {0, -42, 0}}});
  const std::string path = WriteBvh("convention_unknown", "unreal", BvhText(joints, 2));
  const std::string error = SelectedConvention(path, Bcn());
  EXPECT_THAT(error, HasSubstr(path));
  EXPECT_THAT(error, HasSubstr("unknown joint naming convention"));
  EXPECT_THAT(error, HasSubstr("pelvis, spine_01, head, thigh_L, calf_L"));
  for (const char* map : {"cmu_to_bcn_epileptic (lacks", "mixamo_to_bcn_epileptic (lacks Hips",
                          "vicon_to_bcn_epileptic (lacks Hips"}) {
    EXPECT_THAT(error, HasSubstr(map));
  }
  EXPECT_THAT(error, ::testing::Not(HasSubstr("_to_ddc")));  // maps of the other character
  EXPECT_THAT(error, HasSubstr("--retarget_map"));
  EXPECT_EQ(error.find('\n'), std::string::npos);
  // A joint named as a map's but with other joints missing is not "unknown": CMU's Hips here.
  joints[0].name = "Hips";
  for (BvhJointSpec& j : joints)
    if (j.parent == "pelvis") j.parent = "Hips";
  const std::string partial = WriteBvh("convention_partial", "partial", BvhText(joints, 2));
  EXPECT_THAT(SelectedConvention(partial, Bcn()), HasSubstr("its joints spine_01, head, thigh_L"));
  // The explicit map of the wrong convention names the file and the first missing joint.
  const std::string bvh_path = testing::AssimpModelPath("BVH/Boxing_Toes.bvh");
  DEEPCAP_REQUIRE_FILE(bvh_path);
  const std::string wrong = ErrorOf([&] { RetargetBvhFile(bvh_path, Bcn(), kMapPath); });
  EXPECT_THAT(wrong, HasSubstr("cmu_to_bcn_epileptic.json: bones["));
  EXPECT_THAT(wrong, HasSubstr("unknown source joint 'LeftUpLeg'"));
}

TEST(RetargetConventionTest, NamespacedNamesMatchOnlyWhenUnique) {
  std::vector<BvhJointSpec> joints = {{"a:Hips", "", {0, 0, 0}},
                                      {"a:Spine", "a:Hips", {0, 10, 0}},
                                      {"b:Spine", "a:Hips", {0, 10, 0}},
                                      {"Spine1", "a:Spine", {0, 10, 0}}};
  const Bvh bvh = ReadBvh(WriteBvh("convention_namespace", "ns", BvhText(joints, 1)));
  EXPECT_EQ(FindRetargetSourceJoint(bvh, "Hips"), 0);
  EXPECT_EQ(FindRetargetSourceJoint(bvh, "Spine1"), 2);  // exact names first
  EXPECT_EQ(FindRetargetSourceJoint(bvh, "pine1"), -1);  // only whole names after the ':'
  EXPECT_THAT(ErrorOf([&] { FindRetargetSourceJoint(bvh, "Spine"); }),
              HasSubstr("'Spine' is ambiguous: 'a:Spine' and 'b:Spine'"));
}

// CMU's 01_01 cut to its first `frames` frames, with its joints renamed to Mixamo's (prefixed)
// names where Mixamo has the joint and to names no map knows otherwise (`rename` false: the
// CMU names); returns the file's path.
std::string CutCmu(const std::string& cmu_path, const std::string& dir, bool rename_joints,
                   int frames) {
  std::ifstream in(cmu_path);
  std::stringstream text;
  text << in.rdbuf();
  const std::map<std::string, std::string> rename = {
      {"LowerBack", "Spine"},         {"Spine", "Spine1"},
      {"Spine1", "Spine2"},           {"Neck1", "Neck"},
      {"LeftFingerBase", "LeftHand"}, {"RightFingerBase", "RightHand"},
      {"LFingers", "LeftHandIndex1"}, {"RFingers", "RightHandIndex1"},
      {"LThumb", "LeftHandThumb1"},   {"RThumb", "RightHandThumb1"}};
  const std::set<std::string> same = {
      "Hips",       "Head",         "LeftShoulder", "LeftArm",     "LeftForeArm", "RightShoulder",
      "RightArm",   "RightForeArm", "LeftUpLeg",    "LeftLeg",     "LeftFoot",    "LeftToeBase",
      "RightUpLeg", "RightLeg",     "RightFoot",    "RightToeBase"};
  const std::regex joint_line(R"(^(\s*)(ROOT|JOINT)\s+(\S+)\s*$)");
  std::string line, out;
  std::istringstream lines(text.str());
  int frame_lines = -1;  // counts after "Frame Time:"
  while (std::getline(lines, line) && frame_lines < frames) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (frame_lines >= 0) ++frame_lines;
    if (line.rfind("Frames:", 0) == 0) line = "Frames: " + std::to_string(frames);
    if (line.rfind("Frame Time:", 0) == 0) frame_lines = 0;
    std::smatch m;
    if (rename_joints && std::regex_match(line, m, joint_line)) {
      const std::string name = m[3];
      const auto it = rename.find(name);
      const std::string renamed = it != rename.end() ? it->second
                                  : same.count(name) ? name
                                                     : "Cmu" + name;  // no Mixamo joint
      line = m[1].str() + m[2].str() + " mixamorig:" + renamed;
    }
    out += line + "\n";
  }
  const std::string path =
      testing::TempDir(dir) + (rename_joints ? "/01_01_mixamo_names.bvh" : "/01_01_cut.bvh");
  std::ofstream(path) << out;
  return path;
}

TEST(RetargetConventionTest, MixamoNamesGiveTheSameDofsAsCmuNamesOfTheSameMotion) {
  const std::string cmu_path = testing::AssimpModelPath("BVH/01_01.bvh");
  DEEPCAP_REQUIRE_FILE(cmu_path);
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  // 400 frames: the first jump.
  const std::string mixamo_path = CutCmu(cmu_path, "retarget_mixamo_names", true, 400);
  const std::string cut_path = CutCmu(cmu_path, "retarget_cmu_names", false, 400);
  const Bvh mixamo_bvh = ReadBvh(mixamo_path);
  const Bvh cmu_bvh = ReadBvh(cut_path);
  ASSERT_EQ(cmu_bvh.motion.NumFrames(), 400);
  std::vector<const Character*> targets = {&Bcn()};
  if (Ddc()) targets.push_back(Ddc());
  for (const Character* target : targets) {
    const RetargetMap mixamo =
        SelectRetargetMap(mixamo_bvh, mixamo_path, *target, ShippedRetargetMaps());
    ASSERT_EQ(mixamo.convention, "mixamo") << target->source_path;
    // Both maps restricted to the bones both drive (for BCN, all the Mixamo map drives; the DDC
    // map of Mixamo also drives the fingers CMU's has not), the CMU one with the Mixamo
    // convention's reference: only the names differ.
    const RetargetMap mixamo_resolved = ResolveOptionalBones(mixamo, mixamo_bvh);
    const RetargetMap cmu_full =
        SelectRetargetMap(cmu_bvh, cut_path, *target, ShippedRetargetMaps());
    ASSERT_EQ(cmu_full.convention, "cmu");
    std::set<std::string> in_cmu, common;
    for (const auto& pair : cmu_full.bones) in_cmu.insert(pair.second);
    for (const auto& pair : mixamo_resolved.bones)
      if (in_cmu.count(pair.second)) common.insert(pair.second);
    if (target == &Bcn()) EXPECT_EQ(common.size(), mixamo_resolved.bones.size());
    auto restricted = [&](const RetargetMap& map) {
      RetargetMap out = map;
      out.bones.clear();
      for (const auto& pair : map.bones)
        if (common.count(pair.second)) out.bones.push_back(pair);
      out.reference = mixamo.reference;
      out.drop_first_frame = mixamo.drop_first_frame;
      return out;
    };
    const RetargetMap cmu = restricted(cmu_full);
    ASSERT_EQ(cmu.bones.size(), common.size()) << target->source_path;
    const Motion from_mixamo = RetargetMotion(mixamo_bvh, *target, restricted(mixamo_resolved));
    const Motion from_cmu = RetargetMotion(cmu_bvh, *target, cmu);
    ASSERT_EQ(from_cmu.NumFrames(), from_mixamo.NumFrames());
    ASSERT_EQ(from_cmu.NumFrames(), cmu_bvh.motion.NumFrames());
    double difference = 0, range = 0;
    for (int f = 0; f < from_cmu.NumFrames(); ++f) {
      difference =
          std::max(difference, (from_cmu.frames[f] - from_mixamo.frames[f]).cwiseAbs().maxCoeff());
      range = std::max(range, (from_cmu.frames[f] - from_cmu.frames[0]).cwiseAbs().maxCoeff());
    }
    std::printf("%s: %zu bones, max DOF difference %.2e (DOFs move by up to %.2f)\n",
                target->source_path.c_str(), cmu.bones.size(), difference, range);
    EXPECT_LT(difference, 1e-9) << target->source_path;
    EXPECT_GT(range, 0.5);  // the motion is not trivially the rest pose
  }
}

// Boxing_Toes.bvh (a MotionBuilder/Vicon export, 3070 frames at 100 Hz) onto both characters, and
// CMU's 01_01 onto the DDC actor, with the map picked from the joint names: the target's bones
// point where the source's do.
struct CaptureCase {
  const char* bvh;
  const char* character;  // "bcn" or "ddc"
  const char* convention;
};

class RetargetCaptureTest : public ::testing::TestWithParam<CaptureCase> {};

TEST_P(RetargetCaptureTest, FollowsTheCaptureOnEachCharacter) {
  const CaptureCase& param = GetParam();
  const std::string bvh_path = testing::AssimpModelPath(std::string("BVH/") + param.bvh);
  DEEPCAP_REQUIRE_FILE(bvh_path);
  const bool ddc = std::string(param.character) == "ddc";
  if (ddc) {
    DEEPCAP_REQUIRE_FILE(testing::DdcPath("ddc.character"));
  } else {
    DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  }
  const Character& target = ddc ? *Ddc() : Bcn();
  const Bvh bvh = ReadBvh(bvh_path);
  const RetargetMap map = SelectRetargetMap(bvh, bvh_path, target, ShippedRetargetMaps());
  EXPECT_EQ(map.convention, param.convention);
  RetargetReport report;
  const auto start = std::chrono::steady_clock::now();
  const Motion motion = RetargetMotion(bvh, target, map, {}, &report);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const bool cmu = std::string(param.convention) == "cmu";
  ASSERT_EQ(motion.NumFrames(), bvh.motion.NumFrames() - (cmu ? 1 : 0));
  EXPECT_EQ(report.joint_solve, ddc);
  // Both stand facing +z at rest (the DDC actor's rest pose turns its -z skeleton round).
  EXPECT_EQ(report.facing_quarter_turns, 0);

  const RetargetMap& used = report.map;
  const int n = static_cast<int>(used.bones.size());
  std::vector<int> source_joint(n), target_joint(n);
  for (int i = 0; i < n; ++i) {
    source_joint[i] = bvh.bvh_joint_last[FindRetargetSourceJoint(bvh, used.bones[i].first)];
    target_joint[i] = target.skeleton.FindJoint(used.bones[i].second);
  }
  auto pair = [&](const std::string& a, const std::string& b) {
    for (int i = 0; i < n; ++i)
      if (used.bones[i].first == a || used.bones[i].first == b) return i;
    ADD_FAILURE() << a;
    return 0;
  };
  const int left_ankle = pair("LeftAnkle", "LeftFoot"),
            right_ankle = pair("RightAnkle", "RightFoot");
  const std::vector<Eigen::Vector3d> rest = testing::PosedJoints(target.skeleton, target.rest_dofs);
  double rest_floor = INFINITY;
  for (int j : target_joint) rest_floor = std::min(rest_floor, rest[j].y());
  std::map<std::string, double> worst;  // per bone, the largest direction error (deg)
  double sum = 0, agreement = 0, max_jump = 0;
  int jump_dof = 0;
  long count = 0;
  std::vector<double> floor_offsets;
  for (int f = 0; f < motion.NumFrames(); ++f) {
    const std::vector<Eigen::Vector3d> t = testing::PosedJoints(target.skeleton, motion.frames[f]);
    const std::vector<Eigen::Vector3d> s =
        testing::PosedJoints(bvh.skeleton, bvh.motion.frames[motion.frame_ids[f]]);
    for (int i = 0; i < n; ++i) {
      const int c = report.aim[i];
      if (c < 0) continue;
      const double error = AngleDegrees(s[source_joint[c]] - s[source_joint[i]],
                                        t[target_joint[c]] - t[target_joint[i]]);
      sum += error;
      ++count;
      double& w = worst[used.bones[i].first];
      w = std::max(w, error);
    }
    const Eigen::Vector3d source_offset =
        s[source_joint[left_ankle]] - s[source_joint[right_ankle]];
    const Eigen::Vector3d target_offset =
        t[target_joint[left_ankle]] - t[target_joint[right_ankle]];
    agreement += source_offset.normalized().dot(target_offset.normalized());
    double floor = INFINITY;
    for (int j : target_joint) floor = std::min(floor, t[j].y());
    floor_offsets.push_back(floor - rest_floor);
    if (f > 0) {
      Eigen::Index d;
      const double jump = (motion.frames[f] - motion.frames[f - 1]).cwiseAbs().maxCoeff(&d);
      if (jump > max_jump) {
        max_jump = jump;
        jump_dof = static_cast<int>(d);
      }
    }
  }
  std::sort(floor_offsets.begin(), floor_offsets.end());
  const double mean = sum / count, correlation = agreement / motion.NumFrames();
  const double median_floor = floor_offsets[floor_offsets.size() / 2];
  std::printf(
      "%s -> %s: %d frames in %.2f s, scale %.3f, bone direction error mean %.2f deg, rotation "
      "error mean %.2f max %.1f deg, left-right agreement %.3f, lowest joint above the rest floor "
      "median %.1f mm, max DOF jump %.3f (%s)\n",
      param.bvh, param.character, motion.NumFrames(), seconds, report.translation_scale, mean,
      report.mean_rotation_error_deg, report.max_rotation_error_deg, correlation, median_floor,
      max_jump, target.skeleton.dofs[jump_dof].name.c_str());
  for (const auto& [name, degrees] : worst)
    std::printf("  %s: worst %.1f deg\n", name.c_str(), degrees);
  EXPECT_GT(correlation, 0.95);
  EXPECT_LT(std::abs(median_floor), 80.0);
  EXPECT_LT(max_jump, 1.5);
  EXPECT_LT(mean, ddc ? 6.0 : 1e-6);
  EXPECT_GT(report.translation_scale, 0.8);
  EXPECT_LT(report.translation_scale, 1.25);
}

INSTANTIATE_TEST_SUITE_P(Captures, RetargetCaptureTest,
                         ::testing::Values(CaptureCase{"Boxing_Toes.bvh", "bcn", "vicon"},
                                           CaptureCase{"Boxing_Toes.bvh", "ddc", "vicon"},
                                           CaptureCase{"01_01.bvh", "ddc", "cmu"}),
                         // Readable names (ctest runs each by name): bcn_vicon, ddc_cmu, ...
                         [](const ::testing::TestParamInfo<CaptureCase>& info) {
                           return std::string(info.param.character) + "_" + info.param.convention;
                         });

TEST(RetargetConventionTest, SourceFacingAwayTurnsTheTargetToFaceLikeIt) {
  DEEPCAP_REQUIRE_FILE(testing::AssimpModelPath("X/BCN_Epileptic.X"));
  // Vicon's skeleton turned half round: it faces -z with its left at -x.
  std::vector<BvhJointSpec> joints = ViconJoints();
  for (BvhJointSpec& j : joints)
    j.offset = Eigen::Vector3d(-j.offset.x(), j.offset.y(), -j.offset.z());
  const std::string path =
      WriteBvh("convention_facing", "facing", BvhText(joints, 2, [](int f, int c) {
                 return f == 1 && c == 10 ? 30.0 : 0.0;  // Ab bends at frame 1
               }));
  const Bvh bvh = ReadBvh(path);
  RetargetReport report;
  const Motion motion = RetargetMotion(
      bvh, Bcn(), SelectRetargetMap(bvh, path, Bcn(), ShippedRetargetMaps()), {}, &report);
  EXPECT_EQ(report.facing_quarter_turns, 2);
  // The target turns with the source: the ankles' left-to-right and the bones' directions agree.
  const RetargetMap& map = report.map;
  for (int f = 0; f < motion.NumFrames(); ++f) {
    const std::vector<Eigen::Vector3d> t = testing::PosedJoints(Bcn().skeleton, motion.frames[f]);
    const std::vector<Eigen::Vector3d> s = testing::PosedJoints(bvh.skeleton, bvh.motion.frames[f]);
    auto at = [&](const std::string& name, bool source) {
      for (const auto& [a, b] : map.bones) {
        if (a == name)
          return source ? s[bvh.bvh_joint_last[FindRetargetSourceJoint(bvh, a)]]
                        : t[Bcn().skeleton.FindJoint(b)];
      }
      ADD_FAILURE() << name;
      return Eigen::Vector3d();
    };
    EXPECT_LT(AngleDegrees(at("LeftAnkle", true) - at("RightAnkle", true),
                           at("LeftAnkle", false) - at("RightAnkle", false)),
              0.5);  // (not 180)
    for (const char* bone : {"LeftKnee", "Chest", "LeftElbow"}) {
      const std::string child = std::string(bone) == "LeftKnee" ? "LeftAnkle"
                                : std::string(bone) == "Chest"  ? "Neck"
                                                                : "LeftWrist";
      EXPECT_LT(AngleDegrees(at(child, true) - at(bone, true), at(child, false) - at(bone, false)),
                1e-6)
          << bone << " frame " << f;
    }
  }
}

TEST(RetargetMapTest, ConventionKeysRoundTripAndAreChecked) {
  RetargetMap map;
  map.convention = "mixamo";
  map.source_root = "Hips";
  map.target_root = "B_Root_Pelvis_L";
  map.reference = RetargetReference::kZeroPose;
  map.drop_first_frame = false;
  map.bones = {{"Hips", "B_Root_Pelvis_L"}, {"LeftHandIndex1", "B_Finger1_Left"}};
  map.optional = {"LeftHandIndex1"};
  const std::string path = testing::TempDir("retarget_convention_round_trip") + "/map.json";
  WriteRetargetMap(path, map);
  const RetargetMap read = ReadRetargetMap(path);
  EXPECT_EQ(read.convention, "mixamo");
  EXPECT_EQ(read.reference, RetargetReference::kZeroPose);
  EXPECT_FALSE(read.drop_first_frame);
  EXPECT_EQ(read.optional, map.optional);
  EXPECT_EQ(read.bones, map.bones);
  const std::string bad_reference =
      WriteMap("retarget_bad_reference",
               R"({"source_root": "a", "target_root": "b", "reference": "t_pose", "bones": []})");
  EXPECT_THAT(ErrorOf([&] { ReadRetargetMap(bad_reference); }),
              HasSubstr("\"reference\": \"first_frame\" or \"zero_pose\""));
  // The shipped maps: each names its convention and fits one of the two characters.
  const std::vector<std::string> shipped = ShippedRetargetMaps();
  EXPECT_GE(shipped.size(), 6u);
  for (const std::string& file : shipped) {
    const RetargetMap m = ReadRetargetMap(file);
    EXPECT_TRUE(m.convention == "cmu" || m.convention == "vicon" || m.convention == "mixamo")
        << file;
    if (std::filesystem::exists(testing::AssimpModelPath("X/BCN_Epileptic.X")) &&
        file.find("_to_bcn_epileptic") != std::string::npos)
      EXPECT_TRUE(RetargetMapFitsTarget(m, Bcn())) << file;
    if (Ddc() && file.find("_to_ddc") != std::string::npos)
      EXPECT_TRUE(RetargetMapFitsTarget(m, *Ddc())) << file;
  }
}

}  // namespace
}  // namespace deepcap
