#include "core/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace deepcap {

std::string TemporaryPathFor(const std::string& path) {
  // Keep the extension last so writers that pick a format from it still work.
  std::filesystem::path p(path);
  std::string stem = p.stem().string();
  std::string tmp_name = "." + stem + ".tmp" + std::to_string(getpid()) + p.extension().string();
  return (p.parent_path() / tmp_name).string();
}

void RenameFile(const std::string& from, const std::string& to) {
  std::error_code error;
  std::filesystem::rename(from, to, error);
  if (error) {
    std::filesystem::remove(from, error);
    throw Error(to + ": cannot write file (rename failed)");
  }
}

void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = TemporaryPathFor(path);
  try {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw Error(path + ": cannot open file for writing");
    write(out);
    out.flush();
    if (!out) throw Error(path + ": write failed");
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  RenameFile(tmp, path);
}

void WriteStringAtomically(const std::string& path, const std::string& contents) {
  WriteFileAtomically(path, [&](std::ostream& out) { out << contents; });
}

}  // namespace deepcap
