// Stanford PLY: a native reader (ascii, binary little and big endian; any extra properties and
// elements are skipped by type) and a binary little-endian writer with double coordinates so a
// round trip is exact.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <ostream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"
#include "io/mesh_io.h"

#include <cmath>

namespace deepcap {
namespace {

namespace fs = std::filesystem;

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool ParsePlyType(std::string_view name, PlyType* type) {
  static const struct {
    const char* name;
    PlyType type;
  } kTypes[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& t : kTypes) {
    if (name == t.name) {
      *type = t.type;
      return true;
    }
  }
  return false;
}

int TypeSize(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { kAscii, kBinaryLittle, kBinaryBig };

// Sequential access to the values of the body, whatever the format. Errors name the file and the
// line (ascii) or the byte offset (binary).
class PlyBody {
 public:
  PlyBody(const std::string& path, const std::string& contents, size_t start, int start_line,
          PlyFormat format)
      : path_(path), contents_(contents), pos_(start), line_(start_line), format_(format) {}

  // Starts the next element instance (ascii: the next non-empty line).
  void Begin(const std::string& what) {
    what_ = what;
    if (format_ != PlyFormat::kAscii) return;
    std::string_view line;
    tokens_.clear();
    next_token_ = 0;
    while (tokens_.empty()) {
      if (pos_ >= contents_.size()) {
        ++line_;  // the line that should have followed
        Fail(what + " (file ends early)");
      }
      size_t end = contents_.find('\n', pos_);
      if (end == std::string::npos) end = contents_.size();
      line = std::string_view(contents_).substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_;
      SplitTokens(line, &tokens_);
    }
  }

  // Ends the instance; an ascii line must hold exactly the declared values.
  void End() {
    if (format_ == PlyFormat::kAscii && next_token_ != tokens_.size())
      Fail(what_ + " with " + std::to_string(next_token_) + " values",
           std::to_string(tokens_.size()) + " values");
  }

  double Read(PlyType type) {
    if (format_ == PlyFormat::kAscii) {
      if (next_token_ >= tokens_.size())
        Fail(what_ + " with more values", std::to_string(tokens_.size()) + " values");
      const std::string_view token = tokens_[next_token_++];
      double value;
      if (!ParseDouble(token, &value)) Fail(what_ + " value (a number)", token);
      return value;
    }
    const int size = TypeSize(type);
    if (pos_ + size > contents_.size()) Fail(what_ + " (file ends early)");
    unsigned char bytes[8];
    std::memcpy(bytes, contents_.data() + pos_, size);
    pos_ += size;
    if (format_ == PlyFormat::kBinaryBig) std::reverse(bytes, bytes + size);
    switch (type) {
      case PlyType::kInt8:
        return static_cast<int8_t>(bytes[0]);
      case PlyType::kUint8:
        return bytes[0];
      case PlyType::kInt16:
        return Load<int16_t>(bytes);
      case PlyType::kUint16:
        return Load<uint16_t>(bytes);
      case PlyType::kInt32:
        return Load<int32_t>(bytes);
      case PlyType::kUint32:
        return Load<uint32_t>(bytes);
      case PlyType::kFloat32:
        return Load<float>(bytes);
      case PlyType::kFloat64:
        return Load<double>(bytes);
    }
    return 0.0;
  }

  // An integral value in [0, limit).
  int ReadIndex(PlyType type, long long limit, const std::string& what) {
    const double value = Read(type);
    if (!(value >= 0 && value < static_cast<double>(limit)) || value != static_cast<int>(value))
      Fail(what + " in 0.." + std::to_string(limit - 1), FormatValue(value));
    return static_cast<int>(value);
  }

  [[noreturn]] void Fail(const std::string& expected, std::string_view found = {}) const {
    if (format_ == PlyFormat::kAscii) ThrowFileError(path_, line_, expected, std::string(found));
    ThrowFileError(path_, 0, expected + " at byte " + std::to_string(pos_), std::string(found));
  }

 private:
  template <typename T>
  static double Load(const unsigned char* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return static_cast<double>(value);
  }
  static std::string FormatValue(double value) {
    std::string s = std::to_string(value);
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }

  const std::string& path_;
  const std::string& contents_;
  size_t pos_;
  int line_;
  PlyFormat format_;
  std::vector<std::string_view> tokens_;
  size_t next_token_ = 0;
  std::string what_;
};

int FindProperty(const PlyElement& element, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (size_t p = 0; p < element.properties.size(); ++p) {
      if (element.properties[p].name == name) return static_cast<int>(p);
    }
  }
  return -1;
}

[[noreturn]] void HeaderFail(const std::string& path, int line, const std::string& expected,
                             std::string_view found = {}) {
  ThrowFileError(path, line, expected, std::string(found));
}

void AppendBinary(std::string* out, const void* data, size_t size) {
  out->append(static_cast<const char*>(data), size);
}

}  // namespace

Mesh ReadPly(const std::string& path) {
  const std::string contents = ReadFileToString(path);
  // Header: line by line up to end_header.
  size_t pos = 0;
  int line_number = 0;
  std::vector<std::string_view> tokens;
  std::string_view line;
  auto next_line = [&]() {
    if (pos >= contents.size()) {
      ThrowFileError(path, line_number + 1, "'end_header' (file ends early)");
    }
    size_t end = contents.find('\n', pos);
    if (end == std::string::npos) end = contents.size();
    line = std::string_view(contents).substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    ++line_number;
    SplitTokens(line, &tokens);
  };
  next_line();
  if (tokens.size() != 1 || tokens[0] != "ply") HeaderFail(path, line_number, "'ply'", line);
  PlyFormat format = PlyFormat::kAscii;
  bool have_format = false;
  std::vector<PlyElement> elements;
  std::string texture_file;
  while (true) {
    next_line();
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "end_header") break;
    if (key == "comment" || key == "obj_info") {
      // MeshLab names the texture in a comment.
      if (tokens.size() >= 3 && tokens[1] == "TextureFile") {
        const size_t at = line.find("TextureFile") + std::string_view("TextureFile").size();
        texture_file = std::string(line.substr(at));
        while (!texture_file.empty() &&
               (texture_file.front() == ' ' || texture_file.front() == '\t'))
          texture_file.erase(0, 1);
      }
      continue;
    }
    if (key == "format") {
      if (tokens.size() != 3 || tokens[2] != "1.0")
        HeaderFail(path, line_number, "'format <ascii|binary_little_endian|binary_big_endian> 1.0'",
                   line);
      if (tokens[1] == "ascii") {
        format = PlyFormat::kAscii;
      } else if (tokens[1] == "binary_little_endian") {
        format = PlyFormat::kBinaryLittle;
      } else if (tokens[1] == "binary_big_endian") {
        format = PlyFormat::kBinaryBig;
      } else {
        HeaderFail(path, line_number, "format ascii, binary_little_endian or binary_big_endian",
                   tokens[1]);
      }
      have_format = true;
    } else if (key == "element") {
      if (tokens.size() != 3) HeaderFail(path, line_number, "'element <name> <count>'", line);
      PlyElement element;
      element.name = std::string(tokens[1]);
      double count;
      // The range first: casting a double beyond long long is undefined (found by fuzzing).
      if (!ParseDouble(tokens[2], &count) || !(count >= 0 && count <= 2e9) ||
          count != std::floor(count))
        HeaderFail(path, line_number, "an element count (a non-negative integer)", tokens[2]);
      element.count = static_cast<long long>(count);
      elements.push_back(std::move(element));
    } else if (key == "property") {
      if (elements.empty()) HeaderFail(path, line_number, "'element' before 'property'", line);
      PlyProperty property;
      bool ok;
      if (tokens.size() >= 2 && tokens[1] == "list") {
        property.is_list = true;
        ok = tokens.size() == 5 && ParsePlyType(tokens[2], &property.count_type) &&
             ParsePlyType(tokens[3], &property.type) && property.count_type != PlyType::kFloat32 &&
             property.count_type != PlyType::kFloat64;
        if (ok) property.name = std::string(tokens[4]);
      } else {
        ok = tokens.size() == 3 && ParsePlyType(tokens[1], &property.type);
        if (ok) property.name = std::string(tokens[2]);
      }
      if (!ok)
        HeaderFail(path, line_number,
                   "'property <type> <name>' or 'property list <int type> <type> <name>'", line);
      elements.back().properties.push_back(std::move(property));
    } else {
      HeaderFail(path, line_number, "a PLY header line (format, element, property, comment)", line);
    }
  }
  if (!have_format) HeaderFail(path, line_number, "a 'format' line before 'end_header'");

