#include "io/points_json.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/text_file.h"
#include "io/json_util.h"

namespace deepcap {

FramePoints ParseFramePoints(const std::string& name, const std::string& contents) try {
  const nlohmann::json json = ParseJson(name, contents);
  if (!json.is_object()) throw Error(name + ": expected an object {\"<frame>\": {...}}");
  FramePoints result;
  for (const auto& [frame_key, points] : json.items()) {
    int frame;
    if (!ParseInt(frame_key, &frame))
      throw Error(name + ": expected an integer frame key, found '" + PrintableExcerpt(frame_key) +
                  "'");
    if (!points.is_object()) throw Error(name + ": frame " + frame_key + ": expected an object");
    NamedPoints& named = result[frame];
    for (const auto& [point_name, xyz] : points.items()) {
      const std::string where =
          name + ": frame " + frame_key + ", '" + PrintableExcerpt(point_name) + "'";
      if (!xyz.is_array() || xyz.size() != 3 || !xyz[0].is_number() || !xyz[1].is_number() ||
          !xyz[2].is_number())
        throw Error(where + ": expected [x, y, z] numbers, found '" + DescribeJson(xyz) + "'");
      const Eigen::Vector3d p(xyz[0].get<double>(), xyz[1].get<double>(), xyz[2].get<double>());
      if (!(p.cwiseAbs().maxCoeff() <= kMaxPointMillimetres))
        throw Error(where + ": expected coordinates within +-1e7 mm, found '" + DescribeJson(xyz) +
                    "'");
      named.emplace_back(point_name, p);
    }
  }
  return result;
} catch (const nlohmann::json::exception& e) {
  ThrowJsonValueError(name, e);
}

FramePoints ReadFramePoints(const std::string& path) {
  return ParseFramePoints(path, ReadFileToString(path));
}

void WriteFramePoints(const std::string& path, const FramePoints& points) {
  // Keys in frame order; nlohmann sorts object keys as strings, so build the text by hand.
  std::string out = "{\n";
  bool first_frame = true;
  char buffer[96];
  for (const auto& [frame, named] : points) {
    if (!first_frame) out += ",\n";
    first_frame = false;
    out += " \"" + std::to_string(frame) + "\": {";
    for (size_t i = 0; i < named.size(); ++i) {
      const Eigen::Vector3d& p = named[i].second;
      std::snprintf(buffer, sizeof(buffer), "[%.17g, %.17g, %.17g]", p[0], p[1], p[2]);
      out += (i ? ", " : "") + nlohmann::json(named[i].first).dump() + ": " + buffer;
    }
    out += "}";
  }
  out += "\n}\n";
  WriteStringAtomically(path, out);
}

}  // namespace deepcap
