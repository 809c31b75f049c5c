#pragma once
/// @file
/// Parameters of the self-collision-avoidance safety laws: the additive
/// artificial-potential baseline "AP" (paper sec. 2.3, eqs. 6-10) and the
/// energy-bounded method "AP+" (paper sec. 3, eqs. 13-28). Defaults are the
/// paper's Table 1. Ablation switches exist so that deliberately unsafe
/// ("mutant") configurations stay expressible; Validate() rejects only values
/// that make the laws undefined, Warnings() flags values that void the
/// collision-avoidance guarantee.

#include <string>
#include <vector>

namespace apverify::analysis {

/// A rule a parameter breaks: the struct and field, the value, the rule.
struct ParamViolation {
  std::string field;  ///< e.g. "d_start"
  double value{0};
  std::string rule;   ///< e.g. "0 < d_end < d_start (d_end = 0.3)"
  /// "ApPlusParams.d_start = 0.2 violates 0 < d_end < d_start (...)".
  std::string Message(const char* type) const;
};

/// A well-defined parameter choice that voids the guarantee (kUnsafe: a
/// precondition of sec. 3.1 is broken) or deviates from the method (kAblation).
struct ParamWarning {
  enum class Kind { kUnsafe, kAblation };
  Kind kind{Kind::kUnsafe};
  std::string field;  ///< the parameter it is about, e.g. "E_A_max"
  std::string text;   ///< "UNSAFE: ApPlusParams.E_A_max = ..." (the kind's word first)
};

/// Which safety law sits after the nominal controller.
enum class Method {
  kNone,           ///< f = f_o (no safety module).
  kAp,             ///< Classic additive potential method, eqs. (6)-(10).
  kApPlus,         ///< Transitional law with limiting, eqs. (14)-(28).
  kApPlusSwitch,   ///< Basic energy switching law, eq. (13).
};

/// "none", "ap", "ap+", "ap+switch".
const char* ToString(Method method);

/// Whether the method regulates E_A (AP+ and the switching law): the energy
/// bound of eq. 11 and the invariants above E_A,max apply to it.
inline bool HasEnergyLaw(Method method) {
  return method == Method::kApPlus || method == Method::kApPlusSwitch;
}

/// Parses the spellings returned by ToString(Method). Returns false (and
/// leaves *method untouched) for anything else.
bool ParseMethod(const std::string& text, Method* method);

/// Baseline AP (paper sec. 2.3). Defaults: Table 1, row "AP".
struct ApParams {
  double d0{0.8};         ///< range of repulsion d_0 [m], eq. (7); > 0
  double alpha{25000.0};  ///< spring stiffness alpha [N/m], eq. (7); > 0
  double kappa{10000.0};  ///< peak damping kappa [N s/m], eq. (9); > 0
  /// Ablation: false drops f_D (eq. 10) entirely.
  bool enable_damping{true};

  /// One message per violated rule, each naming the field, its value and the
  /// rule ("ApParams.alpha = -1 violates alpha > 0"). Empty means valid.
  std::vector<std::string> Validate() const;
  /// The same as structured violations.
  std::vector<ParamViolation> Violations() const;

  /// Reference energy for AP: the potential of a single pair in contact,
  /// U(0) = alpha d0^2 / 2 [J] (eq. 7). AP has no energy bound of its own (its
  /// V_A is a sum over pairs, so eq. 12 does not hold); this value is what the
  /// diagnostics report as V_c_hat.
  double VcHat() const { return 0.5 * alpha * d0 * d0; }
};

/// AP+ (paper sec. 3). Defaults: Table 1, row "AP+".
struct ApPlusParams {
  double d0{0.8};          ///< potential range d_0 [m], eq. (14); > 0
  double d_start{0.2};     ///< acceleration limiting starts [m], eq. (23)
  double d_end{0.144};     ///< acceleration limiting is complete [m], eq. (23);
                           ///< 0 < d_end < d_start
  double alpha{10000.0};   ///< potential strength alpha [N], eq. (14); > 0
  double kappa{2500.0};    ///< damping constant kappa [N s/m], eq. (17); > 0
  double epsilon{10.0};    ///< omega_A slope epsilon [s/m], eq. (16); > 0
  double E_A_trans{4800.0};  ///< start of the transitional zone [J], eq. (19)
  double E_A_max{6800.0};    ///< energy ceiling [J], eq. (19);
                             ///< 0 < E_A_trans < E_A_max
  double a_max{5.0};       ///< bound on the closest points' approach
                           ///< acceleration [m/s^2], eq. (26); > 0
  double f_max{50000.0};   ///< nominal-norm limit at lambda_E = 1 [N or N m,
                           ///< mixed as in the paper], eq. (18); > 0
  double gamma{8.0};       ///< lambda_A slope gamma [-], eq. (21); > 1

  /// Ablation: false drops the damping f_D (eq. 17).
  bool enable_damping{true};
  /// Ablation: true holds omega_A = 1 (eq. 16 disabled), i.e. the potential
  /// force is never suppressed while the closest points separate.
  bool hold_omega_one{false};
  /// Ablation: false skips both limiting stages (eqs. 23-28), f_o^L = f_o - g.
  bool enable_limiting{true};

  /// One message per violated rule, each naming the field, its value and the
  /// rule. Empty means valid. Unsafe but well-defined choices (e.g.
  /// E_A_max >= V_c_hat) are not errors; see Warnings().
  std::vector<std::string> Validate() const;
  std::vector<ParamViolation> Violations() const;

  /// Loud warnings for configurations that are well defined but void the
  /// energy-bound guarantee of sec. 3.1 (E_A_max must be < V_c_hat) or that
  /// disable a safety ingredient through an ablation switch.
  std::vector<ParamWarning> Warnings() const;

  /// V_c_hat = sup over collision-free q of V_A = alpha d0 [J] (eqs. 11, 14).
  double VcHat() const { return alpha * d0; }
};

/// Parameters of every method; the factory reads the part its method needs
/// (kAp: ap; kApPlus and kApPlusSwitch: ap_plus; kNone: nothing).
struct SafetyParams {
  ApParams ap;
  ApPlusParams ap_plus;

  /// Validate() of the part `method` uses (empty for kNone).
  std::vector<std::string> Validate(Method method) const;
  /// Warnings() of the part `method` uses (empty for kNone and kAp; for
  /// ap+switch only those about what eq. 13 uses).
  std::vector<ParamWarning> Warnings(Method method) const;
};

/// A field of ApParams or ApPlusParams by name, the key that scenario files,
/// counterexample files and the tuner's outputs use: one table, so that every
/// reader and writer knows the same fields. Exactly one of the pointers is
/// set.
template <typename Params>
struct ParamField {
  const char* key;
  double Params::*number;
  bool Params::*flag;
};
/// The fields, in the order files list them.
const std::vector<ParamField<ApParams>>& ApParamFields();
const std::vector<ParamField<ApPlusParams>>& ApPlusParamFields();

/// The warnings' texts, one each.
std::vector<std::string> WarningTexts(const std::vector<ParamWarning>& warnings);
/// Whether any warning breaks a precondition (Kind::kUnsafe).
bool AnyUnsafe(const std::vector<ParamWarning>& warnings);

}  // namespace apverify::analysis
