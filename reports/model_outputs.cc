#include "reports/model_outputs.h"

#include "reports/printf.h"

#include "model/number_format.h"

#include <cstdarg>
#include <cstdio>

namespace apverify::reports {
namespace {

using nlohmann::json;

std::string Verdict(const model::PairSurvey& s, size_t p, double d0) {
  if (s.samples == 0) return "";
  if (s.max_distance[p] <= 0) return "always in contact";
  if (s.min_distance[p] > d0) return "never within d0";
  return "";
}

// Each collision piece: what it stands for, and its convex hull's volume
// beside the volume of what it stands for (a mesh's own, a primitive's).
json PiecesJson(const model::BodyDescription& bd) {
  json out = json::array();
  for (size_t i = 0; i < bd.collision.size(); ++i) {
    json p = {{"hull_volume", bd.collision[i].volume()},
              {"hull_vertices", bd.collision[i].vertices().size()}};
    if (i < bd.collision_sources.size()) {
      const model::PieceSource& src = bd.collision_sources[i];
      p["source"] = src.source;
      p["file"] = src.file;
      p["source_volume"] = src.source_volume;
    }
    out.push_back(p);
  }
  return out;
}

std::string PiecesText(const model::RobotDescription& d) {
  std::string t = Printf(
      "\n  collision pieces: each counts as its convex hull\n  %-20s %-44s %12s %12s %8s\n",
      "body", "piece", "source [m3]", "hull [m3]", "hull/src");
  for (const auto& bd : d.bodies)
    for (size_t i = 0; i < bd.collision.size(); ++i) {
      const double hull = bd.collision[i].volume();
      std::string what = "vertices";
      double src = hull;
      if (i < bd.collision_sources.size()) {
        what = bd.collision_sources[i].source;
        src = bd.collision_sources[i].source_volume;
      }
      if (what.size() > 44) what = "..." + what.substr(what.size() - 41);
      const std::string ratio = src > 0 ? Printf("%8.3f", hull / src) : "       -";
      t += Printf("  %-20s %-44s %12.5g %12.5g %s\n", bd.name.c_str(), what.c_str(), src, hull,
                  ratio.c_str());
    }
  if (!d.disabled_collisions.empty()) {
    t += Printf("\n  %zu disabled collision pairs\n", d.disabled_collisions.size());
    for (const auto& off : d.disabled_collisions)
      t += Printf("  %-20s %-20s %s\n", off.a.c_str(), off.b.c_str(), off.reason.c_str());
  }
  for (const auto& n : d.notes) t += "  note: " + n + "\n";
  return t;
}

}  // namespace

json ModelJson(const model::RobotModel& m) {
  const auto& d = m.description();
  json j;
  j["name"] = d.name;
  j["source"] = d.source;
  j["dof"] = m.num_dofs();
  j["total_mass"] = m.total_mass();
  j["moving_mass"] = m.moving_mass();
  j["gravity"] = {d.gravity.x(), d.gravity.y(), d.gravity.z()};
  for (int b = 0; b < m.num_bodies(); ++b) {
    const auto& bd = d.bodies[b];
    j["bodies"].push_back({{"name", bd.name},
                           {"mass", bd.mass},
                           {"com", {bd.com.x(), bd.com.y(), bd.com.z()}},
                           {"fixed_base", m.is_base_body(b)},
                           {"collision_pieces", bd.collision.size()},
                           {"pieces", PiecesJson(bd)}});
  }
  for (const auto& jd : d.joints) {
    json jj = {{"name", jd.name}, {"type", model::ToString(jd.type)},
               {"parent", jd.parent}, {"child", jd.child}};
    if (jd.type != model::JointType::kFixed) {
      jj["lower"] = jd.lower;
      jj["upper"] = jd.upper;
      jj["effort"] = jd.effort;
      jj["damping"] = jd.damping;
      for (const model::Dof& x : m.dofs())
        if (x.joint >= 0 && d.joints[x.joint].name == jd.name) {
          jj["stop_stiffness"] = x.stop_stiffness;
          jj["stop_dissipation"] = x.stop_dissipation;
        }
    }
    j["joints"].push_back(jj);
  }
  j["collision_pairs"] = m.collision_pairs().size();
  for (const auto& off : d.disabled_collisions)
    j["disabled_collisions"].push_back({{"a", off.a}, {"b", off.b}, {"reason", off.reason}});
  j["input_files"] = d.input_files;
  j["notes"] = d.notes;
  return j;
}

std::string ModelText(const model::RobotModel& m) {
  const auto& d = m.description();
  std::string t = Printf("robot %s (%s)\n", d.name.c_str(), d.source.c_str());
  t += Printf("  %d dof, total mass %.1f kg, moving mass %.1f kg, %zu collision pairs\n\n",
              m.num_dofs(), m.total_mass(), m.moving_mass(), m.collision_pairs().size());
  t += Printf("  %-20s %9s  %-6s %s\n", "body", "mass [kg]", "pieces", "");
  for (int b = 0; b < m.num_bodies(); ++b)
    t += Printf("  %-20s %9.1f  %-6zu %s\n", d.bodies[b].name.c_str(), d.bodies[b].mass,
                d.bodies[b].collision.size(), m.is_base_body(b) ? "fixed base" : "");
  // Limits, effort and damping as the description gives them (shortest
  // round-trip form: a damping of 0.5 prints as 0.5); the end stops resolved.
  t += Printf("\n  %-24s %-9s %-16s %-16s %13s %13s %10s %9s %11s %6s\n", "joint", "type",
              "parent", "child", "lower", "upper", "effort", "damping", "stop k", "stop d");
  const auto num = [](double x) { return model::FormatNumber(x); };
  for (const auto& jd : d.joints) {
    if (jd.type == model::JointType::kFixed) {
      t += Printf("  %-24s %-9s %-16s %-16s\n", jd.name.c_str(), "fixed", jd.parent.c_str(),
                  jd.child.c_str());
      continue;
    }
    const model::Dof* k = &m.dofs().front();
    for (const model::Dof& x : m.dofs())
      if (x.joint >= 0 && d.joints[x.joint].name == jd.name) k = &x;
    t += Printf("  %-24s %-9s %-16s %-16s %13s %13s %10s %9s %11s %6s\n", jd.name.c_str(),
                model::ToString(jd.type), jd.parent.c_str(), jd.child.c_str(),
                num(jd.lower).c_str(), num(jd.upper).c_str(), num(jd.effort).c_str(),
                num(jd.damping).c_str(), model::FormatSignificant(k->stop_stiffness, 4).c_str(),
                num(k->stop_dissipation).c_str());
  }
  return t + PiecesText(d);
}

json PairsJson(const model::RobotModel& m, const model::PairSurvey& s, uint64_t seed, double d0) {
  const auto& d = m.description();
  const auto& pairs = m.collision_pairs();
  json j;
  j["robot"] = d.name;
  j["samples"] = s.samples;
  j["seed"] = seed;
  j["d0"] = d0;
  for (size_t p = 0; p < pairs.size(); ++p) {
    json jp = {{"a", d.bodies[pairs[p].first].name}, {"b", d.bodies[pairs[p].second].name}};
    if (s.samples > 0) {
      jp["min_distance"] = s.min_distance[p];
      jp["max_distance"] = s.max_distance[p];
      jp["verdict"] = Verdict(s, p, d0);
    }
    j["pairs"].push_back(jp);
  }
  return j;
}

std::string PairsText(const model::RobotModel& m, const model::PairSurvey& s, uint64_t seed,
                      double d0) {
  const auto& d = m.description();
  const auto& pairs = m.collision_pairs();
  std::string t = Printf("%zu collision pairs of %s", pairs.size(), d.name.c_str());
  if (s.samples > 0)
    t += Printf(", %d random configurations (seed %llu)", s.samples,
                static_cast<unsigned long long>(seed));
  t += "\n";
  for (size_t p = 0; p < pairs.size(); ++p) {
    t += Printf("  %-18s %-18s", d.bodies[pairs[p].first].name.c_str(),
                d.bodies[pairs[p].second].name.c_str());
    if (s.samples > 0)
      t += Printf("  min %7.3f m  max %7.3f m  %s", s.min_distance[p], s.max_distance[p],
                  Verdict(s, p, d0).c_str());
    t += "\n";
  }
  if (s.samples > 0)
    t += "Pairs marked here are candidates for disable_collisions in the description.\n";
  return t;
}

json DistanceJson(const model::RobotModel& m, const Eigen::VectorXd& q,
                  const geometry::QueryResult& r, bool exact, double d0) {
  const auto& d = m.description();
  const auto name = [&](int b) { return d.bodies[b].name; };
  const auto& c = r.closest;
  json j;
  j["backend"] = exact ? "exact" : "fast";
  j["q"] = std::vector<double>(q.data(), q.data() + q.size());
  j["d_star"] = c.distance;
  j["pair"] = {name(c.body_a), name(c.body_b)};
  j["p1"] = {c.p_WA.x(), c.p_WA.y(), c.p_WA.z()};
  j["p2"] = {c.p_WB.x(), c.p_WB.y(), c.p_WB.z()};
  if (exact) j["d_star_squared_exact"] = c.exact_sq_numerator + "/" + c.exact_sq_denominator;
  j["d0"] = d0;
  j["pairs"] = json::array();
  for (const auto& p : r.within)
    j["pairs"].push_back({{"a", name(p.body_a)}, {"b", name(p.body_b)}, {"distance", p.distance}});
  return j;
}

std::string DistanceText(const model::RobotModel& m, const geometry::QueryResult& r, bool exact,
                         double d0) {
  const auto& d = m.description();
  const auto name = [&](int b) { return d.bodies[b].name; };
  const auto& c = r.closest;
  std::string t = Printf("d* = %.9f m between %s and %s (%s tier)\n", c.distance,
                         name(c.body_a).c_str(), name(c.body_b).c_str(),
                         exact ? "exact" : "fast");
  t += Printf("  p1 = (%.6f, %.6f, %.6f) on %s\n", c.p_WA.x(), c.p_WA.y(), c.p_WA.z(),
              name(c.body_a).c_str());
  t += Printf("  p2 = (%.6f, %.6f, %.6f) on %s\n", c.p_WB.x(), c.p_WB.y(), c.p_WB.z(),
              name(c.body_b).c_str());
  if (exact)
    t += Printf("  d*^2 = %s / %s exactly\n", c.exact_sq_numerator.c_str(),
                c.exact_sq_denominator.c_str());
  t += Printf("%zu pairs within d0 = %.3f m\n", r.within.size(), d0);
  for (const auto& p : r.within)
    t += Printf("  %-18s %-18s %.6f m\n", name(p.body_a).c_str(), name(p.body_b).c_str(),
                p.distance);
  return t;
}

}  // namespace apverify::reports
