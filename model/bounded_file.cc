#include "model/bounded_file.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace apverify::model {
namespace {

const char* KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes the descriptor on every path out.
struct Fd {
  int fd{-1};
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string ReadBoundedFile(const std::string& path, std::uintmax_t max_bytes) {
  const std::string at = "'" + path + "'";
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the fstat below
  // then refuses it before anything is read.
  Fd f;
  f.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (f.fd < 0) {
    const int err = errno;
    throw FileError(at + ": " + (err == ENOENT ? "does not exist" : std::strerror(err)) +
                    "; the file must exist and be readable");
  }
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw FileError(at + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw FileError(at + ": is " + std::string(KindOf(st.st_mode)) +
                    "; only regular files are read");
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_bytes)
    throw FileError(at + ": size " + std::to_string(size) + " bytes is over the limit of " +
                    std::to_string(max_bytes) + " bytes");
  std::string bytes(static_cast<size_t>(size), '\0');
  size_t got = 0;
  while (got < bytes.size()) {
    const ssize_t n = ::read(f.fd, bytes.data() + got, bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw FileError(at + ": read failed: " + std::strerror(errno));
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  if (got != bytes.size())
    throw FileError(at + ": changed while being read (" + std::to_string(got) + " of " +
                    std::to_string(bytes.size()) + " bytes)");
  return bytes;
}

}  // namespace apverify::model
