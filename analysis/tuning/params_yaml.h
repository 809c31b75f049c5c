#pragma once
/// @file
/// Scenario and certification config files with fitted AP+ parameters: the
/// tuner's outputs that the other commands read.

#include <string>

#include "analysis/safety/safety_params.h"

namespace apverify::analysis {

/// The text of a scenario file that is `base_path`'s with its method
/// replaced by AP+ with `params` (every AP+ key written) and a relative
/// robot path made absolute; `apverify simulate` and `falsify` read it.
/// @throws model::InputError if the base file cannot be read.
std::string ScenarioWithParamsYaml(const std::string& base_path, const ApPlusParams& params,
                                   const std::string& comment);

/// The text of a certification config that is `config_path`'s with its
/// method replaced by AP+ with `params` and its relative paths (robot,
/// scenarios) made absolute; `apverify certify` and `check` read it.
/// @throws model::InputError if the file cannot be read.
std::string CertifyConfigWithParamsYaml(const std::string& config_path, const ApPlusParams& params,
                                        const std::string& comment);

}  // namespace apverify::analysis
