#pragma once
// Reading input files that a user names (URDF, SRDF, meshes, package.xml)
// without trusting them: only regular files, and only up to a size cap.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace apverify::model {

/// Largest input file the tool reads [bytes] (256 MiB).
constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{256} << 20;

/// A file that cannot be read safely. The message names the file and the rule.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The whole content of `path`, which must be a regular file (a symlink is
/// followed to its target) of at most `max_bytes`. A FIFO, a device such as
/// /dev/zero or a directory is refused without reading from it (the file is
/// opened non-blocking and checked with fstat before any read).
/// @throws FileError naming the file, what it is and the rule.
std::string ReadBoundedFile(const std::string& path,
                            std::uintmax_t max_bytes = kMaxInputFileBytes);

}  // namespace apverify::model
