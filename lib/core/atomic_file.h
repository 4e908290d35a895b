// Writes files under a temporary name and renames them on success, so a failure (a full disk, a
// kill) never leaves a half-written output behind; and the checks long commands make of their
// output folder before they start.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace deepcap {

// Calls `write` with a stream to TemporaryPathFor(path), then renames it to `path`. If `write`
// throws or the stream fails (checked after the flush and after the close, so ENOSPC or EFBIG is
// seen), the temporary file is removed, `path` is left as it was and an Error "PATH: cannot write
// the file (REASON)" is thrown.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Same for a whole string.
void WriteStringAtomically(const std::string& path, const std::string& contents);

// A temporary path next to `path` for writers that need a file name (OpenCV, assimp):
// "DIR/.<stem>.tmp<pid><extension>".
std::string TemporaryPathFor(const std::string& path);

// Whether `file_name` (no folder) is a TemporaryPathFor name of a process that no longer runs,
// i.e. one a killed run left behind.
bool IsStaleTemporary(const std::string& file_name);

// Removes the stale temporaries (IsStaleTemporary) in `folder` and in its subfolders down to
// `depth` levels, so a resumed run's outputs hold only what an uninterrupted run writes. A
// missing folder is fine. Returns how many were removed.
int RemoveStaleTemporaries(const std::string& folder, int depth = 2);

// Before a long command starts: throws Error "FOLDER: cannot create files in the output folder
// (REASON)" unless a file can be created and written in `folder`, or, when it does not exist yet,
// in the nearest existing folder above it (where it will be created). Then removes the stale
// temporaries of killed runs in it (RemoveStaleTemporaries).
void CheckOutputFolder(const std::string& folder);

// Renames `from` to `to`, throwing Error on failure.
void RenameFile(const std::string& from, const std::string& to);

}  // namespace deepcap
