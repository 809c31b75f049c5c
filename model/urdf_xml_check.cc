// The checks on a URDF's XML before urdfdom reads it (urdf_xml_check.h).
#include "model/urdf_xml_check.h"

#include <tinyxml2.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace apverify::model::internal {
namespace {

// The links' parents by their joints must form a tree: urdfdom links a
// child into its parent's child_links before it checks, so a URDF whose
// joints close a cycle left a shared_ptr cycle (a leak in urdfdom, found by
// the URDF fuzzer). Checked on the XML before urdfdom sees it.
bool JointsFormATree(const tinyxml2::XMLElement& robot, const std::string& file,
                     std::vector<std::string>* errors) {
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child -> parent, joint
  const size_t before = errors->size();
  for (auto* e = robot.FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const char* name = e->Attribute("name");
    const auto* p = e->FirstChildElement("parent");
    const auto* c = e->FirstChildElement("child");
    const char* parent = p ? p->Attribute("link") : nullptr;
    const char* child = c ? c->Attribute("link") : nullptr;
    if (!name || !parent || !child) continue;  // urdfdom reports these
    const std::string at = file + ":" + std::to_string(e->GetLineNum()) + ": joint '" + name +
                           "': ";
    if (std::string(parent) == child) {
      errors->push_back(at + "joins link '" + child + "' to itself");
      continue;
    }
    if (!parent_of.emplace(child, std::make_pair(parent, name)).second) {
      errors->push_back(at + "link '" + child + "' already has a parent joint ('" +
                        parent_of[child].second + "'); a link has at most one");
      continue;
    }
  }
  for (const auto& [child, pj] : parent_of) {
    std::string at = pj.first;
    for (size_t steps = 0; steps <= parent_of.size(); ++steps) {
      if (at == child) {
        errors->push_back(file + ": joint '" + pj.second + "' closes a cycle of joints "
                          "through link '" + child + "' (the links must form a tree)");
        return false;  // one cycle named is enough
      }
      auto it = parent_of.find(at);
      if (it == parent_of.end()) break;
      at = it->second.first;
    }
  }
  return errors->size() == before;
}

}  // namespace

bool CheckUrdfXml(const tinyxml2::XMLElement& robot, const std::string& file,
                  UrdfXmlIndex* index, std::vector<std::string>* errors) {
  // Every link and joint needs a name: urdfdom (through TinyXML) took a
  // <link> without one as a link named "" and made it the root, which is no
  // link of the document's order (found by the URDF fuzzer).
  const size_t before = errors->size();
  for (auto* e = robot.FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag != "link" && tag != "joint") continue;
    const char* name = e->Attribute("name");
    if (!name || !*name) {
      errors->push_back(file + ":" + std::to_string(e->GetLineNum()) + ": <" + tag + "> has " +
                        (name ? "an empty name" : "no name attribute") +
                        "; every link and joint needs a non-empty name");
      continue;
    }
    (tag == "link" ? index->link_order : index->joint_order).push_back(name);
    index->line[tag + ":" + name] = e->GetLineNum();
  }
  return errors->size() == before && JointsFormATree(robot, file, errors);
}

}  // namespace apverify::model::internal
