#pragma once
#include <string>

namespace apverify::reports {

/// Writes `contents` to `path` atomically: into a temporary file beside it,
/// flushed, then renamed over `path`. A run killed midway leaves the old file
/// (or none), never a half-written one.
/// @throws std::runtime_error naming the path and the system's reason.
void WriteFileAtomically(const std::string& path, const std::string& contents);

/// Creates a folder and its parents. @throws std::runtime_error naming it.
void MakeDirectories(const std::string& path);

}  // namespace apverify::reports
