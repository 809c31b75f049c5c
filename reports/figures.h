#pragma once
/// @file
/// The figures of the paper's experiments (Figs. 2-5) and of a
/// certification (Fig. 2 for the certified parameters), drawn with the
/// gnuplot driver of plots.h.

#include <string>

#include "analysis/certification/evidence.h"
#include "analysis/simulation/experiments.h"
#include "reports/plots.h"
#include "reports/provenance.h"

namespace apverify::reports {

/// The panel of Fig. 2 for the parameters p: the zones of the d*-E_A plane
/// over [0, d_right] x [0, e_top], with V_A(d*) (eq. 14) and V_c_hat drawn.
PlotPanel ZonePanel(const analysis::ApPlusParams& p, double d_right, double e_top);
/// DIR/figN_expN.png: the plotted joint's nominal and applied force, and
/// d*(t) or x_S(t) with its reference (Figs. 3-5).
void PlotExperimentTimeFigure(const analysis::ExperimentResult& e, const std::string& dir,
                              const Provenance& prov);
/// DIR/fig2_zones_expN.png: both runs' paths over the AP+ zones of the
/// d*-E_A plane (Fig. 2), for the AP+ run's parameters.
void PlotExperimentZoneFigure(const analysis::ExperimentResult& e, const std::string& dir,
                              const Provenance& prov);
/// DIR/fig2_zones.png: Fig. 2 for the certified parameters with the path of
/// every run that decides the verdict.
void PlotCertifiedZones(const analysis::Evidence& e, const Provenance& provenance,
                        const std::string& dir);

}  // namespace apverify::reports
