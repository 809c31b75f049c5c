#include "reports/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "model/yaml_reader.h"

#include <fcntl.h>
#include <unistd.h>

namespace apverify::reports {

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0)
    throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error(path + ": cannot write: " + why);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": cannot write: " + why);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": cannot write: " + why);
  }
}

void MakeDirectories(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw std::runtime_error(path + ": cannot create the folder: " + ec.message());
}

namespace {

// Creates and removes a file in `dir` (a folder): the proof it is writable
// (access(2) says yes to root even on a read-only mount).
void ProbeWritable(const std::string& dir, const std::string& at) {
  const std::string probe = dir + "/.apverify-write-check-" + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0)
    throw model::InputError({at + "the folder " + dir + " is not writable: " +
                             std::strerror(errno)});
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace

void CheckOutputFolder(const std::string& path, const std::string& option) {
  namespace fs = std::filesystem;
  const std::string at = option + " = " + path + ": ";
  if (path.empty()) throw model::InputError({option + " is empty; it must name a folder"});
  fs::path p = path;
  std::error_code ec;
  while (!fs::exists(fs::symlink_status(p, ec)) && p.has_parent_path() && p.parent_path() != p)
    p = p.parent_path();
  if (!fs::exists(fs::symlink_status(p, ec))) p = ".";  // a relative path's first part
  if (!fs::is_directory(p, ec)) {
    if (p == fs::path(path))
      throw model::InputError({at + "is a file, not a folder; " + option +
                               " names the folder the outputs are written into"});
    throw model::InputError({at + "cannot create the folder: " + p.string() +
                             " is a file, not a folder"});
  }
  ProbeWritable(p.string(), at);
}

void PrepareOutputFolder(const std::string& path, const std::string& option) {
  CheckOutputFolder(path, option);
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec)
    throw model::InputError({option + " = " + path + ": cannot create the folder: " +
                             ec.message()});
  ProbeWritable(path, option + " = " + path + ": ");
}

}  // namespace apverify::reports
