#include "io/skeletool_skin.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"
#include "io/skeletool_text.h"

namespace deepcap {
namespace {

constexpr const char* kHeader = "Skeletool character skinning file V1.0";

bool IsKeywordLine(const std::vector<std::string_view>& tokens, std::string_view keyword) {
  std::vector<std::string_view> words;
  SplitTokens(keyword, &words);
  return tokens.size() == words.size() && TokensStartWith(tokens, keyword);
}

struct VertexLine {
  int number;  // line number in the file
  std::vector<std::string_view> tokens;
};

// The writer of the public sample (ddc.skin) printed each vertex index without a space after the
// previous weight: "5513 2 0.3980495513 3 ..." is vertex 5513 with weight 0.398049 for bone 2,
// and "2.55001e-0710" is 2.55001e-07 of vertex 10. Tokens still read as `vIdx (bone weight)*`, but
// every weight except a line's last ends with the line's index. A file is taken to be written so
// when that holds for at least ten lines with two or more influences (a coincidence over so many
// lines is implausible) and fails on at most one line in a hundred more: those few are malformed
// and reported at their own line, not as a bad weight of the first glued line. The suffixes are
// then removed.
bool HasGluedVertexIndices(const std::vector<VertexLine>& lines) {
  int matched = 0, mismatched = 0;
  for (const VertexLine& line : lines) {
    if (line.tokens.size() < 5) continue;
    const std::string_view index = line.tokens[0];
    bool glued = true;
    for (size_t k = 2; glued && k + 2 < line.tokens.size(); k += 2) {
      const std::string_view weight = line.tokens[k];
      double value;
      glued = weight.size() > index.size() &&
              weight.substr(weight.size() - index.size()) == index &&
              ParseDouble(weight.substr(0, weight.size() - index.size()), &value);
    }
    ++(glued ? matched : mismatched);
  }
  return matched >= 10 && mismatched <= 1 + matched / 100;
}

Skin ParseSkin(TextFile* file, const Skeleton& skeleton, int expected_vertices) {
  Skin skin;
  ExpectSkeletoolHeader(file, kHeader);
  std::vector<std::string_view> tokens;
  file->RequireTokens(&tokens, "'bones:'");
  if (!IsKeywordLine(tokens, "bones:")) file->Fail("'bones:'", JoinTokens(tokens));

  file->RequireTokens(&tokens, "a line of bone names");
  // An empty bone line is skipped by the tokenizer; then this already is the weights keyword.
  const bool no_bones = IsKeywordLine(tokens, "vertex weights:");
  if (!no_bones) {
    for (std::string_view token : tokens) {
      const std::string name(token);
      // A bone is named by its joint's prefix; the last match is the joint that carries the whole
      // bone transformation (e.g. "Spine4" -> Spine4_rx). Exact names win.
      const int joint = skeleton.ResolveJoint(name, /*last_match=*/true);
      if (joint < 0) file->Fail("a bone name that is a joint name or the start of one", name);
      skin.bone_names.push_back(name);
      skin.bone_joint.push_back(joint);
    }
    file->RequireTokens(&tokens, "'vertex weights:'");
    if (!IsKeywordLine(tokens, "vertex weights:")) {
      file->Fail("'vertex weights:'", JoinTokens(tokens));
    }
  }

  // First pass: the lines and their structure; numbers are parsed once the writer is known.
  std::vector<VertexLine> lines;
  while (file->NextTokens(&tokens)) {
    const int vertex = static_cast<int>(lines.size());
    if (expected_vertices >= 0 && vertex >= expected_vertices) {
      file->Fail("no more than " + std::to_string(expected_vertices) + " vertex weight lines",
                 JoinTokens(tokens).substr(0, 40));
    }
    if (tokens.size() % 2 == 0) {
      file->Fail("'vIdx' followed by (boneIdx weight) pairs", JoinTokens(tokens));
    }
    const int index = file->ParseInt(tokens[0], "vertex index");
    if (index != vertex) file->Fail("vertex index " + std::to_string(vertex), tokens[0]);
    lines.push_back({file->line_number(), tokens});
  }
  if (expected_vertices >= 0 && static_cast<int>(lines.size()) != expected_vertices) {
    file->Fail(std::to_string(expected_vertices) + " vertex weight lines (one per mesh vertex)",
               std::to_string(lines.size()));
  }

  const bool glued = HasGluedVertexIndices(lines);
  const int num_bones = skin.NumBones();
  std::vector<std::pair<int, double>> influences;
  for (const VertexLine& line : lines) {
    const std::string_view index_text = line.tokens[0];
    influences.clear();
    for (size_t k = 1; k < line.tokens.size(); k += 2) {
      int bone;
      if (!ParseInt(line.tokens[k], &bone)) {
        ThrowFileError(file->name(), line.number, "bone index (an integer)",
                       std::string(line.tokens[k]));
      }
      if (bone < 0 || bone >= num_bones) {
        ThrowFileError(file->name(), line.number,
                       "a bone index in [0, " + std::to_string(num_bones) + ")",
                       std::string(line.tokens[k]));
      }
      std::string_view weight_text = line.tokens[k + 1];
      const bool has_suffix = glued && k + 2 < line.tokens.size();
      if (has_suffix) {
        if (weight_text.size() <= index_text.size() ||
            weight_text.substr(weight_text.size() - index_text.size()) != index_text) {
          ThrowFileError(file->name(), line.number,
                         "skin weight (a number) followed by the vertex index " +
                             std::string(index_text) + ", as everywhere else in this file",
                         std::string(line.tokens[k + 1]));
        }
        weight_text.remove_suffix(index_text.size());
      }
      double weight;
      if (!ParseDouble(weight_text, &weight)) {
        ThrowFileError(file->name(), line.number,
                       has_suffix ? "skin weight (a finite number) followed by the vertex index " +
                                        std::string(index_text)
                                  : std::string("skin weight (a finite number)"),
                       std::string(line.tokens[k + 1]));
      }
      influences.emplace_back(bone, weight);
    }
    skin.AddVertex(influences);
  }
  return skin;
}

}  // namespace

Skin ReadSkeletoolSkin(const std::string& path, const Skeleton& skeleton, int expected_vertices) {
  TextFile file(path);
  return ParseSkin(&file, skeleton, expected_vertices);
}

Skin ParseSkeletoolSkin(const std::string& name, std::string contents, const Skeleton& skeleton,
                        int expected_vertices) {
  TextFile file(name, std::move(contents));
  return ParseSkin(&file, skeleton, expected_vertices);
}

void WriteSkeletoolSkin(const std::string& path, const Skin& skin) {
  const int num_bones = skin.NumBones();
  if (skin.vertex_begin.empty() || skin.vertex_begin.front() != 0 ||
      skin.vertex_begin.back() != static_cast<int>(skin.influence_bone.size()) ||
      skin.influence_bone.size() != skin.influence_weight.size()) {
    throw Error(path + ": cannot write skin: inconsistent influence arrays");
  }
  std::string out = std::string(kHeader) + "\nbones:\n   ";
  for (const std::string& name : skin.bone_names) {
    CheckWritableName(path, "bone", name);
    out += ' ' + name;
  }
  out += "\nvertex weights:\n";
  for (int i = 0; i < skin.NumVertices(); ++i) {
    out += std::to_string(i);
    for (int k = skin.vertex_begin[i]; k < skin.vertex_begin[i + 1]; ++k) {
      const int bone = skin.influence_bone[k];
      if (bone < 0 || bone >= num_bones) {
        throw Error(path + ": cannot write skin: vertex " + std::to_string(i) +
                    " names bone index " + std::to_string(bone) + " of " +
                    std::to_string(num_bones));
      }
      out += ' ' + std::to_string(bone) + ' ';
      AppendDouble(&out, skin.influence_weight[k]);
    }
    out += '\n';
  }
  WriteStringAtomically(path, out);
}

}  // namespace deepcap
