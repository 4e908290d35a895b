// Wavefront OBJ: a native reader (keeps vertex order and texcoords exactly, fast on large files)
// and a writer with an .mtl for the texture.
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <ostream>
#include <unordered_map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"
#include "io/mesh_io.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;

// The rest of `line` after the keyword at its start, without surrounding blanks.
std::string_view RestOfLine(std::string_view line, std::string_view keyword) {
  size_t start = line.find(keyword);
  start = start == std::string_view::npos ? line.size() : start + keyword.size();
  while (start < line.size() && (line[start] == ' ' || line[start] == '\t')) ++start;
  size_t end = line.size();
  while (end > start && (line[end - 1] == ' ' || line[end - 1] == '\t' || line[end - 1] == '\r'))
    --end;
  return line.substr(start, end - start);
}

// map_Kd may carry options ("-s 1 1 1 file.png"); the file name is then the last token.
std::string TextureFileName(std::string_view rest) {
  if (rest.empty() || rest.front() != '-') return std::string(rest);
  std::vector<std::string_view> tokens;
  SplitTokens(rest, &tokens);
  return tokens.empty() ? std::string() : std::string(tokens.back());
}

// Material name -> absolute diffuse texture path, from one .mtl file. A missing .mtl is not an
// error (many OBJ files name one that was never shipped): the mesh just has no texture.
void ReadMtl(const fs::path& mtl_path, std::unordered_map<std::string, std::string>* textures,
             std::vector<std::string>* order) {
  std::error_code error;
  if (!fs::is_regular_file(mtl_path, error)) return;
  TextFile file(mtl_path.string());
  std::string_view line;
  std::vector<std::string_view> tokens;
  std::string current;
  while (file.NextLine(&line)) {
    SplitTokens(line, &tokens);
    if (tokens.empty()) continue;
    if (tokens[0] == "newmtl") {
      current = std::string(RestOfLine(line, "newmtl"));
    } else if (tokens[0] == "map_Kd" && tokens.size() > 1) {
      std::string name = TextureFileName(RestOfLine(line, "map_Kd"));
      if (name.empty()) continue;
      std::replace(name.begin(), name.end(), '\\', '/');  // written on Windows
      const fs::path texture = fs::absolute(mtl_path.parent_path() / name).lexically_normal();
      if (!textures->count(current)) order->push_back(current);
      (*textures)[current] = texture.string();
    }
  }
}

bool ParseIndex(std::string_view token, int* value) {
  const char* end = token.data() + token.size();
  auto result = std::from_chars(token.data(), end, *value);
  return !token.empty() && result.ec == std::errc() && result.ptr == end;
}

// Resolves a 1-based (or negative, relative) OBJ index against `count` items defined so far.
int ResolveIndex(const TextFile& file, std::string_view token, int count, const char* what) {
  int index;
  if (!ParseIndex(token, &index)) file.Fail(std::string(what) + " index (an integer)", token);
  const int resolved = index > 0 ? index - 1 : count + index;
  if (index == 0 || resolved < 0 || resolved >= count)
    file.Fail(std::string(what) + " index in 1.." + std::to_string(count) + " or -1..-" +
                  std::to_string(count),
              token);
  return resolved;
}

std::string FormatDouble(double value) {
  char buffer[32];
  auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);  // shortest exact form
  return std::string(buffer, result.ptr);
}

}  // namespace

