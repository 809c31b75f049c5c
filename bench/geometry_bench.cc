// Benchmarks of the geometry tiers: one pair of pieces in each tier (boxes
// and 12-sided prisms), and a full Query over a synthetic world of 15 bodies
// with 1-4 pieces each and 50 collision pairs in each tier. Run with
// --benchmark_repetitions=N to get medians.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Geometry>

#include "geometry/collision_world.h"
#include "geometry/convex_piece.h"

namespace apverify::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

ConvexPiece Box(const Vector3d& h) {
  std::vector<Vector3d> v;
  for (int i = 0; i < 8; ++i) {
    v.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  }
  return ConvexPiece::FromPoints(v, "box");
}

ConvexPiece Prism(int n, double r, double hz, const Vector3d& offset = Vector3d::Zero()) {
  std::vector<Vector3d> v;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    v.push_back(offset + Vector3d(r * std::cos(t), r * std::sin(t), -hz));
    v.push_back(offset + Vector3d(r * std::cos(t), r * std::sin(t), hz));
  }
  return ConvexPiece::FromPoints(v, "prism");
}

Isometry3d RandomPose(std::mt19937_64& rng, double t) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-t, t);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  Isometry3d X = Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Vector3d(u(rng), u(rng), u(rng));
  return X;
}

// Random separated poses of two pieces: B 0.05-0.3 m beyond A's bounding sphere.
struct PairCase {
  ConvexPiece a, b;
  std::vector<Isometry3d> X_WA, X_WB;
};

PairCase MakePairCase(const ConvexPiece& a, const ConvexPiece& b) {
  PairCase c{a, b, {}, {}};
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> gap(0.05, 0.3);
  for (int i = 0; i < 64; ++i) {
    const Isometry3d X_WA = RandomPose(rng, 0.5);
    Isometry3d X_WB = RandomPose(rng, 0.0);
    const Vector3d dir = RandomPose(rng, 0.0).linear().col(0);
    X_WB.translation() =
        X_WA.translation() + dir * (a.bounding_radius() + b.bounding_radius() + gap(rng));
    c.X_WA.push_back(X_WA);
    c.X_WB.push_back(X_WB);
  }
  return c;
}

void RunPair(benchmark::State& state, const PairCase& c, Backend backend) {
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % c.X_WA.size();
    PairResult r = backend == Backend::kFast ? FastPieceDistance(c.a, c.X_WA[k], c.b, c.X_WB[k])
                                             : ExactPieceDistance(c.a, c.X_WA[k], c.b, c.X_WB[k]);
    benchmark::DoNotOptimize(r);
  }
}

const PairCase& Boxes() {
  static const PairCase c =
      MakePairCase(Box(Vector3d(0.1, 0.05, 0.2)), Box(Vector3d(0.15, 0.1, 0.05)));
  return c;
}
const PairCase& Prisms() {
  static const PairCase c = MakePairCase(Prism(12, 0.08, 0.2), Prism(12, 0.05, 0.15));
  return c;
}

void BM_PairFastBoxes(benchmark::State& s) { RunPair(s, Boxes(), Backend::kFast); }
void BM_PairExactBoxes(benchmark::State& s) { RunPair(s, Boxes(), Backend::kExact); }
void BM_PairFastPrisms12(benchmark::State& s) { RunPair(s, Prisms(), Backend::kFast); }
void BM_PairExactPrisms12(benchmark::State& s) { RunPair(s, Prisms(), Backend::kExact); }

// A robot-like synthetic world: 15 links of 1-4 pieces (boxes and 12-sided
// prisms, 5-20 cm), 50 pairs of non-adjacent links, and 64 configurations in
// which the links wander about a 1.2 m workspace around a chain layout.
struct World {
  CollisionWorld world;
  std::vector<std::vector<Isometry3d>> configs;
};

World MakeWorld() {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> size(0.05, 0.2), off(-0.1, 0.1);
  std::uniform_int_distribution<int> npieces(1, 4);
  std::vector<CollisionBody> bodies(15);
  for (int i = 0; i < 15; ++i) {
    bodies[i].name = "link" + std::to_string(i);
    const int n = npieces(rng);
    for (int k = 0; k < n; ++k) {
      if ((i + k) % 2 == 0) {
        std::vector<Vector3d> v;
        const Vector3d h(size(rng) / 2, size(rng) / 2, size(rng) / 2);
        const Vector3d c(off(rng), off(rng), off(rng));
        for (int j = 0; j < 8; ++j) {
          v.push_back(c + Vector3d((j & 1) ? h.x() : -h.x(), (j & 2) ? h.y() : -h.y(),
                                   (j & 4) ? h.z() : -h.z()));
        }
        bodies[i].pieces.push_back(ConvexPiece::FromPoints(v, bodies[i].name));
      } else {
        bodies[i].pieces.push_back(
            Prism(12, size(rng) / 2, size(rng) / 2, Vector3d(off(rng), off(rng), off(rng))));
      }
    }
  }
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < 15 && pairs.size() < 50; ++i) {
    for (int j = i + 2; j < 15 && pairs.size() < 50; j += 2) pairs.emplace_back(i, j);
  }
  World w{CollisionWorld(std::move(bodies), pairs), {}};
  for (int c = 0; c < 64; ++c) {
    std::vector<Isometry3d> X(15);
    for (int i = 0; i < 15; ++i) {
      X[i] = RandomPose(rng, 0.15);
      // A folded chain: links on a helix of radius 0.5 m, 0.07 m rise per link.
      const double t = 0.45 * i;
      X[i].translation() += Vector3d(0.5 * std::cos(t), 0.5 * std::sin(t), 0.07 * i);
    }
    w.configs.push_back(std::move(X));
  }
  return w;
}

const World& SyntheticWorld() {
  static const World w = MakeWorld();
  return w;
}

void RunQuery(benchmark::State& state, Backend backend) {
  const World& w = SyntheticWorld();
  QueryResult out;
  std::size_t i = 0;
  double calls = 0, within = 0;
  for (auto _ : state) {
    w.world.Query(w.configs[i++ % w.configs.size()], 0.05, backend, &out);
    calls += out.narrow_phase_calls;
    within += out.within.size();
    benchmark::DoNotOptimize(out.closest.distance);
  }
  state.counters["narrow_calls"] = benchmark::Counter(calls, benchmark::Counter::kAvgIterations);
  state.counters["within"] = benchmark::Counter(within, benchmark::Counter::kAvgIterations);
}

void BM_QueryFast(benchmark::State& s) { RunQuery(s, Backend::kFast); }
void BM_QueryExact(benchmark::State& s) { RunQuery(s, Backend::kExact); }

BENCHMARK(BM_PairFastBoxes);
BENCHMARK(BM_PairExactBoxes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PairFastPrisms12);
BENCHMARK(BM_PairExactPrisms12)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QueryFast)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QueryExact)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace apverify::geometry

BENCHMARK_MAIN();
