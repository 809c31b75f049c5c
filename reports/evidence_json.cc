#include "reports/evidence.h"

#include "reports/json_report.h"

namespace apverify::reports {
namespace {

using analysis::Evidence;
using analysis::FalsificationEvidence;
using analysis::InvariantResult;
using analysis::RateEvidence;
using analysis::RunEvidence;
using nlohmann::json;

json InvariantJson(const InvariantResult& r) {
  return {{"id", r.id},
          {"rule", r.rule},
          {"verdict", analysis::ToString(r.verdict)},
          {"worst", Number(r.worst)},
          {"limit", Number(r.limit)},
          {"time", Number(r.time)},
          {"ticks_checked", r.ticks_checked},
          {"detail", r.detail}};
}

json ExactJson(const analysis::ExactDistanceCheck& c) {
  return {{"evaluated", c.evaluated},
          {"exact", Number(c.exact)},
          {"fast", Number(c.fast)},
          {"pair", {c.body_i, c.body_j}},
          {"verdict", analysis::ToString(c.verdict)},
          {"detail", c.detail}};
}

// The continuous-time bound of d* (docs/distance_bound.md).
json DistanceBoundJson(const RunEvidence& r) {
  return {{"status", analysis::ToString(r.distance_bound_status)},
          {"bound", Number(r.distance_bound)},
          {"bound_ticks_only", Number(r.distance_bound_ticks)},
          {"time", Number(r.distance_bound_time)},
          {"sampled_min_distance", Number(r.sampled_min_distance)},
          {"intervals", r.bound_intervals},
          {"refined_intervals", r.bound_refined_intervals},
          {"inconclusive_intervals", r.bound_inconclusive_intervals},
          {"refine_samples", r.bound_refine_samples},
          {"refine_budget", r.bound_refine_budget},
          {"inconclusive_from", Number(r.bound_inconclusive_from)},
          {"inconclusive_to", Number(r.bound_inconclusive_to)},
          {"reintegration_gap", Number(r.bound_reintegration_gap)},
          {"violation_time", Number(r.bound_violation_time)},
          {"proven_intervals", r.bound_proven_intervals},
          {"assumed_intervals", r.bound_assumed_intervals},
          {"assumption_a3_checks", r.bound_a3_checks},
          {"assumption_a3_breaches", r.bound_a3_breaches},
          {"claim", DistanceClaim(r)}};
}

json MaximaJson(const analysis::SampledDataMaxima& m) {
  return {{"energy", Number(m.energy)},
          {"v_q", Number(m.v_q)},
          {"v_d", Number(m.v_d)},
          {"v_d_sq", Number(m.v_d_sq)},
          {"jacobian_lipschitz", Number(m.jacobian_lipschitz)},
          {"g_lipschitz", Number(m.g_lipschitz)},
          {"a_d", Number(m.a_d)},
          {"a_q", Number(m.a_q)},
          {"free_power", Number(m.free_power)}};
}

// The sampled-data precondition: the enclosure (each quantity as [largest
// sample, verified bound]), the maxima, the bound at every gated rate.
json PreconditionJson(const Evidence& e) {
  const analysis::SampledDataMaxima& m = e.sampled_data_maxima;
  const analysis::bounds::ModelEnclosure& x = e.enclosure;
  json quantities = json::array();
  for (const auto& q : x.quantities)
    quantities.push_back({{"name", q.name}, {"largest_sample", Number(q.sampled)},
                          {"verified_bound", Number(q.bound)}});
  json rates = json::array();
  for (const Evidence::RatePrecondition& p : e.sampled_data_rates) {
    const analysis::SampledDataBound& b = p.bound;
    rates.push_back({{"rate", Number(b.rate)},
                     {"used_by", p.used_by},
                     {"peak", Number(p.peak)},
                     {"peak_of_the_bound", Number(b.peak)},
                     {"accumulated_dissipation_tolerance", Number(p.accumulated_tolerance)},
                     {"rise_per_period_above_ceiling", Number(b.rise_above_ceiling)},
                     {"peak_from_below_E_A_trans", Number(b.peak_from_below)},
                     {"peak_from_transition", Number(b.peak_from_transition)},
                     {"passes", p.passes},
                     {"min_rate", Number(b.min_rate)}});
  }
  return {{"computed", m.computed},
          {"why_not", m.why_not},
          {"gates_verdict", true},
          {"V_c_hat", Number(e.params.ap_plus.VcHat())},
          {"enclosure",
           {{"computed", x.computed},
            {"why_not", x.why_not},
            {"boxes", x.boxes},
            {"open_boxes", x.open_boxes},
            {"tolerance", Number(x.tolerance)},
            {"largest_gap", Number(x.largest_gap)},
            {"seconds", Number(x.seconds)},
            {"cache_file", x.cache_file},
            {"joint_box_lower", x.lower},
            {"joint_box_upper", x.upper},
            {"quantities", quantities}}},
          {"maxima_verified", MaximaJson(m)},
          {"maxima_sampled", MaximaJson(e.sampled_data_samples)},
          {"rates", rates},
          {"derivation", "docs/sampled_data.md"}};
}

}  // namespace

json EvidenceToJson(const Evidence& e, const Provenance& provenance) {
  json j;
  j["command"] = e.command;
  j["verdict"] = e.pass ? "pass" : "fail";
  j["reasons"] = e.reasons;
  j["not_shown"] = e.not_shown;
  j["not_run"] = e.skipped;
  j["config"] = {{"file", e.config_file}, {"name", e.config_name}, {"hash", e.config_hash}};
  j["seed"] = e.seed;
  j["provenance"] = ProvenanceToJson(provenance);
  json dofs = json::array();
  for (const auto& d : e.robot.dofs)
    dofs.push_back({{"name", d.name}, {"type", d.type}, {"lower", d.lower}, {"upper", d.upper},
                    {"effort", d.effort}});
  j["robot"] = {{"name", e.robot.name},
                {"file", e.robot.file},
                {"srdf", e.robot.srdf},
                {"hash", e.robot.hash},
                {"total_mass", e.robot.total_mass},
                {"moving_mass", e.robot.moving_mass},
                {"collision_pairs", e.robot.collision_pairs},
                {"dofs", dofs}};
  j["parameters"] = ParamsToJson(e.method, e.params);
  j["parameter_warnings"] = analysis::WarningTexts(e.warnings);
  j["sampled_data_precondition"] = PreconditionJson(e);
  {
    json claims = json::array();
    for (const Claim& c : EvidenceClaims(e)) {
      json basis = json::array();
      for (const ClaimBasis& b : c.rests_on)
        basis.push_back({{"id", b.id}, {"status", b.status}, {"how", b.how}});
      claims.push_back({{"id", c.id},
                        {"subject", c.subject},
                        {"label", c.label},
                        {"label_text", ClaimLabelText(c)},
                        {"statement", c.statement},
                        {"holds", c.holds},
                        {"rests_on", basis}});
    }
    j["claims"] = claims;
  }
  // energy_rise: for an integrator without error control only; every other
  // run's rise tolerance is derived per period (the dissipation invariant's
  // limit and detail).
  j["tolerances"] = {{"energy_rise", e.tolerances.energy_rise},
                     {"energy_rise_derivation",
                      "per period from the integrator's error (docs/certification.md); "
                      "energy_rise x V_c_hat only without error control"},
                     {"limited_nominal", e.tolerances.limited_nominal},
                     {"distance_agreement", e.tolerances.distance_agreement}};
  j["distance_bound"] = {
      {"refine_budget", e.tolerances.distance_bound.refine_budget},
      {"acceleration_margin", e.tolerances.distance_bound.acceleration_margin},
      {"derivation", "docs/distance_bound.md"}};
  json runs = json::array();
  for (const RunEvidence& r : e.runs) {
    json inv = json::array();
    for (const auto& i : r.invariants) inv.push_back(InvariantJson(i));
    runs.push_back({{"group", r.group},
                    {"name", r.name},
                    {"source", r.source},
                    {"method", analysis::ToString(r.method)},
                    {"counts_for_verdict", r.counts},
                    {"duration", r.duration},
                    {"control_rate", r.control_rate},
                    {"integrator", analysis::ToString(r.integrator)},
                    {"min_distance_refined_between_ticks", r.refined},
                    {"min_distance", Number(r.min_distance)},
                    {"max_energy", Number(r.max_energy)},
                    {"energy_bound", Number(r.energy_bound)},
                    {"collided", r.collided},
                    {"saturated", r.saturated},
                    {"completed", r.completed},
                    {"failure", r.failure},
                    {"wall_time_s", r.wall_time_s},
                    {"invariants", inv},
                    {"exact_distance", ExactJson(r.exact)},
                    {"distance_bound", DistanceBoundJson(r)}});
  }
  j["runs"] = runs;
  json fal = json::array();
  for (const FalsificationEvidence& f : e.falsification)
    fal.push_back({{"scenario", f.scenario},
                   {"source", f.source},
                   {"optimizer", analysis::ToString(f.optimizer)},
                   {"run", f.run},
                   {"seed", f.seed},
                   {"budget", f.budget},
                   {"duration", f.duration},
                   {"falsified", f.falsified},
                   {"simulations", f.simulations},
                   {"best_robustness", Number(f.best_rho)},
                   {"energy_margin", Number(f.energy_margin)},
                   {"distance_margin", Number(f.distance_margin)},
                   {"min_distance", Number(f.min_distance)},
                   {"classification", analysis::ToString(f.classification)},
                   {"uniform_samples", f.uniform_samples},
                   {"uniform_violations", f.uniform_violations},
                   {"violation_probability_upper_95", Number(f.violation_probability_upper)},
                   {"numerical_failures", f.numerical_failures},
                   {"wall_time_s", f.wall_time_s},
                   {"counterexample", f.counterexample_file},
                   {"replay_command", f.replay_command},
                   {"numerical_disagreement", f.disagreement}});
  j["falsification"] = fal;
  json sweep = json::array();
  for (const RateEvidence& r : e.rate_sweep)
    sweep.push_back({{"control_rate", r.rate},
                     {"bisection_probe", r.probe},
                     {"self_check", r.self_check},
                     {"from_falsification_stage", r.from_falsification},
                     {"runs", r.runs},
                     {"runs_planned", r.runs_planned},
                     {"simulations_per_run", r.budget},
                     {"simulations", r.simulations},
                     {"unresolved", r.unresolved()},
                     {"numerical_disagreements", r.disagreements},
                     {"falsified", r.falsified},
                     {"best_robustness", Number(r.best_rho)},
                     {"classification", analysis::ToString(r.classification)},
                     {"uniform_samples", r.uniform_samples},
                     {"violation_probability_upper_95", Number(r.violation_probability_upper)},
                     {"counterexample", r.counterexample_file},
                     {"replay_command", r.replay_command},
                     {"claim", RateClaim(r, e.fastest_falsified_rate)}});
  j["rate_sweep"] = {{"rates", sweep},
                     {"fastest_falsified_rate", Number(e.fastest_falsified_rate)},
                     {"slowest_unfalsified_rate", Number(e.slowest_unfalsified_rate)},
                     {"required_rate", Number(e.required_rate)},
                     {"boundary", RateBoundaryClaim(e)},
                     {"configured_rate", Number(e.configured_rate)}};
  json figs = json::array();
  for (const auto& f : e.figures) figs.push_back({{"file", f.first}, {"caption", f.second}});
  j["figures"] = figs;
  j["wall_time_s"] = e.wall_time_s;
  return j;
}

}  // namespace apverify::reports
