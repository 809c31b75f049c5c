#pragma once
/// @file
/// FalsifierOptions from a YAML mapping (a certification config's
/// `falsification:` block, a tune config's `falsify:` block): every key is
/// a field name of FalsifierOptions (or of its SearchSpace), read into the
/// struct and checked by FalsifierOptions::Validate, each problem reported
/// at its node (file:line:col: key = value; rule). Internal to the project
/// (it exposes yaml-cpp through model::YamlReader).

#include <string>
#include <vector>

#include "analysis/falsification/options.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {

/// Every key ReadFalsifierOptions knows, in the order --help lists them.
const std::vector<std::string>& FalsifierOptionKeys();

/// Reads the keys of FalsifierOptionKeys() that `node` (a mapping at the
/// dotted key `key`) sets, except those in `excluded` (set by the caller
/// instead: such a key is unknown there), into *options, whose values are
/// the defaults of the rest. Keys outside both lists and `other_keys` are
/// reported as unknown. Validate()'s violations are reported at the field's
/// node, or at `node` when the default breaks the rule. Returns false if
/// anything was reported.
bool ReadFalsifierOptions(model::YamlReader& reader, const YAML::Node& node,
                          const std::string& key, const std::vector<std::string>& other_keys,
                          const std::vector<std::string>& excluded, FalsifierOptions* options);

}  // namespace apverify::analysis
