#include "io/bvh.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/text_file.h"
#include "io/skeletool_motion.h"  // kMaxMotionDofValue

namespace deepcap {
namespace {

enum class Channel { kXpos, kYpos, kZpos, kXrot, kYrot, kZrot };

bool IsPosition(Channel c) {
  return c == Channel::kXpos || c == Channel::kYpos || c == Channel::kZpos;
}

struct BvhNode {
  std::string name;
  int parent = -1;                                   // index into the node list
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // BVH units
  std::vector<Channel> channels;
  bool end_site = false;
};

// Tokens of a text file with the line each came from, so errors point at the right line.
class TokenStream {
 public:
  explicit TokenStream(TextFile* file) : file_(file) {}

  bool AtEnd() {
    Fill();
    return i_ >= tokens_.size();
  }
  std::string_view Next(const std::string& what) {
    Fill();
    if (i_ >= tokens_.size()) Fail(what + " (file ends early)");
    return tokens_[i_++];
  }
  void Expect(std::string_view keyword) {
    const std::string_view token = Next("'" + std::string(keyword) + "'");
    if (token != keyword) Fail("'" + std::string(keyword) + "'", token);
  }
  double NextDouble(const char* what) { return file_->ParseDouble(Next(what), what); }
  int NextInt(const char* what) { return file_->ParseInt(Next(what), what); }
  // The remaining tokens of the current line up to a '{', joined by single spaces (BVH joint
  // names may contain spaces).
  std::string RestOfLine() {
    std::string rest;
    while (i_ < tokens_.size() && tokens_[i_] != "{") {
      if (!rest.empty()) rest += ' ';
      rest += std::string(tokens_[i_++]);
    }
    return rest;
  }
  // True when the current line has no more tokens.
  bool LineDone() const { return i_ >= tokens_.size(); }
  // Discards the rest of the current line, so the next token comes from a fresh line.
  void EndLine() { i_ = tokens_.size(); }

  [[noreturn]] void Fail(const std::string& expected, std::string_view found = {}) const {
    file_->Fail(expected, found);
  }

 private:
  void Fill() {
    while (i_ >= tokens_.size()) {
      i_ = 0;
      if (!file_->NextTokens(&tokens_)) return;
    }
  }

