#pragma once
// The finite-element reference at one solved patello-femoral pose
// (docs/fe-reference.md, "The patello-femoral pose"): the patellar button against the
// femoral component at a kneesim run's sample, CalculiX against kneesim.
//
// Frame Q, the button's: origin on the button's axis in its back (the cemented flat
// face), z along the axis out of the dome towards the femur, x the patella's x
// (lateral) made normal to z, y = z x x (proximal on the built-in implants). The
// axis runs from the patella's centre through the contact surface's centroid, as
// kneesim's button thickness is measured (polyethylene_thickness.h). SI units.
//
// FE model (the tibio-femoral deck's pieces, contact_block_mesh.h):
// - Button: C3D20R bricks over a rectangle around kneesim's centre of pressure, from
//   the back (z = 0, fixed: the button is cemented to the patella) up to the dome,
//   mapped node by node onto the dome's height, so every column of the block is the
//   dome's own thickness there: under a rim contact that is a few millimetres, not
//   the apex's 8.5 mm that kneesim's law takes for the whole button. The block ends
//   where the dome does (its rim).
// - Femur: rigid cap on the femoral component's articular surface at the solved pose
//   of the femur relative to the patella, held in x and y (and in orientation) and
//   free along z, carrying the axial component of kneesim's contact force.
// - One frictionless penalty pair; linear elastic or elastoplastic polyethylene.

#include <array>
#include <filesystem>

#include <Eigen/Core>

#include "kneesim/fe/contact_block_mesh.h"
#include "kneesim/fe/knee_pose_check.h"
#include "kneesim/implant/implant_description.h"
#include "kneesim/math/frames.h"
#include "kneesim/model/knee_parameters.h"
#include "kneesim/output/results_csv_reader.h"

namespace kneesim::fe {

/// The FE model's geometry and load, and kneesim's contact at that pose (Q, SI).
struct PatellofemoralPoseInput {
  TriangleMesh button_surface_Q;  ///< the dome (outward normals along +z)
  double button_base_z_m = 0;     ///< the back plane (0 by Q's construction)
  TriangleMesh femur_surface_Q;   ///< the femoral component's articular surface at the solved pose
  double force_z_N = 0;           ///< axial compression on the femur, -(kneesim's force on the button) . z
  RigidTransform X_PQ = RigidTransform::Identity();  ///< Q in the patella's frame P
  /// kneesim's contact, re-evaluated by its own contact pair at the row's poses.
  Eigen::Vector3d ks_force_on_button_Q_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d ks_cop_Q_m = Eigen::Vector3d::Zero();
  double ks_area_m2 = 0;
  double ks_peak_pressure_Pa = 0;
  /// The bounding box (x, y) of kneesim's pressed nodes in Q, m, and per side of the
  /// button (0: x < 0, medial on a right knee; 1: x >= 0; the two sides of the
  /// trochlear groove, or of the notch in deep flexion) the force on the button (the
  /// sum of the nodes' forces, Q), the sum of p a, the centre of pressure and the area.
  Eigen::Vector2d ks_pressed_min_Q_m = Eigen::Vector2d::Zero(), ks_pressed_max_Q_m = Eigen::Vector2d::Zero();
  std::array<Eigen::Vector3d, 2> ks_side_force_Q_N{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 2> ks_side_force_N{0, 0};
  std::array<Eigen::Vector3d, 2> ks_side_cop_Q_m{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 2> ks_side_area_m2{0, 0};
  std::array<double, 2> ks_side_peak_pressure_Pa{0, 0};
  double ks_layer_thickness_m = 0;  ///< the button thickness kneesim's foundation takes
  double ks_foundation_stiffness_Pa_per_m = 0;
  /// The row's own pf_force_N, pf_area_mm2, pf_peak_pressure_MPa (SI), to check the
  /// re-evaluation: equal under the elastic law (no history), not under a law with
  /// history (the elastoplastic set, friction's anchors).
  double row_force_N = 0, row_area_m2 = 0, row_peak_pressure_Pa = 0;
};

/// The input at row `row` of a run's results.csv (`table`) on `implant` with the
/// run's `parameters`: the femur's pose from R_GF_* and the patella's from R_FP_*,
/// p_FP_*_mm; kneesim's contact evaluated by the model's own patello-femoral pair
/// (KneeModel) at those poses, with no history. Throws InputError naming the key
/// when the patella is not the implant's resurfaced button (patella.kind), the law is
/// the rigid one, the button has no body mesh, or kneesim has no contact there.
PatellofemoralPoseInput MakePatellofemoralPoseInput(const ImplantDescription& implant,
                                                     const KneeParameters& parameters, const ResultsTable& table,
                                                     std::size_t row);

/// FE result of the pose (Q).
struct PatellofemoralPoseFeResult {
  /// Per side of the button (as the input's), when kneesim loads it: force on the
  /// button, centre, area, peak, cap margin.
  std::array<ContactPairFe, 2> sides;
  std::array<bool, 2> modelled{false, false};
  std::array<double, 2> thickness_m{0, 0};     ///< the dome's thickness at the side's centre, along its normal
  std::array<double, 2> normal_tilt_rad{0, 0};  ///< the side's block axis (the dome's normal) from the button's axis
  double area_m2 = 0, peak_pressure_Pa = 0;     ///< both sides
  double force_z_N = 0;           ///< -(force on the button) . z
  double base_reaction_z_N = 0;   ///< reaction of the fixed back (equilibrium)
  double femur_descent_m = 0;     ///< the cap's approach along -z from kneesim's pose
  std::size_t block_elements = 0, elements = 0, nodes = 0;
  double wall_time_s = 0;
  std::filesystem::path deck;
};

/// Where BuildPatellofemoralDeck put each side's block (deck indices).
struct PatellofemoralLayout {
  std::array<bool, 2> modelled{false, false};
  std::array<ContactBlockLayout, 2> blocks{};
  std::array<double, 2> normal_tilt_rad{0, 0};
};

/// The deck: per loaded side (kneesim's force there above 2 % of the total) a block
/// built in a frame along the dome's normal at kneesim's centre of pressure of that
/// side, its columns running along that normal down to the back plane, moved into Q
/// (element sets BUTTONMED / BUTTONLAT of material PE, FEMURPFMED / FEMURPFLAT of the
/// rigid caps; surfaces BUTMED / BUTLAT, the slaves, FEMPFMED / FEMPFLAT, the
/// masters; pairs CPFMED / CPFLAT; node sets BASE, FEMUR, FEMURREF as in the
/// tibio-femoral deck, FEMURREF loaded along Q's z). `options`: the mesh, smoothing,
/// penalty and polyethylene of the tibio-femoral check. Throws InputError as
/// BuildKneePoseDeck does.
CalculixDeck BuildPatellofemoralDeck(const PatellofemoralPoseInput& input, const KneePoseOptions& options,
                                     PatellofemoralLayout* layout);

/// Writes `work_dir`/patellofemoral.inp, runs ccx on one thread and reads the result.
PatellofemoralPoseFeResult RunPatellofemoralPoseCheck(const PatellofemoralPoseInput& input,
                                                      const KneePoseOptions& options,
                                                      const std::filesystem::path& work_dir);

}  // namespace kneesim::fe
