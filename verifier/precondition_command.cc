// `apverify precondition`: the sampled-data precondition of a certification
// config alone, in seconds once the model's enclosure is cached: the peak at
// each rate, the terms of the bound and their shares, the quantity behind
// the largest, the smallest passing rate and the parameters that move it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>

#include <nlohmann/json.hpp>

#include "analysis/bounds/enclosure_cache.h"
#include "analysis/bounds/precondition_breakdown.h"
#include "analysis/certification/certify_config.h"
#include "model/number_format.h"
#include "verifier/commands.h"
#include "verifier/common.h"

namespace apverify::verifier {
namespace {

using model::FormatSignificant;
using nlohmann::json;

// Every rate the config's runs use, and its required rate.
std::vector<double> ConfigRates(const analysis::CertifyConfig& c) {
  std::set<double> r;
  for (const analysis::Scenario& s : c.scenarios)
    if (s.control_rate > 0) r.insert(s.control_rate);
  for (const analysis::Scenario& s : c.falsification.scenarios)
    if (s.control_rate > 0) r.insert(s.control_rate);
  if (std::isfinite(c.rate_sweep.required_rate) && c.rate_sweep.required_rate > 0)
    r.insert(c.rate_sweep.required_rate);
  return {r.begin(), r.end()};
}

std::string Hz(double r) {
  return std::isinf(r) ? std::string("no rate") : FormatSignificant(r, 4) + " Hz";
}

void Print(const analysis::PreconditionBreakdown& b, const analysis::ApPlusParams& p) {
  const analysis::SampledDataBound& s = b.bound;
  std::printf("at %s: E_A <= %s J %s V_c_hat %s J (margin %s J), passes from %s; the peak takes "
              "%s\n",
              Hz(s.rate).c_str(), FormatSignificant(s.peak, 6).c_str(), s.passes ? "<" : ">=",
              FormatSignificant(s.V_c_hat, 6).c_str(),
              FormatSignificant(s.V_c_hat - s.peak, 4).c_str(), Hz(s.min_rate).c_str(),
              b.branch.c_str());
  std::printf("  peak - E_A,max = %s J:\n", FormatSignificant(s.peak - p.E_A_max, 6).c_str());
  for (const analysis::PreconditionTerm& t : b.terms)
    std::printf("    %12s J  %5.1f %%  %-8s %s\n", FormatSignificant(t.value, 5).c_str(),
                100 * t.share, t.quantity.c_str(), t.name.c_str());
  std::printf("  the largest term rests on %s\n", b.dominant_quantity.c_str());
  std::printf("  each parameter +10 %% (V_c_hat and the maxima unchanged):\n");
  for (const analysis::PreconditionSensitivity& x : b.sensitivities)
    std::printf("    %-9s %10s -> %-10s peak %+.4g J, smallest passing rate %+.4g Hz\n",
                x.parameter.c_str(), FormatSignificant(x.value, 5).c_str(),
                FormatSignificant(1.1 * x.value, 5).c_str(), x.peak_change, x.min_rate_change);
}

json Json(const analysis::PreconditionBreakdown& b) {
  json terms = json::array(), sens = json::array();
  for (const auto& t : b.terms)
    terms.push_back({{"name", t.name}, {"quantity", t.quantity}, {"value_J", t.value},
                     {"share", t.share}});
  for (const auto& x : b.sensitivities)
    sens.push_back({{"parameter", x.parameter}, {"value", x.value},
                    {"peak_change_J_per_10_percent", x.peak_change},
                    {"min_rate_change_Hz_per_10_percent",
                     std::isfinite(x.min_rate_change) ? json(x.min_rate_change) : json(nullptr)}});
  const analysis::SampledDataBound& s = b.bound;
  return {{"rate_Hz", s.rate},
          {"peak_J", s.peak},
          {"V_c_hat_J", s.V_c_hat},
          {"passes", s.passes},
          {"min_rate_Hz", std::isfinite(s.min_rate) ? json(s.min_rate) : json(nullptr)},
          {"branch", b.branch},
          {"terms", terms},
          {"dominant_quantity", b.dominant_quantity},
          {"sensitivities", sens}};
}

}  // namespace

int RunPrecondition(const PreconditionOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string path = o.config.empty() ? DefaultCertifyConfig() : o.config;
  const analysis::CertifyConfig c = analysis::LoadCertifyConfig(path);
  if (!analysis::HasEnergyLaw(c.method)) {
    std::printf("%s: method %s has no energy law: no sampled-data precondition to check\n",
                path.c_str(), analysis::ToString(c.method));
    return kFailed;
  }
  const std::vector<double> rates = o.rates.empty() ? ConfigRates(c) : o.rates;
  if (rates.empty())
    throw UsageError(path + ": no run of the config is sampled (control_rate 0 everywhere); "
                     "give the rate with --rate");
  const model::RobotModel model(c.robot);
  const analysis::ApPlusParams& p = c.params.ap_plus;
  const analysis::bounds::ModelEnclosure enclosure = analysis::bounds::EncloseModelCached(
      model, p.VcHat(), c.enclosure, analysis::bounds::DefaultCacheDir());
  bool fell_back = false;
  const analysis::SampledDataMaxima m = analysis::PreconditionMaxima(enclosure, model, &fell_back);
  if (!m.computed) {
    std::printf("%s: sampled-data precondition not computed: %s\n", path.c_str(),
                m.why_not.c_str());
    return kFailed;
  }
  std::vector<analysis::PreconditionBreakdown> all;
  bool pass = true;
  for (double r : rates) {
    all.push_back(analysis::BreakDownPrecondition(m, c.method, p, r));
    pass = pass && all.back().bound.passes;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string maxima = m.verified ? "verified over the whole joint box" : "estimated (the enclosure's sampled box centres: not a proof)";
  if (o.json) {
    json at = json::array();
    for (const auto& b : all) at.push_back(Json(b));
    const json j = {{"config", path},
                    {"method", analysis::ToString(c.method)},
                    {"V_c_hat_J", p.VcHat()},
                    {"E_A_max_J", p.E_A_max},
                    {"E_A_trans_J", p.E_A_trans},
                    {"maxima",
                     {{"verified", m.verified},
                      {"boxes", enclosure.boxes},
                      {"v_q", m.v_q},
                      {"v_d", m.v_d},
                      {"free_power", m.free_power},
                      {"a_q", m.a_q},
                      {"a_d", m.a_d},
                      {"g_lipschitz", m.g_lipschitz},
                      {"jacobian_lipschitz", m.jacobian_lipschitz}}},
                    {"rates", at},
                    {"passes", pass},
                    {"seconds", seconds}};
    std::printf("%s\n", j.dump(2).c_str());
    return pass ? kOk : kFailed;
  }
  std::printf("sampled-data precondition of %s (%s): %s, V_c_hat = %s J, E_A,max = %s J, "
              "E_A,trans = %s J\n",
              c.name.c_str(), path.c_str(), analysis::ToString(c.method),
              FormatSignificant(p.VcHat(), 6).c_str(), FormatSignificant(p.E_A_max, 6).c_str(),
              FormatSignificant(p.E_A_trans, 6).c_str());
  std::printf("the model's maxima at T <= V_c_hat, %s (%ld boxes): v_q %s, v_d %s, P %s W, "
              "a_q %s, a_d %s, L_g %s, L_J %s\n",
              maxima.c_str(), enclosure.boxes, FormatSignificant(m.v_q, 5).c_str(),
              FormatSignificant(m.v_d, 5).c_str(), FormatSignificant(m.free_power, 5).c_str(),
              FormatSignificant(m.a_q, 5).c_str(), FormatSignificant(m.a_d, 5).c_str(),
              FormatSignificant(m.g_lipschitz, 5).c_str(),
              FormatSignificant(m.jacobian_lipschitz, 5).c_str());
  for (const auto& b : all) Print(b, p);
  std::printf("%s in %.1f s (the runs' S4 accumulation, which certify adds to the peak, is not "
              "in these figures)\n",
              pass ? "passes at every rate" : "FAILS at a rate", seconds);
  return pass ? kOk : kFailed;
}

}  // namespace apverify::verifier
