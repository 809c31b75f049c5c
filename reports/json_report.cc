#include "reports/json_report.h"

#include <cmath>
#include <stdexcept>

#include "reports/atomic_file.h"

namespace apverify::reports {

using nlohmann::json;

json Number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

namespace {

template <typename Params>
void FieldsToJson(const std::vector<analysis::ParamField<Params>>& fields, const Params& p,
                  json* j) {
  for (const auto& f : fields) {
    if (f.number) (*j)[f.key] = p.*f.number;
    if (f.flag) (*j)[f.key] = p.*f.flag;
  }
}

template <typename Params>
void FieldsFromJson(const std::vector<analysis::ParamField<Params>>& fields, const json& j,
                    Params* p) {
  for (const auto& f : fields) {
    if (!j.contains(f.key)) continue;
    const json& v = j[f.key];
    if (f.number && !v.is_number())
      throw std::invalid_argument(std::string("params.") + f.key + " = " + v.dump() +
                                  "; must be a number");
    if (f.flag && !v.is_boolean())
      throw std::invalid_argument(std::string("params.") + f.key + " = " + v.dump() +
                                  "; must be true or false");
    if (f.number) p->*f.number = v.get<double>();
    if (f.flag) p->*f.flag = v.get<bool>();
  }
}

}  // namespace

json ParamsToJson(analysis::Method method, const analysis::SafetyParams& params) {
  json j;
  j["method"] = analysis::ToString(method);
  if (method == analysis::Method::kAp) {
    FieldsToJson(analysis::ApParamFields(), params.ap, &j);
    j["V_c_hat"] = params.ap.VcHat();
  } else if (method != analysis::Method::kNone) {
    FieldsToJson(analysis::ApPlusParamFields(), params.ap_plus, &j);
    j["V_c_hat"] = params.ap_plus.VcHat();
  }
  return j;
}

analysis::SafetyParams ParamsFromJson(analysis::Method method, const json& j) {
  analysis::SafetyParams params;
  if (!j.is_object()) throw std::invalid_argument("params = " + j.dump() + "; must be an object");
  if (method == analysis::Method::kAp)
    FieldsFromJson(analysis::ApParamFields(), j, &params.ap);
  else if (method != analysis::Method::kNone)
    FieldsFromJson(analysis::ApPlusParamFields(), j, &params.ap_plus);
  return params;
}

json FalsifierOptionsToJson(const analysis::FalsifierOptions& o) {
  const analysis::SearchSpace& sp = o.space;
  return {{"preset", o.preset.empty() ? json(nullptr) : json(o.preset)},
          {"optimizer", analysis::ToString(o.optimizer)},
          {"budget", o.budget},
          {"seed", o.seed},
          {"threads", o.threads},
          {"max_wall_s", o.max_wall_s},
          {"refine_steps", o.refine_steps},
          {"keep_going", o.keep_going},
          {"init_samples", o.init_samples},
          {"restart_after", o.restart_after},
          {"initial_step", o.initial_step},
          {"box_margin", o.box_margin},
          {"coarse_restarts", o.coarse_restarts},
          {"saturation_weight", o.saturation_weight},
          {"plant", analysis::ToString(o.plant)},
          {"duration", o.duration},
          {"control_points", sp.control_points},
          {"interpolation", analysis::ToString(sp.interpolation)},
          {"effort_fraction", sp.effort_fraction},
          {"center_on_gravity", sp.center_on_gravity},
          {"search_reference", sp.search_reference},
          {"reference_radius", sp.reference_radius},
          {"search_start", sp.search_start},
          {"start_speed", sp.start_speed}};
}

json ProvenanceToJson(const Provenance& p) {
  return {{"tool", p.tool},
          {"version", p.version},
          {"git_commit", p.git_commit},
          {"date_utc", p.date_utc},
          {"machine", p.machine}};
}

void WriteJson(const std::string& path, const json& j) {
  WriteFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace apverify::reports
