// Object File Format (Geomview's OFF, as MeshLab, Open3D and trimesh write it): a native, strict
// reader. assimp's OFF loader reads a negative, non-numeric or overflowing face index as vertex 0
// without a word, so a corrupt graph mesh loaded as a different mesh.
#include <charconv>
#include <climits>
#include <cstdint>

#include "core/error.h"
#include "core/text_file.h"
#include "io/mesh_io.h"

namespace deepcap {
namespace {

struct OffLayout {
  bool texcoords = false;  // ST: s t after the other vertex values
  bool colours = false;    // C: r g b [a] per vertex
  bool normals = false;    // N: nx ny nz per vertex
};

// "[ST][C][N]OFF"; false for anything else (4OFF, nOFF and binary OFF are not read).
bool ParseKeyword(std::string_view token, OffLayout* layout) {
  if (token.substr(0, 2) == "ST") {
    layout->texcoords = true;
    token.remove_prefix(2);
  }
  if (!token.empty() && token.front() == 'C') {
    layout->colours = true;
    token.remove_prefix(1);
  }
  if (!token.empty() && token.front() == 'N') {
    layout->normals = true;
    token.remove_prefix(1);
  }
  return token == "OFF";
}

bool IsDigits(std::string_view token) {
  if (token.empty()) return false;
  for (char c : token) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

// The next line that holds tokens once '#' comments are removed; false at the end of the file.
bool NextRecord(TextFile* file, std::vector<std::string_view>* tokens) {
  std::string_view line;
  while (file->NextLine(&line)) {
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    SplitTokens(line, tokens);
    if (!tokens->empty()) return true;
  }
  tokens->clear();
  return false;
}

void RequireRecord(TextFile* file, std::vector<std::string_view>* tokens, const std::string& what) {
  if (!NextRecord(file, tokens))
    ThrowFileError(file->name(), file->line_number() + 1, what + " (file ends early)");
}

// A count: a non-negative integer below 2^31 (vertex indices are ints).
long long ParseCount(const TextFile& file, std::string_view token, const char* what) {
  long long value = -1;
  const char* end = token.data() + token.size();
  const auto result = std::from_chars(token.data(), end, value);
  if (!IsDigits(token) || result.ec != std::errc() || result.ptr != end || value > INT_MAX)
    file.Fail(std::string(what) + " (an integer in 0.." + std::to_string(INT_MAX) + ")", token);
  return value;
}

std::string Plural(long long n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

Mesh ReadOff(const std::string& path) {
  std::string contents = ReadFileToString(path);
  const size_t file_size = contents.size();
  TextFile file(path, std::move(contents));
  std::vector<std::string_view> tokens;
  RequireRecord(&file, &tokens, "an OFF header ([ST][C][N]OFF) or the vertex and face counts");

  // The keyword, optional by the specification, then 'vertices faces [edges]' on the same line
  // or the next.
  OffLayout layout;
  size_t first = 0;
  if (ParseKeyword(tokens[0], &layout)) {
    if (tokens.size() > 1 && tokens[1] == "BINARY")
      file.Fail("an ASCII OFF file (binary OFF is not read)", "BINARY");
    first = 1;
    if (tokens.size() == 1) {
      RequireRecord(&file, &tokens, "the vertex, face and edge counts");
      first = 0;
    }
  } else if (!IsDigits(tokens[0])) {
    file.Fail("an OFF header ([ST][C][N]OFF) or the vertex and face counts", tokens[0]);
  }
  const size_t counts = tokens.size() - first;
  if (counts != 2 && counts != 3)
    file.Fail("the counts 'vertices faces edges'",
              std::to_string(counts) + (counts == 1 ? " value" : " values"));
  const long long num_vertices = ParseCount(file, tokens[first], "a vertex count");
  const long long num_faces = ParseCount(file, tokens[first + 1], "a face count");
  if (counts == 3) ParseCount(file, tokens[first + 2], "an edge count");  // not used
  if (num_vertices < 3) file.Fail("a vertex count of at least 3", tokens[first]);
  if (num_faces < 1) file.Fail("a face count of at least 1", tokens[first + 1]);

  // Values per vertex line: x y z, then nx ny nz (N), r g b [a] (C), s t (ST) in that order.
  const size_t before_colour = 3 + (layout.normals ? 3 : 0);
  const size_t plain = before_colour + (layout.texcoords ? 2 : 0);
  // Each value takes at least two bytes (a digit and a blank or line end), a face line at least
  // eight ("3 0 1 2\n"): counts the file cannot hold are refused before anything is reserved.
  const unsigned long long needed = static_cast<unsigned long long>(num_vertices) * 2 * plain +
                                    static_cast<unsigned long long>(num_faces) * 8;
  if (needed > file_size + 1)
    file.Fail(
        "vertex and face counts that fit in the file's " + std::to_string(file_size) + " bytes",
        std::to_string(num_vertices) + " " + std::to_string(num_faces));

  Mesh mesh;
  std::vector<double> values;
  mesh.vertices.reserve(num_vertices);
  if (layout.texcoords) mesh.texcoords.reserve(num_vertices);
  for (long long i = 0; i < num_vertices; ++i) {
    RequireRecord(
        &file, &tokens,
        "vertex " + std::to_string(i) + " of " + Plural(num_vertices, "vertex", "vertices"));
    const size_t n = tokens.size();
    const bool colour_ok = layout.colours && (n == plain + 3 || n == plain + 4);
    if (n != plain && !colour_ok) {
      std::string expected = std::to_string(plain);
      if (layout.colours) expected = std::to_string(plain + 3) + " or " + std::to_string(plain + 4);
      file.Fail("a vertex line with " + expected + " values", Plural(n, "value", "values"));
    }
    values.resize(n);
    for (size_t k = 0; k < n; ++k) values[k] = file.ParseDouble(tokens[k], "a vertex value");
    mesh.vertices.emplace_back(values[0], values[1], values[2]);
    // 1e308 is finite but squares to inf in every distance computed later.
    if (!(mesh.vertices.back().cwiseAbs().maxCoeff() <= kMaxMeshCoordinate))
      file.Fail(
          "vertex coordinates within +-1e7",
          std::string(tokens[0]) + " " + std::string(tokens[1]) + " " + std::string(tokens[2]));
    if (layout.texcoords) mesh.texcoords.emplace_back(values[n - 2], values[n - 1]);
  }

  const int vertex_count = static_cast<int>(num_vertices);
  const std::string index_range = "a vertex index in 0.." + std::to_string(vertex_count - 1);
  std::vector<int> corners;
  for (long long f = 0; f < num_faces; ++f) {
    RequireRecord(&file, &tokens,
                  "face " + std::to_string(f) + " of " + Plural(num_faces, "face", "faces"));
    int k = 0;
    if (!ParseInt(tokens[0], &k) || !IsDigits(tokens[0]))
      file.Fail("a face corner count (a non-negative integer)", tokens[0]);
    if (k < 3) file.Fail("a face with at least 3 corners", tokens[0]);
    // The corners, then optionally the face's colour: r g b or r g b a.
    const size_t extra = tokens.size() - 1 >= static_cast<size_t>(k) ? tokens.size() - 1 - k : 0;
    if (tokens.size() - 1 < static_cast<size_t>(k) || (extra != 0 && extra != 3 && extra != 4))
      file.Fail("a face line with " + std::to_string(k) +
                    " vertex indices (then optionally 3 or 4 colour values)",
                Plural(tokens.size() - 1, "value", "values") + " after the corner count");
    corners.clear();
    for (int c = 1; c <= k; ++c) {
      int index = -1;
      if (!ParseInt(tokens[c], &index) || !IsDigits(tokens[c]) || index >= vertex_count)
        file.Fail(index_range, tokens[c]);
      corners.push_back(index);
    }
    for (size_t c = k + 1; c < tokens.size(); ++c)
      file.ParseDouble(tokens[c], "a face colour value");
    // Fan triangulation keeps the corner order, as the OBJ and PLY readers do.
    for (int c = 1; c + 1 < k; ++c) mesh.faces.emplace_back(corners[0], corners[c], corners[c + 1]);
  }
  if (NextRecord(&file, &tokens))
    file.Fail("the end of the file after the " + Plural(num_faces, "face", "faces") +
                  " the header counts",
              tokens[0]);
  if (layout.texcoords) mesh.face_texcoords = mesh.faces;  // per-vertex texcoords
  return mesh;
}

}  // namespace deepcap