  TextFile* file_;
  std::vector<std::string_view> tokens_;
  size_t i_ = 0;
};

Channel ParseChannel(TokenStream* in) {
  const std::string_view token = in->Next("a channel name");
  static const std::pair<const char*, Channel> kNames[] = {
      {"Xposition", Channel::kXpos}, {"Yposition", Channel::kYpos}, {"Zposition", Channel::kZpos},
      {"Xrotation", Channel::kXrot}, {"Yrotation", Channel::kYrot}, {"Zrotation", Channel::kZrot}};
  for (const auto& [name, channel] : kNames) {
    if (token == name) return channel;
  }
  in->Fail("a channel name (Xposition ... Zrotation)", token);
}

// Parses "{ OFFSET ... [CHANNELS ...] (JOINT ...)* [End Site {...}] }" after a joint's name.
void ParseJointBody(TokenStream* in, int node_index, int depth, std::vector<BvhNode>* nodes) {
  // Bounded recursion: a malformed file must not overflow the stack.
  constexpr int kMaxDepth = 256;
  if (depth > kMaxDepth) in->Fail("joints nested at most " + std::to_string(kMaxDepth) + " deep");
  in->Expect("{");
  in->Expect("OFFSET");
  Eigen::Vector3d offset;
  for (int k = 0; k < 3; ++k) offset[k] = in->NextDouble("an OFFSET value");
  (*nodes)[node_index].offset = offset;
  if ((*nodes)[node_index].end_site) {
    in->Expect("}");
    return;
  }
  std::string_view token = in->Next("CHANNELS, JOINT, End Site or '}'");
  if (token == "CHANNELS") {
    const int count = in->NextInt("a channel count");
    if (count < 0 || count > 6) in->Fail("a channel count from 0 to 6", std::to_string(count));
    std::vector<Channel> channels;
    for (int c = 0; c < count; ++c) {
      const Channel channel = ParseChannel(in);
      if (std::find(channels.begin(), channels.end(), channel) != channels.end())
        in->Fail("each channel at most once per joint");
      channels.push_back(channel);
    }
    (*nodes)[node_index].channels = channels;
    token = in->Next("JOINT, End Site or '}'");
  }
  while (token != "}") {
    if (token == "JOINT") {
      BvhNode child;
      child.name = in->RestOfLine();
      if (child.name.empty()) in->Fail("a joint name after JOINT");
      child.parent = node_index;
      nodes->push_back(child);
      ParseJointBody(in, static_cast<int>(nodes->size()) - 1, depth + 1, nodes);
    } else if (token == "End") {
      in->Expect("Site");
      BvhNode child;
      child.name = (*nodes)[node_index].name + "_End";
      child.parent = node_index;
      child.end_site = true;
      nodes->push_back(child);
      ParseJointBody(in, static_cast<int>(nodes->size()) - 1, depth + 1, nodes);
    } else {
      in->Fail("JOINT, End Site or '}'", token);
    }
    token = in->Next("JOINT, End Site or '}'");
  }
}

// Largest extent of the bounding box of the rest skeleton (offsets only), in BVH units.
double RestHeight(const std::vector<BvhNode>& nodes) {
  std::vector<Eigen::Vector3d> positions(nodes.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (size_t i = 0; i < nodes.size(); ++i) {
    positions[i] = nodes[i].offset;
    if (nodes[i].parent >= 0) positions[i] += positions[nodes[i].parent];
    lo = lo.cwiseMin(positions[i]);
    hi = hi.cwiseMax(positions[i]);
  }
  return (hi - lo).maxCoeff();
}

}  // namespace

double GuessBvhMillimetresPerUnit(double rest_height_units) {
  // The candidate unit that makes the skeleton closest (in ratio) to 1.7 m: metres, CMU
  // (1/0.45 inch), centimetres, millimetres. The rest skeleton's box is a little shorter than
  // standing height (no head top, no soles), which the ratio test tolerates.
  constexpr double kTypicalHeightMm = 1700.0;
  const double candidates[] = {1000.0, kCmuMillimetresPerUnit, 10.0, 1.0};
  if (!(rest_height_units > 0)) return 1.0;
  double best = candidates[0], best_error = INFINITY;
  for (double mm : candidates) {
    const double error = std::abs(std::log(rest_height_units * mm / kTypicalHeightMm));
    if (error < best_error) {
      best_error = error;
      best = mm;
    }
  }
  return best;
}

Bvh ReadBvh(const std::string& path, const BvhOptions& options) {
  TextFile file(path);
  TokenStream in(&file);
  in.Expect("HIERARCHY");
  in.Expect("ROOT");
  std::vector<BvhNode> nodes(1);
  nodes[0].name = in.RestOfLine();
  if (nodes[0].name.empty()) in.Fail("a joint name after ROOT");
  ParseJointBody(&in, 0, 0, &nodes);
  if (!in.LineDone()) in.Fail("MOTION on its own line after the hierarchy", in.Next(""));
  {
    const std::string_view token = in.Next("MOTION");
    if (token == "ROOT") in.Fail("MOTION (only one ROOT is supported)", token);
    if (token != "MOTION") in.Fail("MOTION", token);
  }
  in.Expect("Frames:");
  const int num_frames = in.NextInt("the frame count");
  if (num_frames < 0) in.Fail("a frame count >= 0", std::to_string(num_frames));
  in.Expect("Frame");
  in.Expect("Time:");
  const double frame_time = in.NextDouble("the frame time");
  if (!(frame_time > 0)) in.Fail("a frame time > 0");
  in.EndLine();

  Bvh bvh;
  bvh.frame_time = frame_time;
  bvh.mm_per_unit =
      options.mm_per_unit > 0 ? options.mm_per_unit : GuessBvhMillimetresPerUnit(RestHeight(nodes));
  const double mm = bvh.mm_per_unit;

  // Skeleton: per BVH joint a chain, position channels first (BVH translates by offset +
  // position in the parent's frame, whatever the channel order), then one revolute joint per
  // rotation channel in channel order, so that R = R_ch1 * R_ch2 * R_ch3.
  Skeleton& skeleton = bvh.skeleton;
  // Per channel in file order: the DOF and the factor from the file's value to the DOF value.
  std::vector<double> channel_factor;
  std::vector<int> channel_dof;
  for (const BvhNode& node : nodes) {
    const int parent = node.parent < 0 ? -1 : bvh.bvh_joint_last[node.parent];
    std::vector<Channel> order;
    for (Channel c : node.channels)
      if (IsPosition(c)) order.push_back(c);
    for (Channel c : node.channels)
      if (!IsPosition(c)) order.push_back(c);
    const int first = skeleton.NumJoints();
    if (order.empty()) {
      Joint joint;  // a fixed joint: revolute with no DOF
      joint.name = node.name;
      joint.parent = parent;
      skeleton.joints.push_back(joint);
    }
    std::vector<int> dof_of_channel(6, -1);
    for (size_t k = 0; k < order.size(); ++k) {
      static const char* kSuffix[] = {"_tx", "_ty", "_tz", "_rx", "_ry", "_rz"};
      const int c = static_cast<int>(order[k]);
      Joint joint;
      joint.name = node.name + kSuffix[c];
      joint.parent = k == 0 ? parent : skeleton.NumJoints() - 1;
      joint.type = IsPosition(order[k]) ? JointType::kPrismatic : JointType::kRevolute;
      joint.axis = Eigen::Vector3d::Unit(c % 3);
      Dof dof;
      dof.name = joint.name;
      // Translations are DOFs in metres (weight 1000 -> mm), rotations radians.
      dof.joints.push_back({skeleton.NumJoints(), IsPosition(order[k]) ? 1000.0 : 1.0});
      dof_of_channel[c] = skeleton.NumDofs();
      skeleton.dofs.push_back(dof);
      skeleton.joints.push_back(joint);
    }
    skeleton.joints[first].offset = node.offset * mm;
    skeleton.joints.back().name = node.name;
    for (Channel c : node.channels) {
      channel_dof.push_back(dof_of_channel[static_cast<int>(c)]);
      channel_factor.push_back(IsPosition(c) ? mm / 1000.0 : M_PI / 180.0);
    }
    bvh.bvh_joint_names.push_back(node.name);
    bvh.bvh_joint_last.push_back(skeleton.NumJoints() - 1);
  }
  skeleton.Finalize();

  // Motion: one line per frame with exactly one value per channel.
  const size_t num_channels = channel_dof.size();
  bvh.motion.fps = 1.0 / frame_time;
  bvh.motion.frames.reserve(num_frames);
  std::vector<std::string_view> tokens;
  const std::string declared = "'Frames: " + std::to_string(num_frames) + "'";
  for (int f = 0; f < num_frames; ++f) {
    if (!file.NextTokens(&tokens)) {
      ThrowFileError(path, file.line_number() + 1,
                     std::to_string(num_frames) + " frame rows (" + declared + ")",
                     std::to_string(f) + " rows, then the end of the file");
    }
    if (tokens.size() != num_channels) {
      file.Fail(std::to_string(num_channels) + " channel values in frame " + std::to_string(f),
                std::to_string(tokens.size()) + " values");
    }
    Eigen::VectorXd dofs = Eigen::VectorXd::Zero(skeleton.NumDofs());
    for (size_t c = 0; c < num_channels; ++c) {
      dofs[channel_dof[c]] = file.ParseDouble(tokens[c], "a channel value") * channel_factor[c];
      // As in Skeletool motions: a finite 1e308 still poses every mesh as nan.
      if (!(std::abs(dofs[channel_dof[c]]) <= kMaxMotionDofValue))
        file.Fail(
            "channel values within +-1e6 (DOFs in m or radians) in frame " + std::to_string(f),
            tokens[c]);
    }
    bvh.motion.frames.push_back(std::move(dofs));
    bvh.motion.frame_ids.push_back(f);
  }
  int first_extra_line = 0, extra = 0;
  while (file.NextTokens(&tokens)) {
    if (extra++ == 0) first_extra_line = file.line_number();
    if (extra <= options.max_extra_frames && tokens.size() != num_channels) {
      file.Fail(std::to_string(num_channels) + " channel values in an extra frame line",
                std::to_string(tokens.size()) + " values");
    }
  }
  if (extra > std::max(options.max_extra_frames, 0)) {
    ThrowFileError(path, first_extra_line,
                   std::to_string(num_frames) + " frame rows (" + declared + ")",
                   std::to_string(num_frames + extra) + " rows");
  }
  bvh.extra_frame_lines = extra;
  return bvh;
}

}  // namespace deepcap
