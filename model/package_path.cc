#include "model/package_path.h"

#include <cstdlib>
#include <filesystem>
#include <utility>

#include <tinyxml2.h>

#include "model/bounded_file.h"

namespace apverify::model {
namespace {

namespace fs = std::filesystem;

// True if DIR/package.xml is a ROS package manifest whose <name> is `name`.
bool ManifestNames(const fs::path& dir, const std::string& name) {
  std::error_code ec;
  const fs::path manifest = dir / "package.xml";
  if (!fs::is_regular_file(manifest, ec)) return false;
  try {
    const std::string text = ReadBoundedFile(manifest.string(), std::uintmax_t{1} << 20);
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) return false;
    const tinyxml2::XMLElement* package = doc.FirstChildElement("package");
    const tinyxml2::XMLElement* n = package ? package->FirstChildElement("name") : nullptr;
    return n && n->GetText() && std::string(n->GetText()) == name;
  } catch (const FileError&) {
    return false;
  }
}

std::string LastComponent(const std::string& dir) {
  fs::path p(dir);
  while (!p.empty() && p.filename().empty()) p = p.parent_path();  // trailing '/'
  return p.filename().string();
}

}  // namespace

static std::vector<std::string>& CommandLinePackagePaths() {
  static std::vector<std::string> dirs;
  return dirs;
}

void SetCommandLinePackagePaths(std::vector<std::string> dirs) {
  CommandLinePackagePaths() = std::move(dirs);
}

std::vector<PackageDir> PackageSearchPath(const std::vector<std::string>& package_paths,
                                          bool use_ros_package_path) {
  std::vector<PackageDir> out;
  for (const auto& d : package_paths)
    if (!d.empty()) out.push_back({d, "package_path"});
  for (const auto& d : CommandLinePackagePaths())
    if (!d.empty()) out.push_back({d, "--package-path"});
  if (use_ros_package_path) {
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
      std::string s(env);
      for (size_t begin = 0; begin <= s.size();) {
        size_t end = s.find(':', begin);
        if (end == std::string::npos) end = s.size();
        if (end > begin) out.push_back({s.substr(begin, end - begin), "ROS_PACKAGE_PATH"});
        begin = end + 1;
      }
    }
  }
  return out;
}

std::string ResolveFileReference(const std::string& reference, const std::string& base_dir,
                                 const std::vector<PackageDir>& search) {
  const std::string kPackage = "package://", kFile = "file://";
  if (reference.compare(0, kPackage.size(), kPackage) == 0) {
    const std::string rest = reference.substr(kPackage.size());
    const size_t slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    if (name.empty())
      throw PackageError("'" + reference + "': names no package (package://NAME/path)");
    std::string looked;
    for (const PackageDir& d : search) {
      std::error_code ec;
      if (LastComponent(d.dir) == name || ManifestNames(d.dir, name))
        if (fs::is_directory(d.dir, ec)) return (fs::path(d.dir) / inside).string();
      const fs::path candidate = fs::path(d.dir) / name;
      if (fs::is_directory(candidate, ec)) return (candidate / inside).string();
      looked += (looked.empty() ? "" : ", ") + d.dir + " (itself, or " + candidate.string() +
                "; from " + d.origin + ")";
    }
    if (search.empty())
      throw PackageError("'" + reference + "': package '" + name +
                         "' not found: no package folders to search (give --package-path DIR "
                         "or set ROS_PACKAGE_PATH)");
    throw PackageError("'" + reference + "': package '" + name + "' not found; looked in " +
                       looked + "; a package NAME is a folder DIR/NAME, or a folder DIR named "
                       "NAME or whose package.xml names it");
  }
  std::string path = reference;
  if (reference.compare(0, kFile.size(), kFile) == 0) {
    path = reference.substr(kFile.size());
  } else {
    const size_t colon = reference.find("://");
    if (colon != std::string::npos)
      throw PackageError("'" + reference + "': scheme '" + reference.substr(0, colon) +
                         "://' is not supported; use package://, file:// or a path");
  }
  if (path.empty()) throw PackageError("'" + reference + "': names no file");
  const fs::path p(path);
  return p.is_absolute() ? p.lexically_normal().string()
                         : (fs::path(base_dir) / p).lexically_normal().string();
}

}  // namespace apverify::model
