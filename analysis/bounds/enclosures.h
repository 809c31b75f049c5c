#pragma once
/// @file
/// Verified suprema over the whole joint box (docs/sampled_data.md, "Verified
/// enclosures"): a branch and bound over boxes of configurations, each box's
/// bound an interval evaluation of box_terms.h (outward rounding throughout),
/// each box's centre a sample. A box is split until, for every quantity, its
/// bound lies within `tolerance` of the largest sample found anywhere; the
/// supremum over the joint box is then at most the largest bound over the
/// boxes, and at least the largest sample. The boxes are processed in
/// generations whose results are merged in a fixed order, so the result
/// depends on neither the number of threads nor any seed.

#include <string>
#include <vector>

#include "model/robot_model.h"

namespace apverify::analysis::bounds {

struct EnclosureOptions {
  /// A box is done with a quantity once its bound is at most (1 +
  /// tolerance) times the largest sample of the quantity: `tolerance` for
  /// the free power P and v_q (the sampled-data peak moves most with them),
  /// 5 times it for the collision bodies' speeds, 10 times for the rest
  /// (accelerations, Lipschitz constants).
  double tolerance{0.01};
  /// Box evaluations at most; when spent, the open boxes' bounds count as
  /// they are (still upper bounds, only looser).
  long max_boxes{100000};
  int threads{0};  ///< 0: the machine's cores
};

/// One quantity: the largest sample and the verified upper bound of its
/// supremum over the joint box.
struct EnclosedQuantity {
  std::string name;
  double sampled{0};
  double bound{INFINITY};
};

struct ModelEnclosure {
  double energy{0};  ///< [J] the ellipsoid's E (V_c_hat)
  bool computed{false};
  std::string why_not;  ///< why not computed (a prismatic dof without a finite range), else ""
  /// The joint box (a revolute dof of more than a turn, or unbounded, as one
  /// turn: its angle enters only through sin and cos).
  std::vector<double> lower, upper;
  std::vector<EnclosedQuantity> quantities;  ///< in BoxTerms' objective order
  std::vector<int> collision_bodies;         ///< description indices, BoxTerms' order
  long boxes{0};       ///< box evaluations
  long open_boxes{0};  ///< boxes still open when the budget ran out (0: converged)
  /// Stopped early: past 20,000 boxes most open boxes were still too wide
  /// to show M positive definite (a model the enclosure does not resolve).
  bool gave_up{false};
  double largest_gap{0};  ///< max over the quantities of bound / sampled - 1
  double seconds{0};      ///< wall time
  double tolerance{0};
  std::string cache_file;  ///< the cache file it was read from or written to ("" if none)
};

/// The joint box that EncloseModel encloses; false (and *why) for a
/// prismatic dof without a finite range.
bool JointBox(const model::RobotModel& model, std::vector<double>* lower,
              std::vector<double>* upper, std::string* why);

/// One line: "verified over the joint box: 33419 boxes, 27.5 s (every
/// bound within 10 % of its largest sample)", or why not.
std::string DescribeEnclosure(const ModelEnclosure& e);

/// Encloses every quantity of BoxTerms at energy `energy` over the joint box.
ModelEnclosure EncloseModel(const model::RobotModel& model, double energy,
                            const EnclosureOptions& options = {});

}  // namespace apverify::analysis::bounds
