#include "model/srdf.h"

#include <sstream>

#include <tinyxml2.h>

#include "model/bounded_file.h"
#include "model/mesh_formats.h"  // ParseNumber

namespace apverify::model::internal {
namespace {

std::string Attr(const tinyxml2::XMLElement& e, const char* name) {
  const char* v = e.Attribute(name);
  return v ? v : "";
}

}  // namespace

Srdf ReadSrdf(const std::string& path, std::vector<std::string>* errors) {
  Srdf srdf;
  srdf.path = path;
  std::string text;
  try {
    text = ReadBoundedFile(path);
  } catch (const FileError& e) {
    errors->push_back("SRDF " + std::string(e.what()));
    return srdf;
  }
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    errors->push_back(path + ":" + std::to_string(doc.ErrorLineNum()) + ": not XML: " +
                      doc.ErrorStr());
    return srdf;
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) {
    errors->push_back(path + ": no <robot> element; an SRDF is <robot name=...>...</robot>");
    return srdf;
  }
  auto where = [&](const tinyxml2::XMLElement& e) {
    return path + ":" + std::to_string(e.GetLineNum()) + ": ";
  };
  for (auto* e = robot->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    SrdfPair p{Attr(*e, "link1"), Attr(*e, "link2"), Attr(*e, "reason"), e->GetLineNum()};
    if (p.link1.empty() || p.link2.empty()) {
      errors->push_back(where(*e) + "disable_collisions needs both link1 and link2");
      continue;
    }
    srdf.disabled.push_back(p);
  }
  for (auto* e = robot->FirstChildElement("group_state"); e;
       e = e->NextSiblingElement("group_state")) {
    SrdfGroupState g{Attr(*e, "name"), Attr(*e, "group"), {}, e->GetLineNum()};
    for (auto* j = e->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      const std::string name = Attr(*j, "name"), value = Attr(*j, "value");
      double v = 0;
      std::istringstream words(value);
      std::string first, extra;
      words >> first >> extra;
      if (name.empty() || !ParseNumber(first, &v) || !extra.empty()) {
        errors->push_back(where(*j) + "group_state '" + g.name + "' joint '" + name +
                          "' value = '" + value + "'; must be one finite number");
        continue;
      }
      g.values.emplace_back(name, v);
    }
    srdf.group_states.push_back(g);
  }
  for (auto* e = robot->FirstChildElement("passive_joint"); e;
       e = e->NextSiblingElement("passive_joint"))
    srdf.passive_joints.push_back({Attr(*e, "name"), e->GetLineNum()});
  return srdf;
}

}  // namespace apverify::model::internal
