#include "io/gltf_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.h"
#include "core/error.h"

namespace deepcap {
namespace {

constexpr double kMetresPerMm = 1e-3;
constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// The binary chunk and the JSON that indexes it.
class GlbBuilder {
 public:
  nlohmann::json& json() { return json_; }
  const std::string& bin() const { return bin_; }

  int AddView(const void* data, std::size_t bytes, int target = 0) {
    while (bin_.size() % 4) bin_.push_back('\0');
    nlohmann::json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
    if (target) view["target"] = target;
    bin_.append(static_cast<const char*>(data), bytes);
    json_["bufferViews"].push_back(view);
    return static_cast<int>(json_["bufferViews"].size()) - 1;
  }

  // Float accessor of `count` elements of `type` ("SCALAR", "VEC2", ...), with min and max.
  int AddFloats(const std::vector<float>& values, int components, const char* type,
                bool with_bounds, int target = 0) {
    const int view = AddView(values.data(), values.size() * sizeof(float), target);
    const std::size_t count = values.size() / components;
    nlohmann::json accessor = {
        {"bufferView", view}, {"componentType", kFloat}, {"count", count}, {"type", type}};
    if (with_bounds) {
      std::vector<float> lo(components, INFINITY), hi(components, -INFINITY);
      for (std::size_t i = 0; i < values.size(); ++i) {
        lo[i % components] = std::min(lo[i % components], values[i]);
        hi[i % components] = std::max(hi[i % components], values[i]);
      }
      if (count == 0) lo = hi = std::vector<float>(components, 0.0f);
      accessor["min"] = lo;
      accessor["max"] = hi;
    }
    json_["accessors"].push_back(accessor);
    return static_cast<int>(json_["accessors"].size()) - 1;
  }

  template <typename T>
  int AddIntegers(const std::vector<T>& values, int component_type, const char* type,
                  std::size_t count, int target) {
    const int view = AddView(values.data(), values.size() * sizeof(T), target);
    json_["accessors"].push_back({{"bufferView", view},
                                  {"componentType", component_type},
                                  {"count", count},
                                  {"type", type}});
    return static_cast<int>(json_["accessors"].size()) - 1;
  }

  // The .glb container: 12-byte header, the JSON chunk (space-padded), the BIN chunk.
  std::string Container() {
    json_["buffers"] = nlohmann::json::array({{{"byteLength", bin_.size()}}});
    std::string text = json_.dump();
    while (text.size() % 4) text.push_back(' ');
    std::string bin = bin_;
    while (bin.size() % 4) bin.push_back('\0');
    std::string out;
    auto put32 = [&out](std::uint32_t v) {
      for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
    };
    put32(0x46546C67);  // "glTF"
    put32(2);
    put32(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
    put32(static_cast<std::uint32_t>(text.size()));
    put32(0x4E4F534A);  // "JSON"
    out += text;
    put32(static_cast<std::uint32_t>(bin.size()));
    put32(0x004E4942);  // "BIN\0"
    out += bin;
    return out;
  }

 private:
  nlohmann::json json_ = {{"asset", {{"version", "2.0"}, {"generator", "deepcap export"}}},
                          {"bufferViews", nlohmann::json::array()},
                          {"accessors", nlohmann::json::array()}};
  std::string bin_;
};

// The texture's bytes and MIME type: PNG and JPEG as they are, anything OpenCV reads as PNG.
bool ReadTexture(const std::string& path, std::string* bytes, std::string* mime) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  bytes->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (bytes->size() > 8 && bytes->compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    *mime = "image/png";
    return true;
  }
  if (bytes->size() > 3 && static_cast<unsigned char>((*bytes)[0]) == 0xff &&
      static_cast<unsigned char>((*bytes)[1]) == 0xd8) {
    *mime = "image/jpeg";
    return true;
  }
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  std::vector<unsigned char> png;
  if (image.empty() || !cv::imencode(".png", image, png)) return false;
  bytes->assign(png.begin(), png.end());
  *mime = "image/png";
  return true;
}

void AppendVector(std::vector<float>* out, const Eigen::Vector3d& v, double scale) {
  for (int k = 0; k < 3; ++k) out->push_back(static_cast<float>(v[k] * scale));
}

}  // namespace

GltfVertexLayout MakeGltfVertexLayout(const Mesh& mesh) {
  GltfVertexLayout layout;
  const int n = mesh.NumVertices();
  layout.template_vertex.resize(n);
  for (int v = 0; v < n; ++v) layout.template_vertex[v] = v;
  if (!mesh.HasTexcoords()) {
    layout.faces = mesh.faces;
    return layout;
  }
  layout.texcoord.assign(n, Eigen::Vector2d::Zero());
  std::vector<int> first_texcoord(n, -1);
  std::map<std::pair<int, int>, int> extra;  // (vertex, texcoord) -> appended glTF vertex
  layout.faces.resize(mesh.faces.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.faces[f][k], t = mesh.face_texcoords[f][k];
      if (first_texcoord[v] < 0) {
        first_texcoord[v] = t;
        layout.texcoord[v] = mesh.texcoords[t];
      }
      int out = v;
      if (first_texcoord[v] != t && mesh.texcoords[t] != mesh.texcoords[first_texcoord[v]]) {
        const auto [it, added] =
            extra.emplace(std::make_pair(v, t), static_cast<int>(layout.template_vertex.size()));
        if (added) {
          layout.template_vertex.push_back(v);
          layout.texcoord.push_back(mesh.texcoords[t]);
        }
        out = it->second;
      }
      layout.faces[f][k] = out;
    }
  }
  return layout;
}

