#include "model/pair_survey.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace apverify::model {

PairSurvey SurveyPairs(const RobotModel& model, int samples, uint64_t seed,
                       const std::function<void(int)>& on_sample) {
  const auto& pairs = model.collision_pairs();
  PairSurvey s;
  s.samples = samples;
  s.min_distance.assign(pairs.size(), INFINITY);
  s.max_distance.assign(pairs.size(), 0);
  if (samples <= 0 || pairs.empty()) return s;
  std::mt19937_64 rng(seed);
  auto data = model.MakeData();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.num_dofs());
  Eigen::VectorXd q(model.num_dofs());
  std::vector<Eigen::Isometry3d> X(model.num_bodies());
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i < q.size(); ++i)
      q[i] = std::uniform_real_distribution<double>(model.dofs()[i].lower,
                                                    model.dofs()[i].upper)(rng);
    model.SetState(q, zero, data.get());
    for (int b = 0; b < model.num_bodies(); ++b) X[b] = model.body_pose(*data, b);
    for (size_t p = 0; p < pairs.size(); ++p) {
      const auto r =
          model.collision_world().QueryPair(static_cast<int>(p), X, geometry::Backend::kFast);
      s.min_distance[p] = std::min(s.min_distance[p], r.distance);
      s.max_distance[p] = std::max(s.max_distance[p], r.distance);
    }
    if (on_sample) on_sample(k + 1);
  }
  return s;
}

}  // namespace apverify::model
