#include "io/skeletool_skeleton.h"

#include <cmath>
#include <limits>
#include <unordered_map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"
#include "io/skeletool_text.h"

namespace deepcap {
namespace {

constexpr const char* kHeader = "Skeletool Skeleton Definition V1.0";

// An axis within a few ulps of unit length is kept as written, so that writing and reading back
// a normalised axis is exact (normalising twice can move the last bit).
constexpr double kUnitTolerance = 4 * std::numeric_limits<double>::epsilon();

std::string Ordinal(int index, int count) {
  return std::to_string(index + 1) + " of " + std::to_string(count);
}

Eigen::Vector3d ParseVector(const TextFile& file, const std::vector<std::string_view>& tokens,
                            size_t first, const char* what) {
  return Eigen::Vector3d(file.ParseDouble(tokens[first], what),
                         file.ParseDouble(tokens[first + 1], what),
                         file.ParseDouble(tokens[first + 2], what));
}

void ReadJoints(TextFile* file, Skeleton* skeleton) {
  std::vector<std::string_view> tokens;
  file->RequireTokens(&tokens, "'joints: N'");
  const int count = ParseSkeletoolCount(*file, tokens, "joints:");

  // Parents may be listed after their children in the original's files; resolve them after all
  // joints are read so that the error can say which case it is.
  std::vector<std::string> parent_names;
  std::vector<int> lines;
  std::unordered_map<std::string, int> index_of;
  for (int j = 0; j < count; ++j) {
    const std::string what = "joint " + Ordinal(j, count) +
                             " as 'name revolute|prismatic parent|none ox oy oz ax ay az scale'";
    file->RequireTokens(&tokens, what);
    if (tokens.size() != 10) file->Fail(what + " (10 fields)", JoinTokens(tokens));
    Joint joint;
    joint.name = std::string(tokens[0]);
    if (tokens[1] == "revolute") {
      joint.type = JointType::kRevolute;
    } else if (tokens[1] == "prismatic") {
      joint.type = JointType::kPrismatic;
    } else {
      file->Fail("joint type 'revolute' or 'prismatic'", tokens[1]);
    }
    joint.offset = ParseVector(*file, tokens, 3, "joint offset");
    Eigen::Vector3d axis = ParseVector(*file, tokens, 6, "joint axis");
    joint.scale = file->ParseDouble(tokens[9], "joint scale");

    const double norm = axis.norm();
    if (!(norm > 0) || !std::isfinite(norm)) {
      file->Fail("a non-zero, finite joint axis", JoinTokens(tokens, 6).substr(0, 40));
    }
    if (joint.type == JointType::kRevolute) {
      if (std::abs(norm - 1.0) > kUnitTolerance) axis /= norm;
    } else if (std::abs(norm - 1.0) > 1e-6) {
      // The original moves a prismatic joint by value * axis without normalising; the model keeps
      // axes unit, so a scaled prismatic axis cannot be represented faithfully.
      file->Fail("a unit axis for prismatic joint '" + joint.name + "'",
                 JoinTokens({tokens[6], tokens[7], tokens[8]}));
    }
    joint.axis = axis;

    if (!index_of.emplace(joint.name, j).second) {
      file->Fail("a joint name not used by an earlier joint", joint.name);
    }
    parent_names.emplace_back(tokens[2]);
    lines.push_back(file->line_number());
    skeleton->joints.push_back(std::move(joint));
  }

  for (int j = 0; j < count; ++j) {
    Joint& joint = skeleton->joints[j];
    if (parent_names[j] == "none") continue;
    const auto it = index_of.find(parent_names[j]);
    if (it == index_of.end()) {
      ThrowFileError(file->name(), lines[j],
                     "parent of joint '" + joint.name + "' to be 'none' or an exact joint name",
                     parent_names[j]);
    }
    if (it->second >= j) {
      ThrowFileError(file->name(), lines[j],
                     "parent of joint '" + joint.name + "' to be listed before it",
                     parent_names[j]);
    }
    joint.parent = it->second;
  }
}

void ReadMarkers(TextFile* file, Skeleton* skeleton) {
  std::vector<std::string_view> tokens;
  file->RequireTokens(&tokens, "'markers: M'");
  const int count = ParseSkeletoolCount(*file, tokens, "markers:");
  for (int m = 0; m < count; ++m) {
    const std::string what =
        "marker " + Ordinal(m, count) + " as 'name joint point ox oy oz [size [r g b]]'";
    file->RequireTokens(&tokens, what);
    if (tokens.size() != 6 && tokens.size() != 7 && tokens.size() != 10) {
      file->Fail(what + " (6, 7 or 10 fields)", JoinTokens(tokens));
    }
    if (tokens[2] != "point") file->Fail("marker type 'point'", tokens[2]);
    Marker marker;
    marker.name = std::string(tokens[0]);
    // Like DOFs, markers name joints by the original's first-prefix rule after an exact match.
    marker.joint = skeleton->ResolveJoint(std::string(tokens[1]), /*last_match=*/false);
    if (marker.joint < 0) {
      file->Fail("a joint name (or the start of one) for marker '" + marker.name + "'", tokens[1]);
    }
    marker.offset = ParseVector(*file, tokens, 3, "marker offset");
    if (tokens.size() >= 7) marker.size = file->ParseDouble(tokens[6], "marker size");
    if (tokens.size() == 10) marker.color = ParseVector(*file, tokens, 7, "marker colour");
    skeleton->markers.push_back(std::move(marker));
  }
}

// Bone-length symmetry groups: `name n` then n lines of one joint name. The model has no use for
// them (DeepCap keeps the template's bone lengths), so they are checked and dropped.
void SkipScalingJoints(TextFile* file) {
  std::vector<std::string_view> tokens;
  file->RequireTokens(&tokens, "'scaling joints: S'");
  const int count = ParseSkeletoolCount(*file, tokens, "scaling joints:");
  for (int s = 0; s < count; ++s) {
    const std::string what = "scaling group " + Ordinal(s, count) + " as 'name n'";
    file->RequireTokens(&tokens, what);
    int members;
    if (tokens.size() != 2 || !ParseInt(tokens[1], &members) || members < 0) {
      file->Fail(what, JoinTokens(tokens));
    }
    for (int k = 0; k < members; ++k) {
      file->RequireTokens(&tokens, "a joint name in the scaling group");
      if (tokens.size() != 1) file->Fail("one joint name in the scaling group", JoinTokens(tokens));
    }
  }
}

void ReadDofs(TextFile* file, Skeleton* skeleton) {
  std::vector<std::string_view> tokens;
  file->RequireTokens(&tokens, "'dofs: D'");
  const int count = ParseSkeletoolCount(*file, tokens, "dofs:");
  for (int d = 0; d < count; ++d) {
    const std::string what = "DOF " + Ordinal(d, count) + " as 'name k'";
    file->RequireTokens(&tokens, what);
    int num_joints;
    if (tokens.size() != 2) file->Fail(what, JoinTokens(tokens));
    if (!ParseInt(tokens[1], &num_joints) || num_joints < 0) {
      file->Fail(what + " with a joint count k >= 0", tokens[1]);
    }
    Dof dof;
    dof.name = std::string(tokens[0]);

    file->RequireTokens(&tokens, "'limits LOWER UPPER' or 'nolimits' for DOF '" + dof.name + "'");
    if (tokens.size() == 3 && tokens[0] == "limits") {
      dof.has_limits = true;
      dof.lower = file->ParseDouble(tokens[1], "lower DOF limit");
      dof.upper = file->ParseDouble(tokens[2], "upper DOF limit");
    } else if (!(tokens.size() == 1 && tokens[0] == "nolimits")) {
      file->Fail("'limits LOWER UPPER' or 'nolimits' for DOF '" + dof.name + "'",
                 JoinTokens(tokens));
    }

    for (int k = 0; k < num_joints; ++k) {
      const std::string joint_what =
          "joint " + Ordinal(k, num_joints) + " of DOF '" + dof.name + "' as 'jointName weight'";
      file->RequireTokens(&tokens, joint_what);
      if (tokens.size() != 2) file->Fail(joint_what, JoinTokens(tokens));
      DofJoint dj;
      // Exact names first: the original's first-prefix rule alone miswires ten finger DOFs of the
      // sample ("LeftHandIndex1" would drive LeftHandIndex1_tz).
      dj.joint = skeleton->ResolveJoint(std::string(tokens[0]), /*last_match=*/false);
      if (dj.joint < 0) {
        file->Fail("a joint name (or the start of one) for DOF '" + dof.name + "'", tokens[0]);
      }
      dj.weight = file->ParseDouble(tokens[1], "DOF weight");
      dof.joints.push_back(dj);
    }
    skeleton->dofs.push_back(std::move(dof));
  }
}

Skeleton ParseSkeleton(TextFile* file) {
  Skeleton skeleton;
  ExpectSkeletoolHeader(file, kHeader);
  ReadJoints(file, &skeleton);
  ReadMarkers(file, &skeleton);
  SkipScalingJoints(file);
  ReadDofs(file, &skeleton);

  // Optional trailer. The original reader stops after the DOFs and the layout of texture entries
  // is not documented, so whatever follows the count is left unread.
  std::vector<std::string_view> tokens;
  if (file->NextTokens(&tokens)) {
    if (!TokensStartWith(tokens, "textureEntries:")) {
      file->Fail("'textureEntries: T' or the end of the file", JoinTokens(tokens));
    }
    ParseSkeletoolCount(*file, tokens, "textureEntries:");
  }

  try {
    skeleton.Finalize();
  } catch (const Error& e) {
    throw Error(file->name() + ": " + PrintableExcerpt(e.what(), 300));
  }
  return skeleton;
}

const char* TypeName(JointType type) {
  return type == JointType::kRevolute ? "revolute" : "prismatic";
}

void AppendVector(std::string* out, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) {
    *out += ' ';
    AppendDouble(out, v[i]);
  }
}

}  // namespace

