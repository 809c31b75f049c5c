#pragma once
/// @file
/// The verified enclosure of a model is deterministic and costs tens of
/// seconds for the M545; every command that needs the sampled-data
/// precondition (certify, check, falsify, campaign, replay, tune) asks for it
/// by a key over everything it depends on, and gets it from memory, from a
/// cache file written by an earlier process, or computes and stores it.

#include <cstdint>
#include <string>

#include "analysis/bounds/enclosures.h"
#include "model/robot_model.h"

namespace apverify::analysis::bounds {

/// FNV-1a 64 over the bits of everything the enclosure depends on: the
/// model's dofs (type, limits, effort, damping), its joint tree (frames,
/// axes), its bodies (mass, centre of mass, inertia, hull vertices), the
/// collision pairs, gravity, the energy and the options that change the
/// result (tolerance, max_boxes), and the cache's format.
uint64_t EnclosureKey(const model::RobotModel& model, double energy,
                      const EnclosureOptions& options);

/// The cache folder: APVERIFY_CACHE_DIR if set (empty: no cache), else
/// $XDG_CACHE_HOME/apverify, else $HOME/.cache/apverify, else none ("").
std::string DefaultCacheDir();

/// EncloseModel's result for the key: from this process's memory, else from
/// `dir`'s file of the key (read back to every bit, its key checked), else
/// computed and written there atomically. `dir` empty: memory only. The
/// result's cache_file names the file read or written ("" if none).
ModelEnclosure EncloseModelCached(const model::RobotModel& model, double energy,
                                  const EnclosureOptions& options, const std::string& dir);

}  // namespace apverify::analysis::bounds
