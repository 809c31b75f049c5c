#pragma once
/// @file
/// FNV-1a (64 bit): the one hash of the tool, for the identity of input
/// files (provenance) and of a run's name (its seed).

#include <cstdint>
#include <string>
#include <vector>

namespace apverify::model {

constexpr uint64_t kFnvOffset = 1469598103934665603ull;

/// FNV-1a of `bytes`, continuing from `h`.
uint64_t Fnv1a64(const std::string& bytes, uint64_t h = kFnvOffset);

/// FNV-1a of the contents of `files` in order (a 0xff byte after each), as
/// 16 hex digits. A file that cannot be read contributes nothing but its
/// separator.
std::string HashFiles(const std::vector<std::string>& files);

}  // namespace apverify::model
