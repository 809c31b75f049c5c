#include "analysis/falsification/statistics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace apverify::analysis {

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

uint64_t DeriveSeed(uint64_t master, uint64_t index) {
  return SplitMix64(SplitMix64(master) ^ index);
}

double ClopperPearsonUpper(long n, long k, double alpha) {
  if (n < 1) throw std::invalid_argument("ClopperPearsonUpper: n = " + std::to_string(n) +
                                         " violates n >= 1");
  if (k < 0) throw std::invalid_argument("ClopperPearsonUpper: k = " + std::to_string(k) +
                                         " violates k >= 0");
  if (!(alpha > 0 && alpha < 1))
    throw std::invalid_argument("ClopperPearsonUpper: alpha = " + std::to_string(alpha) +
                                " violates 0 < alpha < 1");
  if (k >= n) return 1.0;
  // P[Bin(n, p) <= k], decreasing in p.
  auto cdf = [&](double p) {
    if (p <= 0) return 1.0;
    if (p >= 1) return 0.0;
    double sum = 0;
    for (long i = 0; i <= k; ++i) {
      const double log_term = std::lgamma(n + 1.0) - std::lgamma(i + 1.0) -
                              std::lgamma(n - i + 1.0) + i * std::log(p) +
                              (n - i) * std::log1p(-p);
      sum += std::exp(log_term);
    }
    return sum;
  };
  double lo = 0, hi = 1;
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (cdf(mid) > alpha) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace apverify::analysis
