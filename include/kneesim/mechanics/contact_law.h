#pragma once
// Normal contact laws: pressure as a function of the penetration at a contact node.
//
// Symbols: delta = penetration (m, positive when the surfaces overlap, delta = -gap),
// p = contact pressure (Pa, compressive positive), lambda = augmented-Lagrangian
// multiplier of a node (Pa).
//
// (a) Augmented Lagrangian (Simo & Laursen 1992; Wriggers, Computational Contact
//     Mechanics, 2006, sec. 6.3):  p = max(0, lambda + k_pen * delta),
//     with the Uzawa update lambda <- p after each equilibrium solve, repeated
//     until max(delta) < tolerance. k_pen (Pa/m) is a penalty, not a material
//     property; at convergence the surfaces are rigid to within the tolerance.
//     Between rigid surfaces Uzawa alone converges slowly (a node that has left
//     contact sheds its multiplier by only k_pen |delta| per update, while the load
//     concentrates elsewhere: measured, 20 updates left 25 um on the knee), so each
//     update also multiplies k_pen by penalty_growth (up to max_penalty_growth times
//     its initial value; Wriggers 2006 sec. 6.3 discusses such penalty updates),
//     which bounds the penetration by p / k_pen whatever the multipliers do. The
//     raised k_pen is kept for the next samples, as the multipliers are, so the
//     updates a sample needs are not repeated at every sample.
// (b) Elastic foundation (the compliant polyethylene layer; Bei & Fregly 2004,
//     Med Eng Phys 26:777; Blankevoort et al. 1991):  p = k * delta for delta > 0,
//     k = E (1 - nu) / ((1 + nu)(1 - 2 nu) h), E Young's modulus (Pa), nu Poisson's
//     ratio, h layer thickness (m).
// (c) Bilinear elastic foundation: as (b) up to the yield pressure p_y, then the
//     slope drops to k * hardening_ratio:  p = k delta for delta <= p_y / k,
//     p = p_y + hardening_ratio * k (delta - p_y / k) above. UHMWPE yields at about
//     25 MPa (Sauer et al. 2021 used a bilinear polyethylene with 25 MPa yield).
//     Nonlinear elastic: it unloads along the same curve, and keeps no history.
// (d) Elastoplastic foundation (the default): each node is a 1-D elastoplastic
//     spring per unit area with linear isotropic hardening (Simo & Hughes,
//     Computational Inelasticity, 1998, sec. 1.2-1.4). With s the node's permanent
//     set (plastic penetration, m, >= 0, its history):
//       p = k (delta - s)  while  k (delta - s) <= p_y + H s,   H = k r / (1 - r),
//     r = hardening_ratio, so that first loading follows law (c) exactly (slope
//     r k after yield). A trial pressure above the yield surface is returned to it
//     (backward Euler, exact for a linear law):
//       ds = (k (delta - s_n) - p_y - H s_n) / (k + H),  s = s_n + ds,
//       p = k (delta - s),  dp/d(delta) = k H / (k + H) = r k,
//     with s_n the set committed at the last sample. Unloading follows the elastic
//     slope; contact is lost at delta = s (the dent left in the polyethylene), and
//     reloading is elastic up to the raised yield pressure p_y + H s.
//
// Onset smoothing: each law's kink where contact begins is rounded over a pressure
// band x_s (onset_pressure): with x = k delta (+ lambda) the law's argument,
//   p = 0 for x <= -x_s/2,  p = (x + x_s/2)^2 / (2 x_s) for |x| < x_s/2,  p = x above,
// so the law is unchanged wherever it carries more than x_s/2 (and the augmented
// Lagrangian still converges to zero penetration), and is C1 everywhere. Without it
// every node entering contact is a jump in stiffness that stalls Newton's line
// search on conforming surfaces; with it the stiffness builds up over a penetration
// x_s / k (5 um for the defaults), which sets the size of the steps Newton can take.

#include <string>

namespace kneesim {

/// Which pressure-penetration law a contact pair uses.
enum class ContactLawKind {
  kAugmentedLagrangian,
  kElasticFoundation,
  kBilinearFoundation,
  kElastoplasticFoundation
};

/// Parses "augmented-lagrangian", "elastic-foundation", "bilinear" or "elastoplastic"; throws
/// InputError naming `source` and `field` otherwise.
ContactLawKind ParseContactLawKind(const std::string& text, const std::string& source,
                                   const std::string& field);
std::string ToString(ContactLawKind kind);

/// Pressure and its derivative with respect to the penetration.
struct PressureAndSlope {
  double pressure = 0.0;  ///< p, Pa
  double slope = 0.0;     ///< dp/d(delta), Pa/m
  /// Law (d): the permanent set after this step, m (the committed one if elastic).
  double permanent_set = 0.0;
};

/// Parameters and evaluation of one normal law.
struct NormalContactLaw {
  ContactLawKind kind = ContactLawKind::kAugmentedLagrangian;
  /// Penalty stiffness per unit area, Pa/m, for the augmented Lagrangian.
  double penalty = 1e11;
  double penalty_growth = 2.0;        ///< factor on k_pen per Uzawa update, >= 1
  double max_penalty_growth = 64.0;   ///< largest k_pen / initial k_pen, >= 1
  /// Largest penetration accepted by the augmented Lagrangian, m.
  double penetration_tolerance = 1e-5;
  /// Foundation stiffness per unit area k, Pa/m (laws b and c).
  double foundation_stiffness = 0.0;
  /// Yield pressure p_y, Pa (laws c and d).
  double yield_pressure = 25e6;
  /// Slope after yield as a fraction of k (laws c and d), dimensionless, in [0, 1]
  /// ([0, 1) for law d, whose plastic modulus k r / (1 - r) must be finite).
  double hardening_ratio = 0.05;
  /// x_s, Pa: the pressure band over which contact onset is rounded (>= 0).
  double onset_pressure = 0.5e6;

  /// Elastic-foundation stiffness k = E(1-nu)/((1+nu)(1-2nu)h), Pa/m. Requires
  /// E > 0, 0 <= nu < 0.5, h > 0.
  static double CalcFoundationStiffness(double youngs_modulus, double poisson_ratio,
                                        double thickness);

  /// Pressure at penetration `delta` (m) for a node with multiplier `lambda` (Pa;
  /// used by the augmented Lagrangian only) and committed permanent set
  /// `permanent_set` (m; used by the elastoplastic foundation only).
  PressureAndSlope CalcPressure(double delta, double lambda, double permanent_set = 0.0) const;

  /// Whether the law keeps a permanent set per node (law d).
  bool HasPermanentSet() const { return kind == ContactLawKind::kElastoplasticFoundation; }

  /// The largest gap (m, -delta) at which CalcPressure can be positive for a node with
  /// multiplier `lambda`: the law's argument must exceed -x_s/2, so the gap must be
  /// below (lambda + x_s/2) / k_pen, or x_s / (2 k) for the foundations (a
  /// permanent set s only shortens that, to x_s / (2 k) - s). Inline: the contact
  /// culling asks it at every node visit.
  double CalcPressureReach(double lambda) const {
    if (kind == ContactLawKind::kAugmentedLagrangian) return (lambda + 0.5 * onset_pressure) / penalty;
    return 0.5 * onset_pressure / foundation_stiffness;
  }

  /// Throws InputError naming `source` if a parameter of the chosen law is invalid.
  void Validate(const std::string& source) const;
};

}  // namespace kneesim
