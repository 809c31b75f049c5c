// apverify model show | check | pairs, and apverify distance.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>

#include <nlohmann/json.hpp>

#include "model/robot_model.h"
#include "model/yaml_reader.h"
#include "verifier/commands.h"
#include "verifier/common.h"

namespace apverify::verifier {

using nlohmann::json;

int RunModelShow(const ModelShowOptions& o) {
  const auto model = LoadModel(o.robot);
  const auto& d = model->description();
  if (o.json) {
    json j;
    j["name"] = d.name;
    j["source"] = d.source;
    j["dof"] = model->num_dofs();
    j["total_mass"] = model->total_mass();
    j["moving_mass"] = model->moving_mass();
    j["gravity"] = {d.gravity.x(), d.gravity.y(), d.gravity.z()};
    for (int b = 0; b < model->num_bodies(); ++b) {
      const auto& bd = d.bodies[b];
      j["bodies"].push_back({{"name", bd.name},
                             {"mass", bd.mass},
                             {"com", {bd.com.x(), bd.com.y(), bd.com.z()}},
                             {"fixed_base", model->is_base_body(b)},
                             {"collision_pieces", bd.collision.size()}});
    }
    for (const auto& jd : d.joints) {
      json jj = {{"name", jd.name}, {"type", model::ToString(jd.type)},
                 {"parent", jd.parent}, {"child", jd.child}};
      if (jd.type != model::JointType::kFixed) {
        jj["lower"] = jd.lower;
        jj["upper"] = jd.upper;
        jj["effort"] = jd.effort;
        jj["damping"] = jd.damping;
      }
      j["joints"].push_back(jj);
    }
    j["collision_pairs"] = model->collision_pairs().size();
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  std::printf("robot %s (%s)\n", d.name.c_str(), d.source.c_str());
  std::printf("  %d dof, total mass %.1f kg, moving mass %.1f kg, %zu collision pairs\n\n",
              model->num_dofs(), model->total_mass(), model->moving_mass(),
              model->collision_pairs().size());
  std::printf("  %-20s %9s  %-6s %s\n", "body", "mass [kg]", "pieces", "");
  for (int b = 0; b < model->num_bodies(); ++b)
    std::printf("  %-20s %9.1f  %-6zu %s\n", d.bodies[b].name.c_str(), d.bodies[b].mass,
                d.bodies[b].collision.size(), model->is_base_body(b) ? "fixed base" : "");
  std::printf("\n  %-24s %-9s %-16s %-16s %9s %9s %10s %9s\n", "joint", "type", "parent",
              "child", "lower", "upper", "effort", "damping");
  for (const auto& jd : d.joints) {
    if (jd.type == model::JointType::kFixed) {
      std::printf("  %-24s %-9s %-16s %-16s\n", jd.name.c_str(), "fixed", jd.parent.c_str(),
                  jd.child.c_str());
    } else {
      std::printf("  %-24s %-9s %-16s %-16s %9.4f %9.4f %10.0f %9.0f\n", jd.name.c_str(),
                  model::ToString(jd.type), jd.parent.c_str(), jd.child.c_str(), jd.lower,
                  jd.upper, jd.effort, jd.damping);
    }
  }
  return kOk;
}

int RunModelCheck(const ModelCheckOptions& o) {
  const auto model = LoadModel(o.file);
  std::printf("%s: ok (%d dof, %d bodies, %.1f kg, %zu collision pairs)\n", o.file.c_str(),
              model->num_dofs(), model->num_bodies(), model->total_mass(),
              model->collision_pairs().size());
  return kOk;
}

int RunModelPairs(const ModelPairsOptions& o) {
  if (o.sample < 0) throw UsageError("--sample = " + std::to_string(o.sample) + "; must be >= 0");
  if (!(o.d0 > 0)) throw UsageError("--d0 = " + std::to_string(o.d0) + "; must be > 0");
  const auto model = LoadModel(o.robot);
  const auto& d = model->description();
  const auto& pairs = model->collision_pairs();
  std::vector<double> dmin(pairs.size(), INFINITY), dmax(pairs.size(), 0);
  if (o.sample > 0) {
    std::mt19937_64 rng(o.seed);
    auto data = model->MakeData();
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model->num_dofs());
    Eigen::VectorXd q(model->num_dofs());
    std::vector<Eigen::Isometry3d> X(model->num_bodies());
    for (int s = 0; s < o.sample; ++s) {
      for (int i = 0; i < q.size(); ++i)
        q[i] = std::uniform_real_distribution<double>(model->dofs()[i].lower,
                                                      model->dofs()[i].upper)(rng);
      model->SetState(q, zero, data.get());
      for (int b = 0; b < model->num_bodies(); ++b) X[b] = model->body_pose(*data, b);
      for (size_t p = 0; p < pairs.size(); ++p) {
        const auto r = model->collision_world().QueryPair(static_cast<int>(p), X,
                                                          geometry::Backend::kFast);
        dmin[p] = std::min(dmin[p], r.distance);
        dmax[p] = std::max(dmax[p], r.distance);
      }
      ProgressLine("sampling", s + 1, o.sample);
    }
  }
  auto verdict = [&](size_t p) -> std::string {
    if (o.sample == 0) return "";
    if (dmax[p] <= 0) return "always in contact";
    if (dmin[p] > o.d0) return "never within d0";
    return "";
  };
  if (o.json) {
    json j;
    j["robot"] = d.name;
    j["samples"] = o.sample;
    j["seed"] = o.seed;
    j["d0"] = o.d0;
    for (size_t p = 0; p < pairs.size(); ++p) {
      json jp = {{"a", d.bodies[pairs[p].first].name}, {"b", d.bodies[pairs[p].second].name}};
      if (o.sample > 0) {
        jp["min_distance"] = dmin[p];
        jp["max_distance"] = dmax[p];
        jp["verdict"] = verdict(p);
      }
      j["pairs"].push_back(jp);
    }
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  std::printf("%zu collision pairs of %s", pairs.size(), d.name.c_str());
  if (o.sample > 0) std::printf(", %d random configurations (seed %llu)", o.sample,
                                static_cast<unsigned long long>(o.seed));
  std::printf("\n");
  for (size_t p = 0; p < pairs.size(); ++p) {
    std::printf("  %-18s %-18s", d.bodies[pairs[p].first].name.c_str(),
                d.bodies[pairs[p].second].name.c_str());
    if (o.sample > 0) std::printf("  min %7.3f m  max %7.3f m  %s", dmin[p], dmax[p],
                                  verdict(p).c_str());
    std::printf("\n");
  }
  if (o.sample > 0)
    std::printf("Pairs marked here are candidates for disable_collisions in the description.\n");
  return kOk;
}

int RunDistance(const DistanceOptions& o) {
  geometry::Backend backend;
  if (o.backend == "fast") backend = geometry::Backend::kFast;
  else if (o.backend == "exact") backend = geometry::Backend::kExact;
  else throw UsageError("--backend = " + o.backend + "; must be fast or exact");
  if (!(o.d0 > 0)) throw UsageError("--d0 = " + std::to_string(o.d0) + "; must be > 0");
  const auto model = LoadModel(o.robot);
  const auto& d = model->description();
  if (static_cast<int>(o.q.size()) != model->num_dofs())
    throw UsageError("--q has " + std::to_string(o.q.size()) + " values; " + d.name + " has " +
                     std::to_string(model->num_dofs()) + " dofs");
  Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(o.q.data(), o.q.size());
  for (int i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i]))
      throw UsageError("--q[" + std::to_string(i) + "] is not a finite number");
  auto data = model->MakeData();
  model->SetState(q, Eigen::VectorXd::Zero(q.size()), data.get());
  std::vector<Eigen::Isometry3d> X(model->num_bodies());
  for (int b = 0; b < model->num_bodies(); ++b) X[b] = model->body_pose(*data, b);
  geometry::QueryResult r;
  model->collision_world().Query(X, o.d0, backend, &r);
  const auto name = [&](int b) { return d.bodies[b].name; };
  const auto& c = r.closest;
  if (o.json) {
    json j;
    j["backend"] = o.backend;
    j["q"] = o.q;
    j["d_star"] = c.distance;
    j["pair"] = {name(c.body_a), name(c.body_b)};
    j["p1"] = {c.p_WA.x(), c.p_WA.y(), c.p_WA.z()};
    j["p2"] = {c.p_WB.x(), c.p_WB.y(), c.p_WB.z()};
    if (backend == geometry::Backend::kExact)
      j["d_star_squared_exact"] = c.exact_sq_numerator + "/" + c.exact_sq_denominator;
    j["d0"] = o.d0;
    j["pairs"] = json::array();
    for (const auto& p : r.within)
      j["pairs"].push_back({{"a", name(p.body_a)}, {"b", name(p.body_b)}, {"distance", p.distance}});
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  std::printf("d* = %.9f m between %s and %s (%s tier)\n", c.distance, name(c.body_a).c_str(),
              name(c.body_b).c_str(), o.backend.c_str());
  std::printf("  p1 = (%.6f, %.6f, %.6f) on %s\n", c.p_WA.x(), c.p_WA.y(), c.p_WA.z(),
              name(c.body_a).c_str());
  std::printf("  p2 = (%.6f, %.6f, %.6f) on %s\n", c.p_WB.x(), c.p_WB.y(), c.p_WB.z(),
              name(c.body_b).c_str());
  if (backend == geometry::Backend::kExact)
    std::printf("  d*^2 = %s / %s exactly\n", c.exact_sq_numerator.c_str(),
                c.exact_sq_denominator.c_str());
  std::printf("%zu pairs within d0 = %.3f m\n", r.within.size(), o.d0);
  for (const auto& p : r.within)
    std::printf("  %-18s %-18s %.6f m\n", name(p.body_a).c_str(), name(p.body_b).c_str(),
                p.distance);
  return kOk;
}

}  // namespace apverify::verifier
