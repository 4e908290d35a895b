#include "solve/mvbl_progress.h"

#include <cmath>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace deepcap {
namespace {

nlohmann::json FrameToJson(const MvblProgressFrame& f) {
  const MvblFrameResult& r = f.result;
  return {{"frame", f.frame},
          {"dofs", std::vector<double>(r.dofs.data(), r.dofs.data() + r.dofs.size())},
          {"t", {r.translation.x(), r.translation.y(), r.translation.z()}},
          {"A", r.node_euler},
          {"T", r.node_translation},
          {"radius", r.deformation_radius},
          {"report", f.report}};
}

MvblProgressFrame FrameFromJson(const nlohmann::json& j) {
  MvblProgressFrame f;
  f.frame = j.at("frame");
  const std::vector<double> dofs = j.at("dofs");
  f.result.dofs = Eigen::Map<const Eigen::VectorXd>(dofs.data(), dofs.size());
  const std::vector<double> t = j.at("t");
  if (t.size() != 3) throw Error("t: expected 3 numbers");
  f.result.translation = Eigen::Vector3d(t[0], t[1], t[2]);
  f.result.node_euler = j.at("A").get<std::vector<double>>();
  f.result.node_translation = j.at("T").get<std::vector<double>>();
  // The deformation solver's trust region, which the next frame starts from (absent before it).
  f.result.deformation_radius = j.value("radius", 0.0);
  if (!std::isfinite(f.result.deformation_radius) || f.result.deformation_radius < 0)
    throw Error("radius: expected a non-negative number");
  f.report = j.at("report");
  // The status decides how the next frame starts (after an initial pose, as a first frame).
  f.result.status = f.report.value("status", std::string(kMvblFitted));
  f.result.warnings = f.report.value("warnings", std::vector<std::string>());
  return f;
}

}  // namespace

std::string MvblProgressPath(const std::string& out) { return out + "/mvbl_progress.jsonl"; }

nlohmann::json MvblProgressHeader(const MvblRequest& r) {
  nlohmann::json header = {
      {"format", kMvblProgressFormat},
      {"dataset", std::filesystem::absolute(r.dataset).lexically_normal().string()},
      {"frames", r.frames},
      {"cameras", r.cameras},
      {"graph", r.graph},
      {"stages", r.stages},
      {"pose_iterations", r.pose_iterations},
      {"deformation_iterations", r.deformation_iterations},
      {"refine_iterations", r.refine_iterations},
      {"refine_keypoint_weight", r.refine_keypoint_weight},
      {"hand_iterations", r.hand_iterations},
      {"hand_prior_weight", r.hand_prior_weight},
      {"hand_limit_weight", r.hand_limit_weight},
      {"pose_solver", r.pose_solver},
      {"deformation_solver", r.deformation_solver},
      {"weights",
       {r.keypoint_weight, r.silhouette_weight, r.arap_weight, r.keypoint_graph_weight,
        r.data_to_model}}};
  if (!r.init.empty())
    header["init"] = std::filesystem::absolute(r.init).lexically_normal().string();
  return header;
}

std::vector<MvblProgressFrame> ReadMvblProgress(const std::string& path,
                                                const nlohmann::json& header) {
  std::vector<MvblProgressFrame> done;
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return done;
  // A header cut by a kill (as the writer made it before writing it atomically): nothing fitted.
  const std::string expected = header.dump();
  if (in.eof() && line.size() < expected.size() && expected.compare(0, line.size(), line) == 0)
    return done;
  // A discarded (unparsable) value compares unequal to nothing, hence the explicit test.
  const nlohmann::json found = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (found.is_discarded() || found != header)
    throw Error(path +
                ":1: expected the progress of this request (same dataset, frames, "
                "cameras, graph, stages and settings); remove it or pass --resume=false");
  std::vector<std::string> kept = {line};
  const std::vector<int> frames = header.at("frames");
  while (done.size() < frames.size() && std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("frame") ||
        j["frame"] != frames[done.size()])
      break;
    try {
      done.push_back(FrameFromJson(j));
    } catch (const std::exception&) {  // a line cut where it still parses: like a torn one
      break;
    }
    kept.push_back(line);
  }
  WriteFileAtomically(path, [&](std::ostream& os) {
    for (const std::string& k : kept) os << k << "\n";
  });
  return done;
}

MvblProgressWriter::MvblProgressWriter(const std::string& path, const nlohmann::json& header,
                                       bool append)
    : path_(path) {
  if (!append) WriteStringAtomically(path, header.dump() + "\n");
  fd_ = open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0)
    throw Error(path + ": cannot write the progress file (" + std::strerror(errno) + ")");
}

MvblProgressWriter::~MvblProgressWriter() {
  if (fd_ >= 0) close(fd_);
}

void MvblProgressWriter::Write(const MvblProgressFrame& frame) {
  const std::string line = FrameToJson(frame).dump() + "\n";
  for (size_t done = 0; done < line.size();) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw Error(path_ + ": cannot write the progress file (" +
                  std::strerror(n < 0 ? errno : ENOSPC) + ")");
    done += static_cast<size_t>(n);
  }
}

void MvblProgressWriter::Remove() {
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  std::filesystem::remove(path_);
}

}  // namespace deepcap
