#include "analysis/falsification/corpus.h"

#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "analysis/falsification/input_mapping.h"
#include "model/file_hash.h"
#include "model/number_format.h"

namespace apverify::analysis {
namespace {

using model::FormatNumber;

std::string Hex(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// Exact text of a double (round trip).
std::string Exact(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace

const char* ToString(CorpusStatus s) {
  switch (s) {
    case CorpusStatus::kStillViolating: return "still_violating";
    case CorpusStatus::kFixed: return "fixed";
    case CorpusStatus::kStale: return "stale";
  }
  return "stale";
}

std::string SettingHash(const std::string& file) {
  try {
    YAML::Node doc = YAML::LoadFile(file);
    if (doc.IsMap()) {
      doc.remove("method");
      doc.remove("control_rate");
    }
    YAML::Emitter out;
    out << doc;
    return Hex(model::Fnv1a64(out.c_str()));
  } catch (const std::exception&) {
    return "";
  }
}

std::string CorpusKey(const Counterexample& c) {
  std::ostringstream s;
  s << c.scenario_name << '\n' << c.robot_hash << '\n' << Exact(c.duration) << '\n'
    << c.space.control_points << ' ' << ToString(c.space.interpolation) << ' '
    << Exact(c.space.effort_fraction) << ' ' << c.space.search_start << ' '
    << c.space.search_reference << ' ' << Exact(c.space.reference_radius) << ' '
    << Exact(c.space.start_speed) << '\n';
  for (double v : c.x) s << Exact(v) << ' ';
  return Hex(model::Fnv1a64(s.str()));
}

CorpusReplay ReplayCorpusEntry(const Counterexample& c, const std::string& recorded_setting,
                               const Scenario& sc, const FalsifierOptions& search) {
  CorpusReplay out;
  const auto stale = [&](const std::string& field, const std::string& was,
                         const std::string& now) {
    out.stale.push_back(field + ": recorded " + was + ", now " + now);
  };
  const InputHashes now = HashInputs(sc);
  if (c.robot_hash != now.robot)
    stale("inputs.robot_hash (the robot description or its meshes)", c.robot_hash, now.robot);
  const std::string setting = SettingHash(sc.source);
  if (recorded_setting != setting)
    stale("corpus.setting_hash (the scenario file " + sc.source +
              " without method and control_rate)",
          recorded_setting.empty() ? "(none)" : recorded_setting, setting);
  if (c.duration != sc.duration)
    stale("scenario.duration", FormatNumber(c.duration), FormatNumber(sc.duration));
  if (c.integrator_accuracy != sc.integrator.accuracy)
    stale("scenario.integrator_accuracy", FormatNumber(c.integrator_accuracy),
          FormatNumber(sc.integrator.accuracy));
  if (c.has_integrator_type && c.integrator_type != sc.integrator.type)
    stale("scenario.integrator", ToString(c.integrator_type), ToString(sc.integrator.type));
  std::unique_ptr<InputMapping> mapping;
  try {
    mapping = std::make_unique<InputMapping>(sc, *sc.model, c.space);
    if (mapping->dim() != c.x.size())
      stale("x", std::to_string(c.x.size()) + " entries",
            "the search space has " + std::to_string(mapping->dim()));
  } catch (const std::invalid_argument& e) {
    out.stale.push_back(std::string("search_space: ") + e.what());
  }
  // The controller under test: a change is what may fix it.
  if (c.method != sc.method)
    out.changes.push_back(std::string("method: ") + ToString(c.method) + " -> " +
                          ToString(sc.method));
  if (c.params_hash != now.params) out.changes.push_back("parameters: changed");
  if (c.control_rate != sc.control_rate)
    out.changes.push_back("control_rate: " + FormatNumber(c.control_rate) + " -> " +
                          FormatNumber(sc.control_rate) + " Hz");
  if (!out.stale.empty()) return out;
  if (mapping->searches_start()) {
    Eigen::VectorXd q0, qdot0;
    std::string why;
    if (mapping->StartState(c.x, *sc.model, sc.model->MakeData().get(), &q0, &qdot0, &why) >
        0) {
      out.stale.push_back("start: no longer in the safe start set (" + why + ")");
      return out;
    }
  }
  const Evaluation ev = EvaluateInput(sc, *mapping, c.x, search.max_wall_s, search.refine_steps);
  out.rho = ev.robustness.rho;
  out.classification = ev.classification;
  out.broken = ev.robustness.broken;
  out.status = ev.violates() ? CorpusStatus::kStillViolating : CorpusStatus::kFixed;
  return out;
}

}  // namespace apverify::analysis
