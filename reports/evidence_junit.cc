#include <cmath>
#include <cstdio>
#include <sstream>

#include "model/number_format.h"
#include "reports/evidence.h"
#include "reports/html.h"

namespace apverify::reports {
namespace {

using analysis::Evidence;
using analysis::FalsificationEvidence;
using analysis::RunEvidence;
using analysis::Verdict;

std::string Seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", std::isfinite(t) && t > 0 ? t : 0.0);
  return buf;
}

// A passing case says what it showed in its system-out, if `message` is set.
std::string XmlCase(const std::string& classname, const std::string& name, Verdict v,
                    const std::string& message, double time, bool pass_message = false) {
  std::ostringstream x;
  x << "    <testcase classname=\"" << EscapeXml(classname) << "\" name=\"" << EscapeXml(name)
    << "\" time=\"" << Seconds(time) << "\"";
  if (v == Verdict::kPass && pass_message && !message.empty()) {
    x << ">\n      <system-out>" << EscapeXml(message) << "</system-out>\n    </testcase>\n";
  } else if (v == Verdict::kPass) {
    x << "/>\n";
  } else if (v == Verdict::kFail) {
    x << ">\n      <failure message=\"" << EscapeXml(message) << "\">" << EscapeXml(message)
      << "</failure>\n    </testcase>\n";
  } else {
    x << ">\n      <skipped message=\"" << EscapeXml(message) << "\"/>\n    </testcase>\n";
  }
  return x.str();
}

}  // namespace

