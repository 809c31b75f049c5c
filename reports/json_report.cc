#include "reports/json_report.h"

#include <cmath>
#include <stdexcept>

#include "reports/atomic_file.h"

namespace apverify::reports {

using nlohmann::json;

json Number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json ParamsToJson(analysis::Method method, const analysis::SafetyParams& params) {
  json j;
  j["method"] = analysis::ToString(method);
  if (method == analysis::Method::kAp) {
    const auto& p = params.ap;
    j["d0"] = p.d0;
    j["alpha"] = p.alpha;
    j["kappa"] = p.kappa;
    j["enable_damping"] = p.enable_damping;
    j["V_c_hat"] = p.VcHat();
  } else if (method != analysis::Method::kNone) {
    const auto& p = params.ap_plus;
    j["d0"] = p.d0;
    j["d_start"] = p.d_start;
    j["d_end"] = p.d_end;
    j["alpha"] = p.alpha;
    j["kappa"] = p.kappa;
    j["epsilon"] = p.epsilon;
    j["E_A_trans"] = p.E_A_trans;
    j["E_A_max"] = p.E_A_max;
    j["a_max"] = p.a_max;
    j["f_max"] = p.f_max;
    j["gamma"] = p.gamma;
    j["enable_damping"] = p.enable_damping;
    j["hold_omega_one"] = p.hold_omega_one;
    j["enable_limiting"] = p.enable_limiting;
    j["V_c_hat"] = p.VcHat();
  }
  return j;
}

namespace {
void Read(const json& j, const char* key, double* v) {
  if (!j.contains(key)) return;
  if (!j[key].is_number())
    throw std::invalid_argument(std::string("params.") + key + " = " + j[key].dump() +
                                "; must be a number");
  *v = j[key].get<double>();
}
void Read(const json& j, const char* key, bool* v) {
  if (!j.contains(key)) return;
  if (!j[key].is_boolean())
    throw std::invalid_argument(std::string("params.") + key + " = " + j[key].dump() +
                                "; must be true or false");
  *v = j[key].get<bool>();
}
}  // namespace

analysis::SafetyParams ParamsFromJson(analysis::Method method, const json& j) {
  analysis::SafetyParams params;
  if (!j.is_object()) throw std::invalid_argument("params = " + j.dump() + "; must be an object");
  if (method == analysis::Method::kAp) {
    auto& p = params.ap;
    Read(j, "d0", &p.d0);
    Read(j, "alpha", &p.alpha);
    Read(j, "kappa", &p.kappa);
    Read(j, "enable_damping", &p.enable_damping);
  } else if (method != analysis::Method::kNone) {
    auto& p = params.ap_plus;
    Read(j, "d0", &p.d0);
    Read(j, "d_start", &p.d_start);
    Read(j, "d_end", &p.d_end);
    Read(j, "alpha", &p.alpha);
    Read(j, "kappa", &p.kappa);
    Read(j, "epsilon", &p.epsilon);
    Read(j, "E_A_trans", &p.E_A_trans);
    Read(j, "E_A_max", &p.E_A_max);
    Read(j, "a_max", &p.a_max);
    Read(j, "f_max", &p.f_max);
    Read(j, "gamma", &p.gamma);
    Read(j, "enable_damping", &p.enable_damping);
    Read(j, "hold_omega_one", &p.hold_omega_one);
    Read(j, "enable_limiting", &p.enable_limiting);
  }
  return params;
}

json ProvenanceToJson(const Provenance& p) {
  return {{"tool", p.tool},
          {"version", p.version},
          {"git_commit", p.git_commit},
          {"date_utc", p.date_utc},
          {"machine", p.machine}};
}

json SimulationSummaryJson(const analysis::Scenario& s, const analysis::SimulationResult& r,
                           const Provenance& provenance) {
  json j;
  j["scenario"] = s.name;
  j["scenario_file"] = s.source;
  j["robot"] = s.robot().name;
  j["parameters"] = ParamsToJson(s.method, s.params);
  j["control_rate_hz"] = s.control_rate;
  j["integrator"] = {{"type", analysis::ToString(s.integrator.type)},
                     {"accuracy", s.integrator.accuracy},
                     {"max_step", s.integrator.max_step}};
  j["duration"] = s.duration;
  j["completed"] = r.completed;
  j["failure"] = r.failure;
  j["min_distance"] = Number(r.min_distance);
  j["time_of_min_distance"] = r.time_of_min_distance;
  j["max_energy"] = Number(r.max_energy);
  j["energy_bound"] = Number(r.energy_bound);
  j["energy_bound_exceeded"] = r.energy_bound_exceeded;
  j["collided"] = r.collided;
  j["saturated"] = r.saturated;
  j["assumption"] = r.saturated ? "not met: actuator limits saturated" : "met";
  j["saturated_ticks"] = r.saturated_ticks;
  j["max_saturation_ratio"] = r.max_saturation_ratio;
  j["max_tracking_error"] = Number(r.max_tracking_error);
  j["final_tracking_error"] = Number(r.final_tracking_error);
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["real_time_factor"] = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0;
  j["ticks"] = r.ticks;
  j["warnings"] = s.warnings;
  j["provenance"] = ProvenanceToJson(provenance);
  return j;
}

void WriteJson(const std::string& path, const json& j) {
  WriteFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace apverify::reports