Skeleton ReadSkeletoolSkeleton(const std::string& path) {
  TextFile file(path);
  return ParseSkeleton(&file);
}

Skeleton ParseSkeletoolSkeleton(const std::string& name, std::string contents) {
  TextFile file(name, std::move(contents));
  return ParseSkeleton(&file);
}

void WriteSkeletoolSkeleton(const std::string& path, const Skeleton& skeleton) {
  try {
    skeleton.Validate();
  } catch (const Error& e) {
    throw Error(path + ": cannot write skeleton: " + e.what());
  }
  std::string out = std::string(kHeader) + "\n";
  out += "joints: " + std::to_string(skeleton.NumJoints()) + "\n";
  for (const Joint& joint : skeleton.joints) {
    CheckWritableName(path, "joint", joint.name);
    if (!joint.orientation.isIdentity(0.0)) {
      throw Error(path + ": cannot write joint '" + joint.name +
                  "': the Skeletool format has no fixed joint orientations");
    }
    out += "  " + joint.name + ' ' + TypeName(joint.type) + ' ' +
           (joint.parent < 0 ? std::string("none") : skeleton.joints[joint.parent].name);
    AppendVector(&out, joint.offset);
    AppendVector(&out, joint.axis);
    out += ' ';
    AppendDouble(&out, joint.scale);
    out += '\n';
  }
  out += "markers: " + std::to_string(skeleton.NumMarkers()) + "\n";
  for (const Marker& marker : skeleton.markers) {
    CheckWritableName(path, "marker", marker.name);
    out += "  " + marker.name + ' ' + skeleton.joints[marker.joint].name + " point";
    AppendVector(&out, marker.offset);
    out += ' ';
    AppendDouble(&out, marker.size);
    AppendVector(&out, marker.color);
    out += '\n';
  }
  out += "scaling joints: 0\n";
  out += "dofs: " + std::to_string(skeleton.NumDofs()) + "\n";
  for (const Dof& dof : skeleton.dofs) {
    CheckWritableName(path, "DOF", dof.name);
    out += "  " + dof.name + ' ' + std::to_string(dof.joints.size()) + '\n';
    if (dof.has_limits) {
      out += "      limits ";
      AppendDouble(&out, dof.lower);
      out += ' ';
      AppendDouble(&out, dof.upper);
      out += '\n';
    } else {
      out += "      nolimits\n";
    }
    for (const DofJoint& dj : dof.joints) {
      // Exact names resolve first on reading, so the written name maps back to this joint.
      out += "      " + skeleton.joints[dj.joint].name + ' ';
      AppendDouble(&out, dj.weight);
      out += '\n';
    }
  }
  out += "textureEntries: 0\n";
  WriteStringAtomically(path, out);
}

}  // namespace deepcap