Mesh ReadObj(const std::string& path) {
  TextFile file(path);
  Mesh mesh;
  std::vector<std::string> mtllibs;
  std::string first_material;
  bool any_face_texcoords = false, any_face_without = false;
  int missing_texcoord = -1;  // shared (0,0) texcoord for faces without vt in a textured file
  std::vector<Eigen::Vector3i> face_texcoords;
  std::vector<int> corner_v, corner_vt;

  std::string_view line;
  std::vector<std::string_view> tokens;
  while (file.NextLine(&line)) {
    SplitTokens(line, &tokens);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    const std::string_view key = tokens[0];
    if (key == "v") {
      if (tokens.size() < 4) file.Fail("'v x y z'", line);
      mesh.vertices.emplace_back(file.ParseDouble(tokens[1], "vertex x"),
                                 file.ParseDouble(tokens[2], "vertex y"),
                                 file.ParseDouble(tokens[3], "vertex z"));
      // 1e308 is finite but squares to inf in every distance computed later.
      if (!(mesh.vertices.back().cwiseAbs().maxCoeff() <= kMaxMeshCoordinate))
        file.Fail("vertex coordinates within +-1e7", line);
    } else if (key == "vt") {
      if (tokens.size() < 3) file.Fail("'vt u v'", line);
      mesh.texcoords.emplace_back(file.ParseDouble(tokens[1], "texcoord u"),
                                  file.ParseDouble(tokens[2], "texcoord v"));
    } else if (key == "f") {
      if (tokens.size() < 4) file.Fail("a face with at least 3 corners", line);
      corner_v.clear();
      corner_vt.clear();
      for (size_t k = 1; k < tokens.size(); ++k) {
        const std::string_view corner = tokens[k];
        const size_t slash = corner.find('/');
        corner_v.push_back(
            ResolveIndex(file, corner.substr(0, slash), mesh.NumVertices(), "vertex"));
        if (slash != std::string_view::npos) {
          const size_t slash2 = corner.find('/', slash + 1);
          const std::string_view vt =
              corner.substr(slash + 1, slash2 == std::string_view::npos ? std::string_view::npos
                                                                        : slash2 - slash - 1);
          if (!vt.empty()) {
            corner_vt.push_back(
                ResolveIndex(file, vt, static_cast<int>(mesh.texcoords.size()), "texcoord"));
          }
        }
      }
      const bool has_vt = !corner_vt.empty();
      if (has_vt && corner_vt.size() != corner_v.size())
        file.Fail("the same corner form (v/vt) on every corner of the face", line);
      any_face_texcoords |= has_vt;
      any_face_without |= !has_vt;
      // Fan triangulation keeps the corner order, so convex polygons stay counter-clockwise.
      for (size_t k = 1; k + 1 < corner_v.size(); ++k) {
        mesh.faces.emplace_back(corner_v[0], corner_v[k], corner_v[k + 1]);
        if (has_vt) {
          face_texcoords.emplace_back(corner_vt[0], corner_vt[k], corner_vt[k + 1]);
        } else {
          face_texcoords.emplace_back(-1, -1, -1);
        }
      }
    } else if (key == "mtllib") {
      mtllibs.emplace_back(RestOfLine(line, "mtllib"));
    } else if (key == "usemtl") {
      if (first_material.empty()) first_material = std::string(RestOfLine(line, "usemtl"));
    }
    // vn, o, g, s, l, p and unknown statements carry nothing the Mesh keeps.
  }

  if (mesh.vertices.empty()) file.Fail("OBJ vertex lines ('v x y z') (none in the file)");
  if (any_face_texcoords) {
    if (any_face_without) {
      missing_texcoord = static_cast<int>(mesh.texcoords.size());
      mesh.texcoords.emplace_back(0.0, 0.0);
      for (Eigen::Vector3i& ft : face_texcoords) {
        if (ft[0] < 0) ft.setConstant(missing_texcoord);
      }
    }
    mesh.face_texcoords = std::move(face_texcoords);
  }

  std::unordered_map<std::string, std::string> textures;
  std::vector<std::string> order;
  const fs::path directory = fs::path(path).parent_path();
  for (const std::string& mtllib : mtllibs) {
    // One name that may hold spaces, or else several names separated by blanks.
    std::error_code error;
    if (fs::is_regular_file(directory / mtllib, error)) {
      ReadMtl(directory / mtllib, &textures, &order);
      continue;
    }
    SplitTokens(mtllib, &tokens);
    for (std::string_view name : tokens) ReadMtl(directory / std::string(name), &textures, &order);
  }
  if (textures.count(first_material)) {
    mesh.texture_path = textures[first_material];
  } else if (first_material.empty() && !order.empty()) {
    mesh.texture_path = textures[order.front()];
  }
  return mesh;
}

void WriteObj(const std::string& path, const Mesh& mesh) {
  mesh.Validate(path);
  if (mesh.HasTexcoords() && mesh.face_texcoords.size() != mesh.faces.size())
    throw Error(path + ": mesh has texcoords for " + std::to_string(mesh.face_texcoords.size()) +
                " of " + std::to_string(mesh.faces.size()) + " faces");
  const fs::path obj_path(path);
  const bool textured = mesh.HasTexcoords();
  std::string mtl_name;
  if (!mesh.texture_path.empty()) {
    mtl_name = obj_path.stem().string() + ".mtl";
    const fs::path mtl_path = obj_path.parent_path() / mtl_name;
    // Relative to the .mtl when the texture sits beside or below it, absolute otherwise.
    const fs::path texture = fs::absolute(mesh.texture_path).lexically_normal();
    const fs::path mtl_dir = fs::absolute(mtl_path).parent_path().lexically_normal();
    fs::path relative = texture.lexically_relative(mtl_dir);
    const bool below = !relative.empty() && *relative.begin() != "..";
    const std::string texture_name = below ? relative.string() : texture.string();
    WriteFileAtomically(mtl_path.string(), [&](std::ostream& out) {
      out << "# written by deepcap\nnewmtl material_0\nKa 0.2 0.2 0.2\nKd 0.8 0.8 0.8\n"
             "Ks 0 0 0\nillum 1\nmap_Kd "
          << texture_name << "\n";
    });
  }
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "# written by deepcap: " << mesh.NumVertices() << " vertices, " << mesh.NumFaces()
        << " faces\n";
    if (!mtl_name.empty()) out << "mtllib " << mtl_name << "\n";
    std::string buffer;
    for (const Eigen::Vector3d& v : mesh.vertices) {
      buffer = "v " + FormatDouble(v.x()) + " " + FormatDouble(v.y()) + " " + FormatDouble(v.z());
      out << buffer << "\n";
    }
    if (textured) {
      for (const Eigen::Vector2d& t : mesh.texcoords)
        out << "vt " << FormatDouble(t.x()) << " " << FormatDouble(t.y()) << "\n";
    }
    if (!mtl_name.empty()) out << "usemtl material_0\n";
    for (int i = 0; i < mesh.NumFaces(); ++i) {
      const Eigen::Vector3i& f = mesh.faces[i];
      out << "f";
      for (int k = 0; k < 3; ++k) {
        out << " " << f[k] + 1;
        if (textured) out << "/" << mesh.face_texcoords[i][k] + 1;
      }
      out << "\n";
    }
  });
}

}  // namespace deepcap
