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

/// Makes `path` a folder the tool can write into (creating it and its
/// parents) and proves it by creating and removing a file there: a command
/// calls it before any computation, so that a bad --out is bad input (exit
/// 2), not a failure found after the work.
/// @throws model::InputError naming `option`, the path and the reason (a
///         file, not a folder; cannot be created; not writable).
void PrepareOutputFolder(const std::string& path, const std::string& option = "--out");

/// The same check without creating anything: `path`, or the nearest folder
/// above it that exists, must be a folder the tool can write into. For a
/// command that loads its inputs after this (a bad input then leaves no
/// folder behind) and calls PrepareOutputFolder once they are loaded.
/// @throws model::InputError as PrepareOutputFolder does.
void CheckOutputFolder(const std::string& path, const std::string& option = "--out");

}  // namespace apverify::reports
