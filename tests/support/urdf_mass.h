#pragma once
// The sum of a URDF's <mass value="..."/> read with a regex, apart from the
// importer the tests check.
#include <regex>
#include <string>

namespace apverify::test {

inline double UrdfMassSum(const std::string& urdf_text) {
  const std::regex mass(R"re(<mass\s+value\s*=\s*["']([-+0-9.eE]+)["'])re");
  double sum = 0;
  for (std::sregex_iterator it(urdf_text.begin(), urdf_text.end(), mass), end; it != end; ++it)
    sum += std::stod((*it)[1].str());
  return sum;
}

}  // namespace apverify::test
