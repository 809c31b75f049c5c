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
/// ap | ap+ | ap+switch) and that method's parameters. With `table1` (the
/// built-in M545) a parameter the block does not set is Table 1's; without
/// it (any other robot: Table 1 belongs to the M545 alone) every numeric
/// parameter of the method must be set, each missing one an error naming it.
/// Every problem (unknown key, wrong type, a rule of SafetyParams::Validate)
/// is recorded in `reader` at the offending node. *method and *params
/// receive what was read; *warnings the parameters' warnings (e.g. E_A,max
/// >= V_c_hat); *source where the parameters came from (DescribeParamsSource).
/// Returns false if anything was wrong.
bool ReadMethodBlock(model::YamlReader& reader, const YAML::Node& node, const std::string& key,
                     bool table1, Method* method, SafetyParams* params,
                     std::vector<ParamWarning>* warnings, std::string* source);

/// Where a law's parameters came from, for outputs: "FILE:LINE (method)"
/// when the block `where` set all `numbers` numeric parameters, with
/// "; Table 1 for k1, k2" when Table 1 filled some in, "Table 1 (the built-in
/// M545's defaults)" when it filled in all, "none (no safety module)" for a
/// law without parameters.
inline constexpr char kTable1Source[] = "Table 1 (the built-in M545's defaults)";
inline constexpr char kNoParamsSource[] = "none (no safety module)";
std::string DescribeParamsSource(const std::string& where, const std::vector<std::string>& defaulted,
                                 size_t numbers);

/// Whether `robot_path` is the built-in M545's description (Table 1 is its
/// parameter set).
bool IsBuiltinRobot(const std::string& robot_path);

}  // namespace apverify::analysis