  Mesh mesh;
  std::vector<Eigen::Vector2d> vertex_texcoords;
  PlyBody body(path, contents, pos, line_number, format);
  bool have_vertices = false;
  for (const PlyElement& element : elements) {
    const bool is_vertex = element.name == "vertex";
    const bool is_face = element.name == "face";
    int x = -1, y = -1, z = -1, s = -1, t = -1, indices = -1, face_uv = -1;
    if (is_vertex) {
      x = FindProperty(element, {"x"});
      y = FindProperty(element, {"y"});
      z = FindProperty(element, {"z"});
      if (x < 0 || y < 0 || z < 0 || element.properties[x].is_list ||
          element.properties[y].is_list || element.properties[z].is_list)
        ThrowFileError(path, 0, "vertex properties x, y and z in the header");
      s = FindProperty(element, {"s", "u", "texture_u", "texture_s"});
      t = FindProperty(element, {"t", "v", "texture_v", "texture_t"});
      if (s < 0 || t < 0 || element.properties[s].is_list || element.properties[t].is_list)
        s = t = -1;
      mesh.vertices.reserve(std::min<long long>(element.count, contents.size()));
      have_vertices = true;
    } else if (is_face) {
      if (!have_vertices) ThrowFileError(path, 0, "element vertex before element face");
      indices = FindProperty(element, {"vertex_indices", "vertex_index"});
      if (indices < 0 || !element.properties[indices].is_list)
        ThrowFileError(path, 0, "a face property 'list <int type> <int type> vertex_indices'");
      face_uv = FindProperty(element, {"texcoord"});
      if (face_uv >= 0 && !element.properties[face_uv].is_list) face_uv = -1;
      mesh.faces.reserve(std::min<long long>(element.count, contents.size()));
    }
    const std::string what = "a " + element.name + " element";
    std::vector<double> values(element.properties.size());
    std::vector<int> corners;
    std::vector<double> uvs;
    for (long long i = 0; i < element.count; ++i) {
      body.Begin(what);
      for (size_t p = 0; p < element.properties.size(); ++p) {
        const PlyProperty& property = element.properties[p];
        if (!property.is_list) {
          values[p] = body.Read(property.type);
          if (!std::isfinite(values[p])) body.Fail(what + " (finite values)", "a non-finite value");
          continue;
        }
        const int n = body.ReadIndex(property.count_type, 1 << 20, "a list length");
        if (static_cast<int>(p) == indices) {
          corners.clear();
          for (int k = 0; k < n; ++k)
            corners.push_back(body.ReadIndex(property.type, mesh.NumVertices(), "a vertex index"));
        } else if (static_cast<int>(p) == face_uv) {
          uvs.clear();
          for (int k = 0; k < n; ++k) uvs.push_back(body.Read(property.type));
        } else {
          for (int k = 0; k < n; ++k) body.Read(property.type);
        }
      }
      body.End();
      if (is_vertex) {
        mesh.vertices.emplace_back(values[x], values[y], values[z]);
        if (s >= 0) vertex_texcoords.emplace_back(values[s], values[t]);
      } else if (is_face) {
        if (corners.size() < 3)
          body.Fail("a face with at least 3 vertices", std::to_string(corners.size()));
        const bool wedge_uv = face_uv >= 0 && uvs.size() == 2 * corners.size();
        for (size_t k = 1; k + 1 < corners.size(); ++k) {
          mesh.faces.emplace_back(corners[0], corners[k], corners[k + 1]);
          if (wedge_uv) {
            const int base = static_cast<int>(mesh.texcoords.size());
            for (size_t c : {size_t{0}, k, k + 1})
              mesh.texcoords.emplace_back(uvs[2 * c], uvs[2 * c + 1]);
            mesh.face_texcoords.emplace_back(base, base + 1, base + 2);
          }
        }
      }
    }
  }
  if (!have_vertices) ThrowFileError(path, 0, "an 'element vertex' in the header");
  // Per-vertex texcoords unless the faces carried their own (MeshLab wedge texcoords).
  if (mesh.face_texcoords.size() != mesh.faces.size()) {
    mesh.texcoords.clear();
    mesh.face_texcoords.clear();
    if (!vertex_texcoords.empty() && !mesh.faces.empty()) {
      mesh.texcoords = std::move(vertex_texcoords);
      mesh.face_texcoords = mesh.faces;
    }
  }
  if (!texture_file.empty() && mesh.HasTexcoords()) {
    mesh.texture_path =
        fs::absolute(fs::path(path).parent_path() / texture_file).lexically_normal().string();
  }
  return mesh;
}

