#pragma once
// What `apverify experiment` writes of one experiment, shared with
// `apverify certify`.
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/simulation/experiments.h"
#include "reports/plots.h"
#include "reports/provenance.h"

namespace apverify::verifier {

/// One run's metrics, its parameters and how it ended.
nlohmann::json ExperimentRunJson(const analysis::ExperimentRun& run, bool passage);
/// The panel of Fig. 2 for the parameters p: the zones of the d*-E_A plane
/// over [0, d_right] x [0, e_top], with V_A(d*) (eq. 14) and V_c_hat drawn.
reports::PlotPanel ZonePanel(const analysis::ApPlusParams& p, double d_right, double e_top);
/// DIR/figN_expN.png: the plotted joint's nominal and applied force, and
/// d*(t) or x_S(t) with its reference (Figs. 3-5).
void PlotExperimentTimeFigure(const analysis::ExperimentResult& e, const std::string& dir,
                              const reports::Provenance& prov);
/// DIR/fig2_zones_expN.png: both runs' paths over the AP+ zones of the
/// d*-E_A plane (Fig. 2), for the AP+ run's parameters.
void PlotExperimentZoneFigure(const analysis::ExperimentResult& e, const std::string& dir,
                              const reports::Provenance& prov);

}  // namespace apverify::verifier
