#pragma once
// Every parameter of the knee model, in SI units. The configuration file and the
// command line name them with units (see kneesim/config/configuration.h and
// docs/configuration.md); this struct holds the converted values.

#include "kneesim/implant/component_placement.h"
#include "kneesim/implant/native_patella.h"
#include "kneesim/mechanics/contact_law.h"
#include "kneesim/mechanics/friction_law.h"

namespace kneesim {

/// Patellar tendon: spring lines from the tibial tuberosity (insert body) to the
/// distal pole of the patella, tension only.
struct PatellarTendonParameters {
  double stiffness = 500e3;  ///< total of all lines, N/m (Sauer et al. swept 300-1000 N/mm)
  int lines = 2;             ///< lines of action, spread medial to lateral
  /// The split may ask the tendon for nothing (full extension, first sample); a
  /// patella with no tendon force is indeterminate, so the tendon always carries at
  /// least this tension (N). The excess goes into the residual force F^r_z and is
  /// reported, as the clamp of a pushing tendon is.
  double minimum_tension = 50.0;
};

/// Quadriceps tendon: force-controlled lines from the proximal pole of the patella
/// toward femur-fixed origins; the total is the unknown that makes the patellar
/// tendon carry the split's target.
struct QuadricepsParameters {
  int lines = 2;  ///< lines of action, spread medial to lateral, equal shares
  /// Whether the lines wrap over the trochlea (a cylinder about the flexion axis
  /// through C, resting on the surface under each line; see KneeModel) instead of
  /// running straight to their origins, which from about 70 deg of flexion passes
  /// through the femur.
  bool wrap_over_trochlea = true;
  double wrap_clearance = 0.0;  ///< m, added to the wrap radius (e.g. the tendon's half-thickness)
};

/// Medial and lateral collateral ligaments: springs from the femoral epicondyles to
/// the tibial attachments (insert body), tension only.
struct CollateralParameters {
  double mcl_stiffness = 60e3;  ///< N/m (Wilson et al.; Sauer et al. used 60 N/mm)
  double lcl_stiffness = 60e3;  ///< N/m
  /// Share of the first sample's collateral load carried medially (ratio of
  /// ultimate tensile strengths, Sauer et al. 2021): defines the pretensions.
  double medial_share = 0.55;
};

/// The residual-force split of docs/model.md section 4.
struct LoadSplitParameters {
  double ground_reaction = 490.5;  ///< F^G, N, +z on the insert (100 kg / two legs)
  /// 0: the published one-sample lag. n > 0: re-solve a sample up to n times with the
  /// split recomputed from its own kinematics until |F_contact - F^B| < tolerance.
  int iterations = 0;
  double mismatch_tolerance = 1.0;  ///< N, for iterations > 0
};

/// The knee's default normal law: the elastoplastic foundation of the polyethylene
/// below (yield 25 MPa, as the published model's bilinear polyethylene; each node
/// keeps its permanent set). "elastic-foundation" is the linear layer, "bilinear" the
/// nonlinear elastic one (no history), and "augmented-lagrangian" the rigid
/// polyethylene, about 35 times slower on kneesim's implant. Its penalty, 1000
/// N/mm^3, is stiffer than the compliant polyethylene's 300-350 N/mm^3, as a rigid
/// insert's must be: with 100 N/mm^3 the multipliers carried most of the load, the
/// knee bend needed up to 20 Uzawa updates per sample and stopped at 85 deg.
inline NormalContactLaw MakeDefaultKneeContactLaw() {
  NormalContactLaw law;
  law.kind = ContactLawKind::kElastoplasticFoundation;
  law.penalty = 1e12;  // Pa/m
  return law;
}

/// Contact of the femoral component with the insert and the patellar button.
struct ContactParameters {
  NormalContactLaw law = MakeDefaultKneeContactLaw();  ///< default: elastoplastic foundation
  FrictionLaw friction;  ///< Coulomb, mu = 0.05
  /// Polyethylene of the compliant laws: k = E(1-nu)/((1+nu)(1-2nu)h).
  double youngs_modulus = 600e6;  ///< E, Pa (UHMWPE, 0.5-1 GPa)
  double poisson_ratio = 0.46;    ///< nu
  /// h of the insert and of the button, m; 0 (the default): measured from the part's
  /// body mesh (kneesim/implant/polyethylene_thickness.h).
  double insert_thickness = 0.0;
  double button_thickness = 0.0;
  int max_multiplier_updates = 20;  ///< augmented-Lagrangian (Uzawa) updates per sample
};

/// Which patella the knee has (docs/patella.md).
enum class PatellaKind {
  kResurfaced,        ///< the implant's own button and landmarks (the default)
  kNative,            ///< the parametric native patella, its cartilage on the femoral component
  kNativeResurfaced,  ///< the native patella resurfaced with the implant's button
};

/// The native patella's articular cartilage on the metal femoral component: one
/// elastic layer, k = E(1-nu)/((1+nu)(1-2nu)h) (Blankevoort et al. 1991). Defaults:
/// E = 5 MPa, nu = 0.46, the linear-elastic cartilage of knee finite-element models
/// (Li et al. 1999, J Biomech Eng 121:657; Pena et al. 2006, J Biomech 39:1686);
/// h = 4.1 mm, the mean patellar cartilage thickness on MRI of 43 young adults (SD
/// 1.3 mm; Bone Joint J Orthop Proc 95-B supp 14, 2013). k = 5.6 N/mm^3.
struct CartilageParameters {
  double youngs_modulus = 5e6;  ///< E, Pa
  double poisson_ratio = 0.46;  ///< nu
  double thickness = 4.1 * 1e-3;  ///< h, m (as the key 4.1 mm converts: prints back as 4.1)
};

/// Placement of the patella relative to the implant's reference position, and which
/// patella it is.
struct PatellaParameters {
  /// Proximo-distal offset of the patella's initial position, m (positive = alta,
  /// negative = baja); the patellar tendon's reference length moves with it.
  double height_offset = 0.0;
  PatellaKind kind = PatellaKind::kResurfaced;
  NativePatellaParameters native;  ///< kNative and kNativeResurfaced: the native shape
  CartilageParameters cartilage;   ///< kNative: the contact layer
  /// kNativeResurfaced: the button's axis from the cut's area centroid, m (+ lateral, + proximal).
  double button_ml_offset = 0.0;
  double button_pd_offset = 0.0;
};

/// Newton and continuation settings of the quasi-static solve.
struct SolverParameters {
  /// N, on every force equation: 5e-5 of the ~1 kN joint loads, far below the
  /// model's own errors (the split's lag is tens of N).
  double force_tolerance = 0.05;
  /// N m, on every moment equation: 0.5 N mm, 1e-4 of the measured tibial moment
  /// ranges (Kutzner et al. 2010: -29 to +31 N m at 981 N BW).
  double moment_tolerance = 5e-4;
  /// Newton (KINSOL) iterations per solve before pseudo-transient continuation takes
  /// over from the same start (solves that converge need 2-9 on kneesim's implant).
  int max_iterations = 20;
  /// Pseudo-transient continuation: most iterations per solve.
  int continuation_iterations = 300;
  /// Initial overlap at the first sample (m): Newton needs contact stiffness.
  double initial_seating = 2e-5;
};

/// The dynamic mode (docs/model.md section 6): the same model integrated in time with the
/// implant components' inertia (DynamicCycleSolver) instead of solved for equilibrium
/// at every sample. The masses are of the implant parts the model moves: the measured
/// tibial loads already contain the dynamics of the limb segments.
struct DynamicsParameters {
  /// The key dynamics.mode: false "quasi-static" (the default), true "dynamic".
  bool is_dynamic_mode = false;
  /// Femoral component about C, isotropic, kg m^2 (about 0.4 kg at 2-3 cm from C).
  double femoral_component_inertia = 4e-4;
  double insert_mass = 0.2;  ///< insert and tibial tray, kg
  double patella_mass = 0.04;  ///< resurfaced patella with its button, kg
  /// Patella about its origin, isotropic, kg m^2 (a 40 g body of about 2 cm radius).
  double patella_inertia = 6e-6;
  /// Damping ratio of every mode of the linearised model (KneeDynamics), dimensionless.
  double damping_ratio = 0.2;
  /// IDA's relative error tolerance per step.
  double relative_tolerance = 1e-4;
};

struct KneeParameters {
  PatellarTendonParameters patellar_tendon;
  QuadricepsParameters quadriceps;
  CollateralParameters collaterals;
  LoadSplitParameters split;
  ContactParameters contact;
  PatellaParameters patella;
  /// Surgical placement of the components and the soft tissues' attachment offsets
  /// (keys placement.* and attachments.*), applied to the implant before a run.
  ComponentPlacement placement;
  SolverParameters solver;
  DynamicsParameters dynamics;
};

}  // namespace kneesim
