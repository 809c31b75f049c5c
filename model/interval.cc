#include "model/interval.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <mpfr.h>

namespace apverify::model {
namespace {

constexpr mpfr_prec_t kPrecision = 128;  // for the extrema's positions [bits]

// MPFR's variables of one thread, initialised once (an enclosure is asked
// for every revolute dof of every box of a branch-and-bound).
struct Mpfr {
  mpfr_t x, y, pi_lo, pi_hi, phi_lo, phi_hi, t;
  Mpfr() {
    mpfr_inits2(kPrecision, x, y, pi_lo, pi_hi, phi_lo, phi_hi, t, static_cast<mpfr_ptr>(nullptr));
    mpfr_const_pi(pi_lo, MPFR_RNDD);
    mpfr_const_pi(pi_hi, MPFR_RNDU);
  }
  ~Mpfr() { mpfr_clears(x, y, pi_lo, pi_hi, phi_lo, phi_hi, t, static_cast<mpfr_ptr>(nullptr)); }
};

Mpfr& Vars() {
  thread_local Mpfr m;
  return m;
}

// f(v) rounded down and up: MPFR's sin and cos are correctly rounded in every
// rounding mode, so [down, up] holds the exact value. `v` is a double, exact
// in 128 bits.
void EnclosePoint(int (*f)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t), double v, double* lo,
                  double* hi) {
  Mpfr& m = Vars();
  mpfr_set_d(m.x, v, MPFR_RNDN);  // exact
  f(m.y, m.x, MPFR_RNDD);
  *lo = mpfr_get_d(m.y, MPFR_RNDD);
  f(m.y, m.x, MPFR_RNDU);
  *hi = mpfr_get_d(m.y, MPFR_RNDU);
}

// The extrema of sin (phase pi/2) and cos (phase 0) lie at phase + k pi, a
// maximum for even k and a minimum for odd k. Which k may lie within [lo, hi]:
// k from ceil of a lower bound of (lo - phase) / pi to floor of an upper bound
// of (hi - phase) / pi, each rounded so that the range can only grow.
void ExtremaWithin(double lo, double hi, bool half_pi_phase, bool* has_max, bool* has_min) {
  Mpfr& m = Vars();
  if (half_pi_phase) {
    mpfr_div_2ui(m.phi_lo, m.pi_lo, 1, MPFR_RNDD);
    mpfr_div_2ui(m.phi_hi, m.pi_hi, 1, MPFR_RNDU);
  } else {
    mpfr_set_zero(m.phi_lo, 1);
    mpfr_set_zero(m.phi_hi, 1);
  }
  // A lower bound of (lo - phase) / pi.
  mpfr_set_d(m.x, lo, MPFR_RNDN);
  mpfr_sub(m.t, m.x, m.phi_hi, MPFR_RNDD);
  mpfr_div(m.t, m.t, mpfr_sgn(m.t) >= 0 ? m.pi_hi : m.pi_lo, MPFR_RNDD);
  mpfr_ceil(m.t, m.t);
  const long k_lo = mpfr_get_si(m.t, MPFR_RNDD);
  // An upper bound of (hi - phase) / pi.
  mpfr_set_d(m.x, hi, MPFR_RNDN);
  mpfr_sub(m.t, m.x, m.phi_lo, MPFR_RNDU);
  mpfr_div(m.t, m.t, mpfr_sgn(m.t) >= 0 ? m.pi_lo : m.pi_hi, MPFR_RNDU);
  mpfr_floor(m.t, m.t);
  const long k_hi = mpfr_get_si(m.t, MPFR_RNDU);
  *has_max = *has_min = false;
  if (k_lo > k_hi) return;
  if (k_hi > k_lo) {
    *has_max = *has_min = true;
    return;
  }
  const bool even = k_lo % 2 == 0;
  *has_max = even;
  *has_min = !even;
}

Interval EncloseOne(int (*f)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t), bool half_pi_phase, double lo,
                    double hi) {
  double a_lo, a_hi, b_lo, b_hi;
  EnclosePoint(f, lo, &a_lo, &a_hi);
  EnclosePoint(f, hi, &b_lo, &b_hi);
  double inf = std::min(a_lo, b_lo), sup = std::max(a_hi, b_hi);
  bool has_max, has_min;
  ExtremaWithin(lo, hi, half_pi_phase, &has_max, &has_min);
  if (has_max) sup = 1;
  if (has_min) inf = -1;
  return Interval(std::max(-1.0, inf), std::min(1.0, sup));
}

}  // namespace

void EncloseSinCos(double lo, double hi, Interval* sin_out, Interval* cos_out) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
    throw std::invalid_argument("EncloseSinCos: the angles must be finite with lo <= hi");
  if (hi - lo >= 6.3) {  // more than a turn: every value
    *sin_out = *cos_out = Interval(-1, 1);
    return;
  }
  *sin_out = EncloseOne(&mpfr_sin, true, lo, hi);
  *cos_out = EncloseOne(&mpfr_cos, false, lo, hi);
}

}  // namespace apverify::model
