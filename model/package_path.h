#pragma once
// Resolving the file references of a URDF: package://NAME/REST, file://PATH
// and plain paths.
#include <stdexcept>
#include <string>
#include <vector>

namespace apverify::model {

/// A reference that cannot be resolved. The message names the package (or
/// scheme) and every place that was searched.
class PackageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A folder where packages are looked up, and where it came from (for messages).
struct PackageDir {
  std::string dir;
  std::string origin;  ///< "--package-path" or "ROS_PACKAGE_PATH"
};

/// Folders the command line gives for every robot the run loads (a
/// scenario's, a config's): `--package-path DIR` on the scenario commands.
/// Set once, before anything is loaded (not thread-safe against loads).
void SetCommandLinePackagePaths(std::vector<std::string> dirs);

/// The folders to search, in order: `package_paths` as given (a robot
/// block's package_path, or --package-path of the model commands), then
/// those of SetCommandLinePackagePaths, then (if `use_ros_package_path`) the
/// colon-separated entries of the environment variable ROS_PACKAGE_PATH.
/// Empty entries are skipped.
std::vector<PackageDir> PackageSearchPath(const std::vector<std::string>& package_paths,
                                          bool use_ros_package_path);

/// Resolves a URDF file reference to a path:
///  - package://NAME/REST: for each folder DIR in order, the package is DIR
///    itself if DIR's last component is NAME or DIR/package.xml has
///    <name>NAME</name>, else DIR/NAME if that is a folder; the first match
///    wins (no recursive search, unlike ROS 1's rospack);
///  - file:///abs/path is that path; file://rel/path and a relative path are
///    relative to `base_dir` (the URDF's folder); an absolute path is itself.
/// Whether the file exists is not checked here (the reader reports it).
/// @throws PackageError naming the package and every place looked in, or an
///         unsupported scheme (http://, model://, ...).
std::string ResolveFileReference(const std::string& reference, const std::string& base_dir,
                                 const std::vector<PackageDir>& search);

}  // namespace apverify::model