std::string EvidenceToJUnit(const Evidence& e) {
  std::ostringstream x;
  long tests = 0, failures = 0, skipped = 0;
  std::ostringstream suites;
  auto count = [&](Verdict v) {
    ++tests;
    if (v == Verdict::kFail) ++failures;
    if (v == Verdict::kNotApplicable || v == Verdict::kNotExercised ||
        v == Verdict::kOutsidePremise)
      ++skipped;
  };
  auto suite = [&](const std::string& name, const std::string& cases, long n, long f, long s) {
    suites << "  <testsuite name=\"" << EscapeXml(name) << "\" tests=\"" << n << "\" failures=\""
           << f << "\" skipped=\"" << s << "\">\n"
           << cases << "  </testsuite>\n";
  };
  {
    const Verdict v = analysis::AnyUnsafe(e.warnings) ? Verdict::kFail : Verdict::kPass;
    std::string msg;
    for (const auto& w : e.warnings) msg += w.text + "; ";
    count(v);
    suite("apverify.parameters",
          XmlCase("apverify.parameters", "guarantee_preconditions", v, msg, 0), 1,
          v == Verdict::kFail, 0);
  }
  for (const RunEvidence& r : e.runs) {
    const std::string cls = "apverify." + r.group + "." + r.name;
    std::string cases;
    long n = 0, f = 0, s = 0;
    auto add = [&](const std::string& name, Verdict v, const std::string& msg,
                   bool pass_message = false) {
      // Comparison runs are reported, never failed.
      const Verdict shown = (!r.counts && v == Verdict::kFail) ? Verdict::kNotApplicable : v;
      const std::string m = (!r.counts && v == Verdict::kFail)
                                ? "comparison run (does not decide the verdict): " + msg
                                : msg;
      cases += XmlCase(cls, name, shown, m, r.wall_time_s, pass_message);
      ++n;
      f += shown == Verdict::kFail;
      s += shown == Verdict::kNotApplicable || shown == Verdict::kNotExercised ||
           shown == Verdict::kOutsidePremise;
      count(shown);
    };
    for (const auto& i : r.invariants) add(i.id, i.verdict, i.detail);
    add("exact_distance", r.exact.verdict, r.exact.detail);
    // The continuous-time bound: a pass only where it is positive; "sampled
    // only" (skipped) where it is inconclusive or not computed.
    const analysis::DistanceBoundStatus bs = r.distance_bound_status;
    add("continuous_distance_bound",
        bs == analysis::DistanceBoundStatus::kViolation ? Verdict::kFail
        : DistanceBounded(r)                            ? Verdict::kPass
                                                        : Verdict::kNotExercised,
        DistanceClaim(r), true);
    suite(cls, cases, n, f, s);
  }
  if (!e.falsification.empty()) {
    std::string cases;
    long n = 0, f = 0;
    for (const FalsificationEvidence& fe : e.falsification) {
      const Verdict v = fe.falsified ? Verdict::kFail : Verdict::kPass;
      const std::string msg = std::string(analysis::ToString(fe.classification)) + " violation after " +
                              std::to_string(fe.simulations) + " simulations (rho " +
                              model::FormatSignificant(fe.best_rho) + "); counterexample " + fe.counterexample_file +
                              "; replay: " + fe.replay_command;
      cases += XmlCase("apverify.falsification." + fe.scenario,
                       std::string(analysis::ToString(fe.optimizer)) + "_run" + std::to_string(fe.run), v, msg,
                       fe.wall_time_s);
      ++n;
      f += fe.falsified;
      count(v);
    }
    suite("apverify.falsification", cases, n, f, 0);
  }
  if (!e.rate_sweep.empty()) {
    // A rate fails only where the verdict does (at or above a required rate);
    // elsewhere a found violation is reported as skipped, with its claim.
    std::string cases;
    long n = 0, f = 0, s = 0;
    for (const analysis::RateEvidence& r : e.rate_sweep) {
      if (r.from_falsification) continue;  // the falsification suite holds it
      const bool decides = std::isfinite(e.required_rate) && r.rate >= e.required_rate;
      // A rate below one with a violation counts as violated (one story).
      // An unresolved rate (violations that do not replay) is not clean either.
      const bool violated = !r.clean() || r.rate < e.fastest_falsified_rate;
      const Verdict v = !violated ? Verdict::kPass
                                  : (decides ? Verdict::kFail : Verdict::kNotApplicable);
      cases += XmlCase("apverify.control_rate", "rate_" + model::FormatNumber(r.rate) + "Hz" + (r.self_check ? "_self_check" : ""), v,
                       RateClaim(r, e.fastest_falsified_rate) +
                           (r.replay_command.empty() ? "" : "; replay: " + r.replay_command),
                       0);
      ++n;
      f += v == Verdict::kFail;
      s += v == Verdict::kNotApplicable;
      count(v);
    }
    suite("apverify.control_rate", cases, n, f, s);
  }
  {
    // Every claim with its label: a pass says what it rests on, a claim
    // not shown is skipped, a refuted one fails.
    std::string cases;
    long n = 0, f = 0, sk = 0;
    for (const Claim& c : EvidenceClaims(e)) {
      const Verdict v = !c.holds                  ? Verdict::kFail
                        : c.label == "not shown" ? Verdict::kNotExercised
                                                 : Verdict::kPass;
      std::string msg = ClaimLabelText(c) + ": " + c.statement;
      for (const ClaimBasis& b : c.rests_on) msg += "; " + b.id + " (" + b.status + "): " + b.how;
      cases += XmlCase("apverify.claims", c.id + (c.subject.empty() ? "" : " " + c.subject), v,
                       msg, 0, true);
      ++n;
      f += v == Verdict::kFail;
      sk += v == Verdict::kNotExercised;
      count(v);
    }
    if (n > 0) suite("apverify.claims", cases, n, f, sk);
  }
  if (!e.skipped.empty()) {  // what the command did not run: visible in CI, never a pass
    std::string cases;
    for (const std::string& s : e.skipped) {
      const std::string name = s.substr(0, s.find(':'));
      cases += XmlCase("apverify.not_run", name, Verdict::kNotExercised,
                       "not run by " + e.command + ": " + s, 0);
      count(Verdict::kNotExercised);
    }
    const long n = static_cast<long>(e.skipped.size());
    suite("apverify.not_run", cases, n, 0, n);
  }
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<testsuites name=\"apverify " << EscapeXml(e.command) << " " << EscapeXml(e.config_name)
    << "\" tests=\"" << tests << "\" failures=\"" << failures << "\" skipped=\"" << skipped
    << "\" time=\"" << Seconds(e.wall_time_s) << "\">\n"
    << suites.str() << "</testsuites>\n";
  return x.str();
}

}  // namespace apverify::reports
