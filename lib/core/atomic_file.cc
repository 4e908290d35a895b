#include "core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace deepcap {
namespace fs = std::filesystem;

std::string TemporaryPathFor(const std::string& path) {
  // Keep the extension last so writers that pick a format from it still work.
  fs::path p(path);
  std::string stem = p.stem().string();
  std::string tmp_name = "." + stem + ".tmp" + std::to_string(getpid()) + p.extension().string();
  return (p.parent_path() / tmp_name).string();
}

void RenameFile(const std::string& from, const std::string& to) {
  std::error_code error;
  fs::rename(from, to, error);
  if (error) {
    fs::remove(from, error);
    throw Error(to + ": cannot write file (rename failed)");
  }
}

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = TemporaryPathFor(path);
  auto fail = [&](const char* what, int error) {
    std::remove(tmp.c_str());
    throw Error(path + ": " + what + (error ? std::string(" (") + std::strerror(error) + ")" : ""));
  };
  try {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) fail("cannot open file for writing", errno);
    errno = 0;
    write(out);
    out.flush();
    if (!out) fail("cannot write the file", errno);
    // close() writes what flush() left and reports a failing close (NFS, quotas).
    out.close();
    if (out.fail()) fail("cannot write the file", errno);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  RenameFile(tmp, path);
}

void WriteStringAtomically(const std::string& path, const std::string& contents) {
  WriteFileAtomically(path, [&](std::ostream& out) { out << contents; });
}

bool IsStaleTemporary(const std::string& name) {
  // "." + stem + ".tmp" + pid + extension, as TemporaryPathFor makes it.
  if (name.size() < 6 || name[0] != '.') return false;
  for (size_t at = name.find(".tmp", 1); at != std::string::npos; at = name.find(".tmp", at + 1)) {
    size_t end = at + 4;
    while (end < name.size() && name[end] >= '0' && name[end] <= '9') ++end;
    if (end == at + 4 || end - at - 4 > 9) continue;
    // The rest is an extension (".jpg") or nothing.
    if (end != name.size() && (name[end] != '.' || name.find('.', end + 1) != std::string::npos))
      continue;
    const pid_t pid = static_cast<pid_t>(std::stol(name.substr(at + 4, end - at - 4)));
    if (pid <= 0 || pid == getpid()) return false;
    return kill(pid, 0) != 0 && errno == ESRCH;
  }
  return false;
}

int RemoveStaleTemporaries(const std::string& folder, int depth) {
  int removed = 0;
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    const fs::path& path = it->path();
    std::error_code kind_error;
    if (it->is_directory(kind_error) && !it->is_symlink(kind_error)) {
      if (depth > 0) removed += RemoveStaleTemporaries(path.string(), depth - 1);
    } else if (IsStaleTemporary(path.filename().string())) {
      std::error_code remove_error;
      removed += fs::remove(path, remove_error) ? 1 : 0;
    }
  }
  return removed;
}

void CheckOutputFolder(const std::string& folder) {
  auto fail = [&](const std::string& reason) {
    throw Error(folder + ": cannot create files in the output folder (" + reason + ")");
  };
  // The folder, or the nearest existing folder above it, where it will be created.
  fs::path probe_in = fs::absolute(folder).lexically_normal();
  std::error_code error;
  while (!fs::exists(probe_in, error) && probe_in.has_parent_path() &&
         probe_in.parent_path() != probe_in)
    probe_in = probe_in.parent_path();
  if (!fs::is_directory(probe_in, error)) fail(probe_in.string() + " is not a folder");
  // A real file, written, so a full disk is seen too (permissions alone would not tell); named
  // as a temporary, so one a kill left behind is removed as stale.
  const std::string probe = TemporaryPathFor((probe_in / "deepcap_write_check").string());
  const int fd = open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (fd < 0) fail(std::strerror(errno));
  const bool written = ::write(fd, "\n", 1) == 1;
  const int write_error = errno;
  const bool closed = close(fd) == 0;
  const int close_error = errno;
  std::remove(probe.c_str());
  if (!written) fail(std::strerror(write_error));
  if (!closed) fail(std::strerror(close_error));
  if (fs::exists(folder, error)) RemoveStaleTemporaries(folder);
}

}  // namespace deepcap
