#include "io/deformation_io.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"
#include "io/json_util.h"

namespace deepcap {
namespace {

constexpr const char* kFormat = "deepcap deformation v1";

Eigen::VectorXd ReadArray(const nlohmann::json& frame, const char* key, int num_nodes,
                          const std::string& where) {
  if (!frame.contains(key)) return Eigen::VectorXd::Zero(3 * num_nodes);
  const nlohmann::json& a = frame[key];
  if (!a.is_array() || static_cast<int>(a.size()) != 3 * num_nodes)
    throw Error(where + ": expected \"" + key + "\" with " + std::to_string(3 * num_nodes) +
                " numbers, found " + std::to_string(a.is_array() ? a.size() : 0));
  Eigen::VectorXd v(3 * num_nodes);
  for (int i = 0; i < 3 * num_nodes; ++i) {
    if (!a[i].is_number())
      throw Error(where + ": \"" + key + "\"[" + std::to_string(i) + "]: expected a number");
    v[i] = a[i].get<double>();
  }
  return v;
}

void AppendArray(const Eigen::VectorXd& v, std::string* out) {
  char buffer[32];
  *out += '[';
  for (int i = 0; i < v.size(); ++i) {
    std::snprintf(buffer, sizeof(buffer), i ? ",%.17g" : "%.17g", v[i]);
    *out += buffer;
  }
  *out += ']';
}

}  // namespace

DeformationSequence ParseDeformation(const std::string& name, const std::string& contents,
                                     int expected_nodes) try {
  const nlohmann::json json = ParseJson(name, contents);
  if (!json.is_object() || json.value("format", "") != kFormat)
    throw Error(name + ": expected \"format\": \"" + kFormat + "\"");
  if (!json.contains("nodes") || !json["nodes"].is_number_integer() || json["nodes"].get<int>() < 0)
    throw Error(name + ": expected \"nodes\": a node count");
  DeformationSequence sequence;
  sequence.num_nodes = json["nodes"].get<int>();
  if (expected_nodes >= 0 && sequence.num_nodes != expected_nodes)
    throw Error(name + ": expected " + std::to_string(expected_nodes) +
                " nodes (the graph's), found " + std::to_string(sequence.num_nodes));
  if (!json.contains("frames") || !json["frames"].is_object())
    throw Error(name + ": expected \"frames\": {\"<frame>\": {\"A\": [...], \"T\": [...]}}");
  for (const auto& [key, frame] : json["frames"].items()) {
    int index;
    if (!ParseInt(key, &index))
      throw Error(name + ": expected an integer frame key, found '" + PrintableExcerpt(key) + "'");
    const std::string where = name + ": frame " + key;
    if (!frame.is_object()) throw Error(where + ": expected an object");
    NodeDeformation& d = sequence.frames[index];
    d.euler = ReadArray(frame, "A", sequence.num_nodes, where);
    d.translation = ReadArray(frame, "T", sequence.num_nodes, where);
  }
  return sequence;
} catch (const nlohmann::json::exception& e) {
  ThrowJsonValueError(name, e);
}

DeformationSequence ReadDeformation(const std::string& path, int expected_nodes) {
  return ParseDeformation(path, ReadFileToString(path), expected_nodes);
}

void WriteDeformation(const std::string& path, const DeformationSequence& sequence) {
  std::string out = std::string("{\"format\": \"") + kFormat +
                    "\", \"nodes\": " + std::to_string(sequence.num_nodes) + ", \"frames\": {";
  bool first = true;
  for (const auto& [frame, d] : sequence.frames) {
    if (d.euler.size() != 3 * sequence.num_nodes || d.translation.size() != 3 * sequence.num_nodes)
      throw Error(path + ": frame " + std::to_string(frame) + " does not hold 3 values per node");
    out += first ? "\n" : ",\n";
    first = false;
    out += "\"" + std::to_string(frame) + "\": {\"A\": ";
    AppendArray(d.euler, &out);
    out += ", \"T\": ";
    AppendArray(d.translation, &out);
    out += "}";
  }
  out += "\n}}\n";
  WriteStringAtomically(path, out);
}

}  // namespace deepcap
