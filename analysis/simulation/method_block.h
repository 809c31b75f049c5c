#pragma once
/// @file
/// Reading a `method:` block (the safety method and its parameters) from a
/// YAML input file: shared by scenario files and certification configs, so
/// both accept the same keys and report the same errors. Internal to the
/// project (it exposes yaml-cpp through model::YamlReader).

#include <string>
#include <vector>

#include "model/number_format.h"
#include "analysis/safety/safety_params.h"
#include "model/yaml_reader.h"

namespace apverify::analysis {

/// Reads the mapping `node` (dotted key `key`, e.g. "method"): `name` (none |
/// ap | ap+ | ap+switch) and that method's parameters, each defaulting to
/// Table 1. Every problem (unknown key, wrong type, a rule of
/// SafetyParams::Validate) is recorded in `reader` at the offending node.
/// *method and *params receive what was read; *warnings the parameters'
/// warnings (e.g. E_A,max >= V_c_hat). Returns false if anything was wrong.
bool ReadMethodBlock(model::YamlReader& reader, const YAML::Node& node, const std::string& key,
                     Method* method, SafetyParams* params, std::vector<ParamWarning>* warnings);

}  // namespace apverify::analysis
