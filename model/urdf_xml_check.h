#pragma once
// Internal to apverify_model: the checks on a URDF's XML (tinyxml2) before
// urdfdom reads it, for what urdfdom would take wrongly or leak on.
#include <map>
#include <string>
#include <vector>

namespace tinyxml2 {
class XMLElement;
}

namespace apverify::model::internal {

/// The links and joints of a URDF's <robot>, as tinyxml2 reads them.
struct UrdfXmlIndex {
  std::vector<std::string> link_order, joint_order;  ///< document order
  std::map<std::string, int> line;                   ///< "link:NAME", "joint:NAME" -> line
};

/// Indexes the links and joints of `robot` into *index and checks them,
/// appending to *errors located messages (`file`:line): every link and joint
/// has a non-empty name, and the joints form a tree (no link with two parent
/// joints, no joint from a link to itself, no cycle). False if it appended any.
bool CheckUrdfXml(const tinyxml2::XMLElement& robot, const std::string& file,
                  UrdfXmlIndex* index, std::vector<std::string>* errors);

}  // namespace apverify::model::internal
