// The FE reference at one patello-femoral pose (include/kneesim/fe/patellofemoral_pose_check.h).

#include "kneesim/fe/patellofemoral_pose_check.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include "kneesim/common/error.h"
#include "kneesim/common/units.h"
#include "kneesim/fe/calculix_dat_reader.h"
#include "kneesim/fe/calculix_runner.h"
#include "kneesim/mechanics/mesh_contact.h"
#include "kneesim/mechanics/pair_wrench.h"
#include "kneesim/model/knee_model.h"

namespace kneesim::fe {
namespace {

std::string Str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

Matrix3 ReadRotation(const ResultsTable& table, std::size_t row, const std::string& prefix) {
  Matrix3 R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      R(i, j) = table.rows.at(row)[table.FindColumn(prefix + std::to_string(i + 1) + std::to_string(j + 1))];
  return R;
}

}  // namespace

PatellofemoralPoseInput MakePatellofemoralPoseInput(const ImplantDescription& implant,
                                                     const KneeParameters& parameters, const ResultsTable& table,
                                                     std::size_t row) {
  const char* src = "MakePatellofemoralPoseInput";
  auto at = [&](const std::string& column) { return table.rows.at(row)[table.FindColumn(column)]; };
  const double mm = units::kMillimetre;
  if (parameters.patella.kind != PatellaKind::kResurfaced)
    throw InputError(src, "patella.kind",
                     "the FE deck models the implant's own button only (patella.kind = resurfaced)");
  if (parameters.contact.law.kind == ContactLawKind::kAugmentedLagrangian)
    throw InputError(src, "contact.law",
                     "is augmented-lagrangian (rigid polyethylene); the FE reference checks the compliant laws");
  if (implant.patellar_button.body_G.vertices.empty())
    throw InputError(implant.source, "patellar_button", "has no body mesh: no back face for the FE block");
  const KneeModel model(implant, parameters);

  // The poses of the row: the femur rotates about C; the patella in F.
  RigidTransform X_GF = RigidTransform::Identity();
  X_GF.linear() = ReadRotation(table, row, "R_GF_");
  X_GF.translation() = model.p_GC();
  RigidTransform X_FP = RigidTransform::Identity();
  X_FP.linear() = ReadRotation(table, row, "R_FP_");
  X_FP.translation() = Vector3(at("p_FP_x_mm"), at("p_FP_y_mm"), at("p_FP_z_mm")) * mm;
  const RigidTransform X_GP = X_GF * X_FP;

  // kneesim's contact there, by its own pair (the button's nodes on the femur).
  const MeshContactPair& pair = model.patellofemoral_contact();
  MeshContactState state = pair.MakeState();
  PairWrench wrench;
  const auto [X_GA, X_GB] = model.CalcPatellofemoralPoses(X_GF, X_GP);
  pair.Evaluate(X_GA, X_GB, &state, &wrench, /*with_stiffness=*/false);
  const ContactRegionSummary sum = pair.Summarise(X_GA, state).at(0);
  if (!(sum.area > 0))
    throw InputError(table.source, "sample row " + std::to_string(row), "the button carries no contact at this pose");

  // Q: the button's axis from the patella's centre (in P: minus the height offset)
  // through the contact surface's centroid; origin where the axis meets the back.
  const TriangleMesh& button_P = model.button_surface_P();
  const Vector3 centre_P(0, 0, -parameters.patella.height_offset);
  Vector3 centroid = Vector3::Zero();
  for (const auto& v : button_P.vertices) centroid += v;
  centroid /= static_cast<double>(button_P.vertices.size());
  const Vector3 z = (centroid - centre_P).normalized();
  const Vector3 x = (Vector3::UnitX() - Vector3::UnitX().dot(z) * z).normalized();
  Matrix3 R_PQ;
  R_PQ.col(0) = x;
  R_PQ.col(1) = z.cross(x);
  R_PQ.col(2) = z;
  // The body mesh in P: moved as the contact surface is (button_P = surface_G + shift).
  const Vector3 shift_GP = button_P.vertices[0] - implant.patellar_button.contact_surface_G.vertices[0];
  double back = 1e30;
  for (const auto& v : implant.patellar_button.body_G.vertices) back = std::min(back, z.dot(v + shift_GP - centre_P));
  PatellofemoralPoseInput in;
  in.X_PQ.linear() = R_PQ;
  in.X_PQ.translation() = centre_P + back * z;
  const RigidTransform X_QP = in.X_PQ.inverse();
  in.button_surface_Q = button_P;
  for (auto& v : in.button_surface_Q.vertices) v = X_QP * v;
  in.button_base_z_m = 0;
  const RigidTransform X_QF = X_QP * X_GP.inverse() * X_GF;
  in.femur_surface_Q = model.patellofemoral_contact().master().mesh();
  for (auto& v : in.femur_surface_Q.vertices) v = X_QF * v;

  const Matrix3 R_QG = (X_GP.linear() * R_PQ).transpose();
  in.ks_force_on_button_Q_N = R_QG * sum.f_on_B_W;
  in.ks_cop_Q_m = X_QP * (X_GP.inverse() * sum.p_WCoP);
  in.ks_area_m2 = sum.area;
  // The pressed nodes in Q (the button's nodes, in P: B's frame).
  in.ks_pressed_min_Q_m = Eigen::Vector2d::Constant(1e30);
  in.ks_pressed_max_Q_m = Eigen::Vector2d::Constant(-1e30);
  std::array<Eigen::Vector3d, 2> moment{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const Matrix3 R_QW = (X_GP.linear() * R_PQ).transpose();
  for (std::int32_t i : state.results.pressed_nodes) {
    const Vector3 q = X_QP * pair.node_positions_B()[static_cast<std::size_t>(i)];
    in.ks_pressed_min_Q_m = in.ks_pressed_min_Q_m.cwiseMin(q.head<2>());
    in.ks_pressed_max_Q_m = in.ks_pressed_max_Q_m.cwiseMax(q.head<2>());
    const std::size_t n = static_cast<std::size_t>(i);
    const double f = state.results.pressure[n] * pair.node_areas()[n];
    const int side = q.x() < 0 ? 0 : 1;
    in.ks_side_force_N[side] += f;
    in.ks_side_force_Q_N[side] += R_QW * state.results.force_B_W[static_cast<std::size_t>(i)];
    in.ks_side_area_m2[side] += pair.node_areas()[static_cast<std::size_t>(i)];
    in.ks_side_peak_pressure_Pa[side] =
        std::max(in.ks_side_peak_pressure_Pa[side], state.results.pressure[static_cast<std::size_t>(i)]);
    moment[side] += f * q;
  }
  for (int s = 0; s < 2; ++s)
    if (in.ks_side_force_N[s] > 0) in.ks_side_cop_Q_m[s] = moment[s] / in.ks_side_force_N[s];
  in.ks_peak_pressure_Pa = sum.peak_pressure;
  in.ks_layer_thickness_m = model.button_thickness();
  in.ks_foundation_stiffness_Pa_per_m = pair.normal_law().foundation_stiffness;
  in.force_z_N = -in.ks_force_on_button_Q_N.z();
  if (!(in.force_z_N > 0))
    throw InputError(src, "force", "kneesim's contact force does not press the button along its axis (" +
                                       Str(in.force_z_N) + " N)");
  in.row_force_N = at("pf_force_N");
  in.row_area_m2 = at("pf_area_mm2") * mm * mm;
  in.row_peak_pressure_Pa = at("pf_peak_pressure_MPa") * units::kMegapascal;
  return in;
}

CalculixDeck BuildPatellofemoralDeck(const PatellofemoralPoseInput& in, const KneePoseOptions& o,
                                     PatellofemoralLayout* layout) {
  const char* src = "BuildPatellofemoralDeck";
  if (!(o.element_size_m > 0))
    throw InputError(src, "element_size_m", "must be positive, got " + Str(o.element_size_m));
  if (!(o.margin_m > 0)) throw InputError(src, "margin_m", "must be positive, got " + Str(o.margin_m));
  if (!(o.penalty_Pa_per_m > 0)) throw InputError(src, "penalty_Pa_per_m", "must be positive");
  if (o.yield_stress_Pa < 0 || !(o.hardening_modulus_Pa >= 0) || o.plastic_increments < 1)
    throw InputError(src, "yield_stress_Pa", "the plastic law needs yield >= 0, H >= 0 and at least one increment");
  if (!(in.force_z_N > 0)) throw InputError(src, "force_z_N", "must be a compression (> 0), got " + Str(in.force_z_N));
  const HeightField dome_Q(in.button_surface_Q, /*highest=*/true);
  CalculixDeck deck;
  deck.title = "kneesim FE reference: patello-femoral contact at one solved pose, h = " +
               Str(o.element_size_m / units::kMillimetre) + " mm";
  PatellofemoralLayout lay;
  std::vector<std::size_t> base, cap_nodes;
  const double total = in.ks_side_force_N[0] + in.ks_side_force_N[1];
  const char* tags[2] = {"MED", "LAT"};
  for (int side = 0; side < 2; ++side) {
    // A side carrying under 2 % of the force is left out (its block would be all
    // margin); kneesim's split is then printed against nothing.
    if (!(in.ks_side_force_N[side] > 0.02 * total)) continue;
    // The block's frame L: z along the dome's normal at the side's centre of
    // pressure (the gradient of the dome's height in Q, 0.5 mm central
    // differences), x the button's x made normal to it. On the dome's slope the
    // layer under a contact is the column along that normal, not along the axis.
    const Eigen::Vector3d c = in.ks_side_cop_Q_m[side];
    const double d = 0.5e-3;
    const std::string name = side == 0 ? "patellofemoral x < 0" : "patellofemoral x >= 0";
    auto z_at = [&](double x, double y) {
      const std::optional<double> z = dome_Q.SmoothAt(x, y, o.smoothing_m);
      if (!z) throw InputError(src, name, "the centre of pressure is within 0.5 mm of the dome's rim");
      return *z;
    };
    const double zx = (z_at(c.x() + d, c.y()) - z_at(c.x() - d, c.y())) / (2 * d);
    const double zy = (z_at(c.x(), c.y() + d) - z_at(c.x(), c.y() - d)) / (2 * d);
    const Eigen::Vector3d n = Eigen::Vector3d(-zx, -zy, 1).normalized();
    const Eigen::Vector3d c_surface(c.x(), c.y(), z_at(c.x(), c.y()));
    Eigen::Matrix3d R_QL;
    R_QL.col(0) = (Eigen::Vector3d::UnitX() - n.x() * n).normalized();
    R_QL.col(1) = n.cross(R_QL.col(0));
    R_QL.col(2) = n;
    Eigen::Isometry3d X_QL = Eigen::Isometry3d::Identity();
    X_QL.linear() = R_QL;
    X_QL.translation() = c_surface;
    const Eigen::Isometry3d X_LQ = X_QL.inverse();
    TriangleMesh button_L = in.button_surface_Q, femur_L = in.femur_surface_Q;
    for (auto& v : button_L.vertices) v = X_LQ * v;
    for (auto& v : femur_L.vertices) v = X_LQ * v;
    const HeightField button(button_L, /*highest=*/true);
    const HeightField femur(femur_L, /*highest=*/false);
    // The back plane z_Q = base in L: R_QL.row(2) . p_L + c_surface.z = base.
    const Eigen::Vector3d r = R_QL.row(2).transpose();
    ContactBlockSpec spec;
    spec.name = name;
    spec.centre = Eigen::Vector2d::Zero();
    spec.area_m2 = in.ks_side_area_m2[side];
    spec.base_z_m = (in.button_base_z_m - c_surface.z()) / r.z();
    spec.base_slope = Eigen::Vector2d(-r.x() / r.z(), -r.y() / r.z());
    // The button's midline x_Q = 0 on the dome's surface, seen in L: a point
    // (x_L, y_L, z_s) is at x_Q = c.x + R_QL(0, 0) x_L + R_QL(0, 2) z_s (y_L is normal
    // to x_Q), and z_s falls away from the centre, so the crossing depends on y_L.
    // The block's side stays short of the crossing nearest the centre over
    // |y_L| <= 12 mm (fixed-point iterations on z_s), so that its contact surface
    // stays on its side of the button, as the insert's blocks stay on theirs.
    double midline = -c_surface.x() / R_QL(0, 0);
    {
      double nearest = midline;
      bool first = true;
      for (double yl = -12e-3; yl <= 12.001e-3; yl += 1e-3) {
        double xl = -c_surface.x() / R_QL(0, 0);
        for (int it = 0; it < 20; ++it) {
          const std::optional<double> zs = button.SmoothAt(xl, yl, o.smoothing_m);
          if (!zs) break;
          xl = -(c_surface.x() + R_QL(0, 2) * *zs) / R_QL(0, 0);
        }
        if (first || std::abs(xl) < std::abs(nearest)) nearest = xl;
        first = false;
      }
      midline = nearest;
    }
    spec.side = side == 0 ? -1 : 1;
    spec.midline_x_m = midline;
    spec.X_deck_block = X_QL;
    // The dome thins to nothing at its rim: the block stops where it is under
    // 0.5 mm thick (along L's z), fitted side by side towards the rim.
    spec.min_thickness_m = 0.5e-3;
    spec.fit_farthest_side_first = true;
    spec.block_set = std::string("BUTTON") + tags[side];
    spec.cap_set = std::string("FEMURPF") + tags[side];
    spec.slave = std::string("BUT") + tags[side];
    spec.master = std::string("FEMPF") + tags[side];
    spec.pair = std::string("CPF") + tags[side];
    ContactBlockOptions bo = o.block();
    const ContactBlockLayout b = AppendContactBlock(&deck, button, femur, spec, bo, src);
    lay.modelled[side] = true;
    lay.blocks[side] = b;
    lay.normal_tilt_rad[side] = std::acos(std::clamp(n.z(), -1.0, 1.0));
    base.insert(base.end(), b.base_nodes.begin(), b.base_nodes.end());
    cap_nodes.insert(cap_nodes.end(), b.cap_nodes.begin(), b.cap_nodes.end());
  }
  if (cap_nodes.empty()) throw InputError(src, "sides", "neither side of the button carries force");
  RigidCapLoad load;
  load.youngs_modulus_Pa = o.youngs_modulus_Pa;
  load.poisson_ratio = o.poisson_ratio;
  load.yield_stress_Pa = o.yield_stress_Pa;
  load.hardening_modulus_Pa = o.hardening_modulus_Pa;
  load.plastic_increments = o.plastic_increments;
  load.force_z_N = in.force_z_N;
  FinishRigidCapDeck(&deck, base, cap_nodes, load);
  if (layout) *layout = lay;
  return deck;
}

PatellofemoralPoseFeResult RunPatellofemoralPoseCheck(const PatellofemoralPoseInput& input,
                                                      const KneePoseOptions& options,
                                                      const std::filesystem::path& work_dir) {
  PatellofemoralPoseFeResult r;
  PatellofemoralLayout lay;
  const CalculixDeck deck = BuildPatellofemoralDeck(input, options, &lay);
  r.elements = deck.ElementCount();
  r.nodes = deck.nodes.size();
  const FinishedCalculixRun finished = RunCalculixToEnd(deck, work_dir, "patellofemoral.inp", "patello-femoral pose");
  r.deck = finished.deck;
  r.wall_time_s = finished.run.wall_time_s;
  const DatTimeBlock& last = finished.dat.times.back();
  const DatSetTotal* reaction = last.FindReaction("BASE");
  if (!reaction || last.displacements.size() != 1)
    throw InputError(finished.run.dat.string(), "time " + Str(last.time), "no BASE reaction or FEMURREF displacement");
  r.base_reaction_z_N = reaction->force_N.z();
  r.femur_descent_m = -last.displacements[0].u_m.z();
  const char* slaves[2] = {"BUTMED", "BUTLAT"};
  for (int side = 0; side < 2; ++side) {
    if (!lay.modelled[side]) continue;
    r.modelled[side] = true;
    r.block_elements += lay.blocks[side].element_count;
    r.thickness_m[side] = lay.blocks[side].thickness_m;
    r.normal_tilt_rad[side] = lay.normal_tilt_rad[side];
    r.sides[side] = ReadContactPair(last, deck, lay.blocks[side], slaves[side]);
    r.force_z_N += -r.sides[side].force_N.z();
    r.area_m2 += r.sides[side].area_m2;
    r.peak_pressure_Pa = std::max(r.peak_pressure_Pa, r.sides[side].peak_pressure_Pa);
  }
  return r;
}

}  // namespace kneesim::fe