void WritePly(const std::string& path, const Mesh& mesh) {
  mesh.Validate(path);
  // Per-vertex s t only when every vertex has one texcoord value across all its face corners.
  bool per_vertex_uv = mesh.HasTexcoords() && mesh.face_texcoords.size() == mesh.faces.size();
  std::vector<Eigen::Vector2d> uv(mesh.vertices.size(), Eigen::Vector2d::Zero());
  if (per_vertex_uv) {
    std::vector<char> seen(mesh.vertices.size(), 0);
    for (size_t f = 0; f < mesh.faces.size() && per_vertex_uv; ++f) {
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.faces[f][k];
        const Eigen::Vector2d& value = mesh.texcoords[mesh.face_texcoords[f][k]];
        if (seen[v] && uv[v] != value) {
          per_vertex_uv = false;
          break;
        }
        seen[v] = 1;
        uv[v] = value;
      }
    }
  }
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by deepcap\n";
  if (per_vertex_uv && !mesh.texture_path.empty()) {
    const fs::path texture = fs::absolute(mesh.texture_path).lexically_normal();
    const fs::path dir = fs::absolute(fs::path(path)).parent_path().lexically_normal();
    const fs::path relative = texture.lexically_relative(dir);
    const bool below = !relative.empty() && *relative.begin() != "..";
    header += "comment TextureFile " + (below ? relative.string() : texture.string()) + "\n";
  }
  header += "element vertex " + std::to_string(mesh.NumVertices()) +
            "\nproperty double x\nproperty double y\nproperty double z\n";
  if (per_vertex_uv) header += "property double s\nproperty double t\n";
  header += "element face " + std::to_string(mesh.NumFaces()) +
            "\nproperty list uchar int vertex_indices\nend_header\n";

  static_assert(sizeof(double) == 8 && sizeof(int32_t) == 4);
  const uint16_t probe = 1;
  const bool little = *reinterpret_cast<const uint8_t*>(&probe) == 1;
  if (!little) throw Error(path + ": writing binary PLY needs a little-endian machine");
  std::string data = header;
  data.reserve(header.size() + mesh.vertices.size() * 40 + mesh.faces.size() * 13);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    AppendBinary(&data, mesh.vertices[i].data(), 3 * sizeof(double));
    if (per_vertex_uv) AppendBinary(&data, uv[i].data(), 2 * sizeof(double));
  }
  for (const Eigen::Vector3i& f : mesh.faces) {
    const uint8_t n = 3;
    AppendBinary(&data, &n, 1);
    const int32_t idx[3] = {f[0], f[1], f[2]};
    AppendBinary(&data, idx, sizeof(idx));
  }
  WriteStringAtomically(path, data);
}

}  // namespace deepcap