std::vector<std::vector<std::pair<int, double>>> LimitSkinInfluences(const Skin& skin,
                                                                     const ExportSkeleton& skeleton,
                                                                     int num_vertices,
                                                                     int max_influences,
                                                                     double* max_dropped) {
  if (skin.NumVertices() != num_vertices)
    throw Error("skin: expected weights for " + std::to_string(num_vertices) + " vertices, found " +
                std::to_string(skin.NumVertices()));
  const int root = skeleton.Roots().empty() ? 0 : skeleton.Roots()[0];
  std::vector<std::vector<std::pair<int, double>>> out(num_vertices);
  if (max_dropped) *max_dropped = 0.0;
  std::map<int, double> merged;
  for (int v = 0; v < num_vertices; ++v) {
    merged.clear();
    double sum = 0.0;
    for (int k = skin.vertex_begin[v]; k < skin.vertex_begin[v + 1]; ++k) {
      const int bone = skin.influence_bone[k];
      const int joint = bone >= 0 && bone < skin.NumBones() ? skin.bone_joint[bone] : -1;
      const int e = skeleton.ChainOf(joint);
      if (e < 0) throw Error("skin: bone " + std::to_string(bone) + " is bound to no export joint");
      if (skin.influence_weight[k] <= 0) continue;
      merged[e] += skin.influence_weight[k];
      sum += skin.influence_weight[k];
    }
    std::vector<std::pair<int, double>>& w = out[v];
    if (sum <= 0) {
      w = {{root, 1.0}};
      continue;
    }
    w.assign(merged.begin(), merged.end());
    std::stable_sort(w.begin(), w.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    double kept = 0.0;
    if (static_cast<int>(w.size()) > max_influences) w.resize(max_influences);
    for (const auto& p : w) kept += p.second;
    if (max_dropped) *max_dropped = std::max(*max_dropped, 1.0 - kept / sum);
    for (auto& p : w) p.second /= kept;
  }
  return out;
}

GltfWriteReport WriteGlb(const std::string& path, const Mesh& mesh, const Skin& skin,
                         const ExportSkeleton& skeleton,
                         const std::vector<std::vector<RigidTransformd>>& poses,
                         const GltfWriteOptions& options) {
  const int num_frames = static_cast<int>(poses.size());
  const int num_joints = skeleton.NumJoints();
  if (num_frames == 0) throw Error(path + ": expected at least one frame to write");
  if (static_cast<int>(options.times_s.size()) != num_frames ||
      static_cast<int>(options.frame_ids.size()) != num_frames)
    throw Error(path + ": expected a time and a frame number per pose");
  for (int f = 1; f < num_frames; ++f)
    if (!(options.times_s[f] > options.times_s[f - 1]))
      throw Error(path + ": expected increasing frame times");
  if (options.surfaces && static_cast<int>(options.surfaces->size()) != num_frames)
    throw Error(path + ": expected a surface per pose");
  const std::vector<int> roots = skeleton.Roots();
  if (roots.empty()) throw Error(path + ": the skeleton has no joints");

  GltfWriteReport report;
  report.joints = num_joints;
  report.frames = num_frames;
  const GltfVertexLayout layout = MakeGltfVertexLayout(mesh);
  const int nv = static_cast<int>(layout.template_vertex.size());
  report.vertices = nv;
  const std::vector<std::vector<std::pair<int, double>>> influences = LimitSkinInfluences(
      skin, skeleton, mesh.NumVertices(), options.max_influences, &report.max_dropped_weight);

  GlbBuilder glb;
  nlohmann::json& json = glb.json();

  // Vertex attributes.
  std::vector<float> positions, normals, uvs, weights;
  std::vector<std::uint16_t> joints;
  const std::vector<Eigen::Vector3d> vertex_normals = mesh.VertexNormals();
  for (int i = 0; i < nv; ++i) {
    const int v = layout.template_vertex[i];
    AppendVector(&positions, mesh.vertices[v], kMetresPerMm);
    AppendVector(&normals,
                 vertex_normals[v].squaredNorm() > 0 ? vertex_normals[v] : Eigen::Vector3d::UnitY(),
                 1.0);
    if (!layout.texcoord.empty()) {
      uvs.push_back(static_cast<float>(layout.texcoord[i].x()));
      uvs.push_back(static_cast<float>(1.0 - layout.texcoord[i].y()));
    }
    for (int k = 0; k < 4; ++k) {
      const bool used = k < static_cast<int>(influences[v].size());
      joints.push_back(used ? static_cast<std::uint16_t>(influences[v][k].first) : 0);
      weights.push_back(used ? static_cast<float>(influences[v][k].second) : 0.0f);
    }
  }
  std::vector<std::uint32_t> indices;
  for (const Eigen::Vector3i& f : layout.faces)
    for (int k = 0; k < 3; ++k) indices.push_back(static_cast<std::uint32_t>(f[k]));
  nlohmann::json attributes = {
      {"POSITION", glb.AddFloats(positions, 3, "VEC3", true, kArrayBuffer)},
      {"NORMAL", glb.AddFloats(normals, 3, "VEC3", false, kArrayBuffer)},
      {"JOINTS_0", glb.AddIntegers(joints, kUnsignedShort, "VEC4", nv, kArrayBuffer)},
      {"WEIGHTS_0", glb.AddFloats(weights, 4, "VEC4", false, kArrayBuffer)}};
  if (!uvs.empty()) attributes["TEXCOORD_0"] = glb.AddFloats(uvs, 2, "VEC2", false, kArrayBuffer);
  nlohmann::json primitive = {{"attributes", attributes},
                              {"indices", glb.AddIntegers(indices, kUnsignedInt, "SCALAR",
                                                          indices.size(), kElementArrayBuffer)},
                              {"mode", 4},
                              {"material", 0}};

  // Material, with the embedded texture when there is one.
  nlohmann::json material = {
      {"name", "template"},
      {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}}};
  std::string image_bytes, mime;
  if (!mesh.texture_path.empty() && !uvs.empty() &&
      ReadTexture(mesh.texture_path, &image_bytes, &mime)) {
    const int view = glb.AddView(image_bytes.data(), image_bytes.size());
    json["images"] = nlohmann::json::array({{{"bufferView", view}, {"mimeType", mime}}});
    json["samplers"] = nlohmann::json::array({{{"magFilter", 9729}, {"minFilter", 9987}}});
    json["textures"] = nlohmann::json::array({{{"source", 0}, {"sampler", 0}}});
    material["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    report.texture = true;
  }
  // json::array: a one-element brace list is a copy, not an array, with clang.
  json["materials"] = nlohmann::json::array({material});

  // Morph targets: per frame, the bind-space residual d with skin(v + d) = surface.
  nlohmann::json target_names = nlohmann::json::array();
  std::vector<Eigen::Matrix3d> blend_linear(mesh.NumVertices());
  std::vector<Eigen::Vector3d> blend_offset(mesh.NumVertices());
  if (options.surfaces) {
    nlohmann::json targets = nlohmann::json::array();
    std::vector<float> residuals;
    std::vector<Eigen::Vector3d> delta(mesh.NumVertices());
    for (int f = 0; f < num_frames; ++f) {
      const std::vector<Eigen::Vector3d>& surface = (*options.surfaces)[f];
      if (static_cast<int>(surface.size()) != mesh.NumVertices())
        throw Error(path + ": expected " + std::to_string(mesh.NumVertices()) +
                    " vertices in the surface of frame " + std::to_string(options.frame_ids[f]) +
                    ", found " + std::to_string(surface.size()));
      for (int v = 0; v < mesh.NumVertices(); ++v) {
        // Sum of w * pose * rest^-1; rest rotations are the identity.
        Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        for (const auto& [e, w] : influences[v]) {
          const RigidTransformd& p = poses[f][e];
          a += w * p.rotation;
          b += w * (p.translation - p.rotation * skeleton.rest()[e].translation);
        }
        delta[v] = a.partialPivLu().solve(surface[v] - b) - mesh.vertices[v];
        report.max_residual_mm = std::max(report.max_residual_mm, delta[v].norm());
        report.max_surface_error_mm =
            std::max(report.max_surface_error_mm,
                     (a * (mesh.vertices[v] + delta[v]) + b - surface[v]).norm());
      }
      residuals.clear();
      for (int i = 0; i < nv; ++i)
        AppendVector(&residuals, delta[layout.template_vertex[i]], kMetresPerMm);
      targets.push_back({{"POSITION", glb.AddFloats(residuals, 3, "VEC3", true, kArrayBuffer)}});
      char name[32];
      std::snprintf(name, sizeof(name), "frame_%06d", options.frame_ids[f]);
      target_names.push_back(name);
    }
    primitive["targets"] = targets;
    report.morph_targets = num_frames;
  }
  nlohmann::json gltf_mesh = {{"name", "template"}, {"primitives", {primitive}}};
  if (options.surfaces) {
    gltf_mesh["weights"] = std::vector<double>(num_frames, 0.0);
    gltf_mesh["extras"] = {{"targetNames", target_names}};
  }
  json["meshes"] = nlohmann::json::array({gltf_mesh});

  // Nodes: 0 is the skinned mesh, 1 + j export joint j at its rest offset.
  nlohmann::json nodes = nlohmann::json::array();
  nodes.push_back({{"name", "template"}, {"mesh", 0}, {"skin", 0}});
  std::vector<std::vector<int>> children(num_joints);
  for (int j = 0; j < num_joints; ++j)
    if (skeleton.joints()[j].parent >= 0) children[skeleton.joints()[j].parent].push_back(j);
  std::vector<Eigen::Vector3d> rest_local(num_joints);
  for (int j = 0; j < num_joints; ++j) {
    rest_local[j] = skeleton.Local(skeleton.rest(), j).translation;
    nlohmann::json node = {{"name", skeleton.joints()[j].name}};
    std::vector<float> t;
    AppendVector(&t, rest_local[j], kMetresPerMm);
    node["translation"] = t;
    if (!children[j].empty()) {
      nlohmann::json kids = nlohmann::json::array();
      for (int c : children[j]) kids.push_back(1 + c);
      node["children"] = kids;
    }
    nodes.push_back(node);
  }
  json["nodes"] = nodes;
  nlohmann::json scene_nodes = {0};
  for (int r : roots) scene_nodes.push_back(1 + r);
  json["scenes"] = {{{"name", "deepcap"}, {"nodes", scene_nodes}}};
  json["scene"] = 0;

  // Skin: inverse bind matrices are translations by minus the rest positions (column-major).
  std::vector<float> inverse_bind;
  nlohmann::json skin_joints = nlohmann::json::array();
  for (int j = 0; j < num_joints; ++j) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.block<3, 1>(0, 3) = -skeleton.rest()[j].translation * kMetresPerMm;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) inverse_bind.push_back(static_cast<float>(m(r, c)));
    skin_joints.push_back(1 + j);
  }
  json["skins"] = {{{"name", "skeleton"},
                    {"inverseBindMatrices", glb.AddFloats(inverse_bind, 16, "MAT4", false)},
                    {"joints", skin_joints},
                    {"skeleton", 1 + roots[0]}}};

  // Animation.
  std::vector<float> times;
  for (double t : options.times_s) times.push_back(static_cast<float>(t));
  const int input = glb.AddFloats(times, 1, "SCALAR", true);
  nlohmann::json samplers = nlohmann::json::array(), channels = nlohmann::json::array();
  auto add_track = [&](int node, const char* path_name, const std::vector<float>& values,
                       int components, const char* type) {
    samplers.push_back({{"input", input},
                        {"output", glb.AddFloats(values, components, type, false)},
                        {"interpolation", "LINEAR"}});
    channels.push_back({{"sampler", static_cast<int>(samplers.size()) - 1},
                        {"target", {{"node", node}, {"path", path_name}}}});
  };
  for (int j = 0; j < num_joints; ++j) {
    std::vector<float> rotation, translation;
    Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
    bool moves = skeleton.joints()[j].parent < 0;
    for (int f = 0; f < num_frames; ++f) {
      const RigidTransformd local = skeleton.Local(poses[f], j);
      Eigen::Quaterniond q(local.rotation);
      q.normalize();
      if (q.dot(previous) < 0) q.coeffs() = -q.coeffs();  // the shorter way between keys
      previous = q;
      for (int k = 0; k < 4; ++k) rotation.push_back(static_cast<float>(q.coeffs()[k]));  // xyzw
      AppendVector(&translation, local.translation, kMetresPerMm);
      moves |= (local.translation - rest_local[j]).norm() > 1e-6;
    }
    add_track(1 + j, "rotation", rotation, 4, "VEC4");
    if (moves) add_track(1 + j, "translation", translation, 3, "VEC3");
  }
  if (options.surfaces) {
    std::vector<float> switches(static_cast<size_t>(num_frames) * num_frames, 0.0f);
    for (int f = 0; f < num_frames; ++f) switches[static_cast<size_t>(f) * num_frames + f] = 1.0f;
    add_track(0, "weights", switches, 1, "SCALAR");
  }
  json["animations"] = {{{"name", "deepcap"}, {"samplers", samplers}, {"channels", channels}}};

  const std::string container = glb.Container();
  report.bytes = container.size();
  WriteStringAtomically(path, container);
  return report;
}

}  // namespace deepcap
