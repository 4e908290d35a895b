// Writes files under a temporary name and renames them on success, so a failure never leaves a
// half-written output behind.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace deepcap {

// Calls `write` with a stream to "<path>.tmp.<pid>", then renames it to `path`. If `write` throws
// or the stream fails, the temporary file is removed and an Error naming `path` is thrown.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Same for a whole string.
void WriteStringAtomically(const std::string& path, const std::string& contents);

// A temporary path next to `path` for writers that need a file name (OpenCV, assimp).
std::string TemporaryPathFor(const std::string& path);

// Renames `from` to `to`, throwing Error on failure.
void RenameFile(const std::string& from, const std::string& to);

}  // namespace deepcap
