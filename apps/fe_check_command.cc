// kneesim fe-check --hertz [--element-size-mm X] [--force-N F] [--keep DIR]: the
// finite-element reference's Hertz check (docs/fe-reference.md). Builds the CalculiX
// deck of a rigid sphere on an elastic block (include/kneesim/fe/hertz_check.h),
// runs ccx on one core and prints FE against the closed form (Johnson 1985, ch. 4).
// kneesim fe-check --sample N RESULTS_DIR [--element-size-mm X] [--keep DIR]: the
// tibio-femoral contact of sample N of a finished run at its solved pose
// (include/kneesim/fe/knee_pose_check.h), FE against kneesim per compartment.
// kneesim fe-check --patellofemoral --sample N RESULTS_DIR [...]: the patello-femoral
// contact of sample N, the button against the femoral component
// (include/kneesim/fe/patellofemoral_pose_check.h), FE against kneesim.
// Exit 7 when ccx is missing.

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include <unistd.h>

#include "commands.h"
#include "knee_pose_sample.h"
#include "kneesim/fe/knee_pose_check.h"
#include "kneesim/fe/patellofemoral_pose_check.h"
#include "kneesim/model/knee_parameters.h"
#include "option_checks.h"
#include "resources.h"
#include "kneesim/common/error.h"
#include "kneesim/common/units.h"
#include "kneesim/fe/calculix_runner.h"
#include "kneesim/fe/hertz_check.h"

namespace kneesim::app {
namespace {

// Where ccx runs: the --keep folder, or a temporary one removed when done.
struct WorkFolder {
  WorkFolder(const std::string& keep, const std::string& prefix)
      : path(keep.empty() ? std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()))
                          : std::filesystem::path(keep)),
        temporary(keep.empty()) {}
  ~WorkFolder() {
    std::error_code ec;
    if (temporary) std::filesystem::remove_all(path, ec);
  }
  WorkFolder(const WorkFolder&) = delete;
  WorkFolder& operator=(const WorkFolder&) = delete;
  std::filesystem::path path;
  bool temporary;
};


struct FeCheckOptions {
  bool hertz = false;
  double element_size_mm = 0;  // when not given: the check's default (Hertz 0.4 mm, knee 1.5 mm)
  int sample = -1;             // --sample N: the knee pose check
  double smoothing_mm = 0.4;   // the knee check's surface smoothing stencil
  double penalty_N_per_mm3 = 1e4;  // the knee check's contact penalty (KneePoseOptions)
  std::string results_dir;
  double force_N = 500;
  double sphere_radius_mm = 20;
  bool patellofemoral = false;  // --sample: the button against the femur instead of the tibio-femoral contact
  bool elastoplastic = false;  // the knee check's FE polyethylene yields (the run's yield and hardening)
  std::string keep;  // empty: a temporary folder, removed afterwards
};

void PrintRow(const char* name, double fe, double closed, const char* unit) {
  const double rel = (fe - closed) / closed;
  std::cout << "  " << std::left << std::setw(20) << name << std::right << std::setw(12) << fe << std::setw(14)
            << closed << std::setw(10) << std::showpos << std::fixed << std::setprecision(2) << 100 * rel << " %"
            << std::noshowpos << std::defaultfloat << std::setprecision(6) << "  " << unit << "\n";
}

void CheckElementSize(const FeCheckOptions& o) {
  if (!(o.element_size_mm > 0) || !std::isfinite(o.element_size_mm)) {
    std::ostringstream s;
    s << "must be a positive size in mm, got " << o.element_size_mm;
    throw InputError("--element-size-mm", "", s.str());
  }
}

void RequireCcx() {
  if (!fe::FindCcx()) {
    std::cerr << "kneesim fe-check: CalculiX (ccx) not found on PATH; install it with "
                 "apt-get install calculix-ccx\n";
    throw CommandExit{kExitMissingTool};
  }
}

void RunHertz(const FeCheckOptions& o) {
  CheckElementSize(o);
  RequireCcx();
  fe::HertzCheckOptions h;
  h.element_size_m = o.element_size_mm * units::kMillimetre;
  h.force_N = o.force_N;
  h.sphere_radius_m = o.sphere_radius_mm * units::kMillimetre;
  const WorkFolder work_folder(o.keep, "kneesim-fe-hertz-");
  const std::filesystem::path& dir = work_folder.path;
  const fe::HertzSolution cf =
      fe::CalcHertzRigidSphere(h.force_N, h.sphere_radius_m, h.youngs_modulus_Pa, h.poisson_ratio);
  std::cout << std::setprecision(6) << "kneesim fe-check --hertz: rigid sphere R = " << o.sphere_radius_mm
            << " mm on E = " << h.youngs_modulus_Pa / units::kMegapascal << " MPa, nu = " << h.poisson_ratio
            << ", F = " << h.force_N << " N (a = " << cf.contact_radius_m / units::kMillimetre
            << " mm)\n  element size " << o.element_size_mm << " mm over the contact; running ccx in "
            << dir.string() << " ...\n" << std::flush;
  const fe::HertzCheckResult r = fe::RunHertzCheck(h, dir);
  const double mm = units::kMillimetre;
  std::cout << "  mesh: " << r.elements << " C3D20R elements, " << r.nodes << " nodes (quarter model)\n"
            << "  " << std::left << std::setw(20) << "quantity" << std::right << std::setw(12) << "FE"
            << std::setw(14) << "closed form" << std::setw(12) << "FE error" << "\n";
  PrintRow("force", r.fe_force_N, h.force_N, "N");
  PrintRow("contact area", r.fe_contact_area_m2 / (mm * mm), cf.contact_area_m2 / (mm * mm), "mm^2");
  PrintRow("contact radius", r.fe_contact_radius_m / mm, cf.contact_radius_m / mm, "mm");
  PrintRow("centre pressure", r.fe_centre_pressure_Pa / units::kMegapascal, cf.peak_pressure_Pa / units::kMegapascal,
           "MPa (p0)");
  PrintRow("peak pressure", r.fe_peak_pressure_Pa / units::kMegapascal, cf.peak_pressure_Pa / units::kMegapascal,
           "MPa (largest anywhere; p0)");
  PrintRow("approach", r.fe_approach_m / mm, cf.approach_m / mm, "mm (finite block: not a check)");
  PrintRow("base reaction", r.fe_base_reaction_N, h.force_N, "N (equilibrium)");
  std::cout << "  ccx wall time: " << std::setprecision(3) << r.wall_time_s << " s (one thread)\n";
  if (!work_folder.temporary) std::cout << "  deck and output kept in " << dir.string() << "\n";
}


void PrintKneeRow(const std::string& name, double fe, double ks, const char* unit, bool relative = true) {
  std::cout << "  " << std::left << std::setw(28) << name << std::right << std::fixed << std::setprecision(2)
            << std::setw(11) << fe << std::setw(11) << ks << std::setw(11) << std::showpos << (fe - ks);
  if (relative && ks != 0) std::cout << std::setw(10) << 100 * (fe - ks) / std::abs(ks) << " %";
  else std::cout << std::setw(12) << "";
  std::cout << std::noshowpos << std::defaultfloat << std::setprecision(6) << "  " << unit << "\n";
}

void RunKneeSample(const FeCheckOptions& o) {
  CheckElementSize(o);
  const KneePoseSample sample = LoadKneePoseSample(o.results_dir, o.sample);
  const KneeParameters& parameters = sample.parameters;
  const std::filesystem::path dir(o.results_dir);
  RequireCcx();
  const KneePoseSample& at = sample;
  const double mm = units::kMillimetre;
  const fe::KneePoseInput& in = sample.input;
  const char* names[2] = {"medial", "lateral"};
  const fe::KneePoseOptions fo =
      MakeKneePoseOptions(parameters, o.element_size_mm, o.smoothing_mm, o.penalty_N_per_mm3, o.elastoplastic);
  // A thickness set in the configuration instead of measured is kneesim's
  // foundation's h only, the FE layer always reaches the base.
  if (parameters.contact.insert_thickness > 0)
    std::cerr << "kneesim fe-check: note: the run's contact.insert_thickness_mm is set ("
              << parameters.contact.insert_thickness / mm
              << " mm); the FE layer reaches the insert's base regardless\n";

  const WorkFolder work_folder(o.keep, "kneesim-fe-knee-");
  const std::filesystem::path& work = work_folder.path;
  std::ostringstream material;
  if (o.elastoplastic)
    material << "elastoplastic (von Mises yield " << fo.yield_stress_Pa / units::kMegapascal
             << " MPa, hardening H = " << fo.hardening_modulus_Pa / units::kMegapascal << " MPa, "
             << fo.plastic_increments << " increments)";
  else
    material << "linear elastic";
  std::cout << std::setprecision(6) << "kneesim fe-check --sample " << o.sample << " " << dir.string() << ": "
            << sample.implant_name << ", flexion " << at.At("flexion_deg") << " deg, contact force z " << in.force_z_N
            << " N\n  kneesim: contact law " << ToString(parameters.contact.law.kind)
            << ", E = " << parameters.contact.youngs_modulus / units::kMegapascal
            << " MPa, nu = " << parameters.contact.poisson_ratio << " (configuration.toml)\n  FE: " << material.str()
            << ", E = " << fo.youngs_modulus_Pa / units::kMegapascal << " MPa, nu = " << fo.poisson_ratio
            << ", frictionless, base z = " << in.insert_base_z_m / mm << " mm\n  smoothing " << o.smoothing_mm
            << " mm, penalty " << o.penalty_N_per_mm3 << " N/mm^3, element size " << o.element_size_mm
            << " mm over the contact; running ccx in " << work.string() << " ...\n"
            << std::flush;
  const fe::KneePoseFeResult r = fe::RunKneePoseCheck(in, fo, work);
  std::cout << "  mesh: " << r.elements << " C3D20R elements (" << r.compartments[0].elements << " medial, "
            << r.compartments[1].elements << " lateral insert; the rest the rigid femur caps), " << r.nodes
            << " nodes\n  " << std::left << std::setw(28) << "quantity" << std::right << std::setw(11) << "FE"
            << std::setw(11) << "kneesim" << std::setw(11) << "FE - ks" << std::setw(12) << "rel." << "\n";
  PrintKneeRow("total contact force z", r.force_z_N, in.force_z_N, "N (the FE load)");
  PrintKneeRow("base reaction z", r.base_reaction_z_N, in.force_z_N, "N (equilibrium)");
  for (int c = 0; c < 2; ++c) {
    const fe::KneeCompartmentFe& f = r.compartments[c];
    const std::string n = names[c];
    if (!f.modelled) {
      std::cout << "  " << n << ": no force in kneesim, not modelled\n";
      continue;
    }
    PrintKneeRow(n + " force", f.force_N, at.At(n + "_force_N"), "N");
    PrintKneeRow(n + " centre of pressure x", f.centre_I.x() / mm, at.At(n + "_cop_x_mm"), "mm", false);
    PrintKneeRow(n + " centre of pressure y", f.centre_I.y() / mm, at.At(n + "_cop_y_mm"), "mm", false);
    PrintKneeRow(n + " contact area", f.area_m2 / (mm * mm), at.At(n + "_area_mm2"), "mm^2");
    PrintKneeRow(n + " peak pressure", f.peak_pressure_Pa / units::kMegapascal, at.At(n + "_peak_pressure_MPa"), "MPa");
    std::cout << "  " << n << " loaded faces to the femur cap's edge: " << f.cap_edge_margin_m / mm
              << " mm" << (f.cap_edge_margin_m < 0 ? " (NEGATIVE: the contact reaches the cap's edge)" : "") << "\n";
  }
  std::cout << "  femur descent from kneesim's pose (FE): " << r.femur_descent_m / mm << " mm\n"
            << "  ccx wall time: " << std::setprecision(3) << r.wall_time_s << " s (one thread)\n";
  if (!work_folder.temporary) std::cout << "  deck and output kept in " << work.string() << "\n";
}

void RunPatellofemoralSample(const FeCheckOptions& o) {
  CheckElementSize(o);
  const KneePoseSample sample = LoadKneePoseSample(o.results_dir, o.sample);
  const KneeParameters& parameters = sample.parameters;
  const fe::PatellofemoralPoseInput in =
      fe::MakePatellofemoralPoseInput(sample.implant, parameters, sample.table, sample.row);
  RequireCcx();
  const double mm = units::kMillimetre, MPa = units::kMegapascal;
  const fe::KneePoseOptions fo =
      MakeKneePoseOptions(parameters, o.element_size_mm, o.smoothing_mm, o.penalty_N_per_mm3, o.elastoplastic);
  const WorkFolder work_folder(o.keep, "kneesim-fe-pf-");
  const std::filesystem::path& work = work_folder.path;
  const Eigen::Vector3d& f = in.ks_force_on_button_Q_N;
  const double tilt_deg = std::atan2(f.head<2>().norm(), -f.z()) * 180 / units::kPi;
  std::ostringstream material;
  if (o.elastoplastic)
    material << "elastoplastic (von Mises yield " << fo.yield_stress_Pa / MPa << " MPa, hardening H = "
             << fo.hardening_modulus_Pa / MPa << " MPa, " << fo.plastic_increments << " increments)";
  else
    material << "linear elastic";
  std::cout << std::setprecision(6) << "kneesim fe-check --patellofemoral --sample " << o.sample << " "
            << o.results_dir << ": " << sample.implant_name << ", flexion " << sample.At("flexion_deg")
            << " deg\n  frame Q: the button's (origin on its axis in the back face, z along the axis towards the "
               "femur, x lateral)\n  kneesim: contact law "
            << ToString(parameters.contact.law.kind) << ", button layer h = " << in.ks_layer_thickness_m / mm
            << " mm, k = " << in.ks_foundation_stiffness_Pa_per_m * mm / 1e6
            << " N/mm^3; force on the button (Q) (" << f.x() << ", " << f.y() << ", " << f.z() << ") N, "
            << std::setprecision(3) << tilt_deg << std::setprecision(6)
            << " deg from the axis\n  re-evaluated at the row's poses: force " << f.norm() << " N, area "
            << in.ks_area_m2 / (mm * mm) << " mm^2, peak " << in.ks_peak_pressure_Pa / MPa
            << " MPa; results.csv: " << in.row_force_N << " N, " << in.row_area_m2 / (mm * mm) << " mm^2, "
            << in.row_peak_pressure_Pa / MPa << " MPa\n  kneesim's centre of pressure (Q) ("
            << in.ks_cop_Q_m.x() / mm << ", "
            << in.ks_cop_Q_m.y() / mm << ", " << in.ks_cop_Q_m.z() / mm << ") mm, "
            << std::hypot(in.ks_cop_Q_m.x(), in.ks_cop_Q_m.y()) / mm << " mm off the axis; pressed nodes over x "
            << in.ks_pressed_min_Q_m.x() / mm << " .. " << in.ks_pressed_max_Q_m.x() / mm << " mm, y "
            << in.ks_pressed_min_Q_m.y() / mm << " .. " << in.ks_pressed_max_Q_m.y() / mm
            << " mm\n  by side: x < 0 " << in.ks_side_force_N[0] << " N at (" << in.ks_side_cop_Q_m[0].x() / mm
            << ", " << in.ks_side_cop_Q_m[0].y() / mm << ") mm, x >= 0 " << in.ks_side_force_N[1] << " N at ("
            << in.ks_side_cop_Q_m[1].x() / mm << ", " << in.ks_side_cop_Q_m[1].y() / mm
            << ") mm\n  FE: " << material.str() << ", E = "
            << fo.youngs_modulus_Pa / MPa << " MPa, nu = " << fo.poisson_ratio
            << ", frictionless, the back fixed; the femur carries the axial " << in.force_z_N
            << " N\n  smoothing " << o.smoothing_mm << " mm, penalty " << o.penalty_N_per_mm3
            << " N/mm^3, element size " << o.element_size_mm << " mm over the contact; running ccx in "
            << work.string() << " ...\n"
            << std::flush;
  const fe::PatellofemoralPoseFeResult r = fe::RunPatellofemoralPoseCheck(in, fo, work);
  std::cout << "  mesh: " << r.elements << " C3D20R elements (" << r.block_elements
            << " button; the rest the rigid femur caps), " << r.nodes << " nodes\n  " << std::left << std::setw(28)
            << "quantity" << std::right << std::setw(11) << "FE" << std::setw(11) << "kneesim" << std::setw(11)
            << "FE - ks" << std::setw(12) << "rel." << "\n";
  PrintKneeRow("axial contact force", r.force_z_N, in.force_z_N, "N (the FE load)");
  PrintKneeRow("base reaction z", r.base_reaction_z_N, in.force_z_N, "N (equilibrium)");
  PrintKneeRow("contact area", r.area_m2 / (mm * mm), in.ks_area_m2 / (mm * mm), "mm^2 (both sides)");
  PrintKneeRow("peak pressure", r.peak_pressure_Pa / MPa, in.ks_peak_pressure_Pa / MPa, "MPa (both sides)");
  const char* names[2] = {"side x<0", "side x>0"};
  for (int side = 0; side < 2; ++side) {
    const std::string n = names[side];
    if (!r.modelled[side]) {
      std::cout << "  " << n << ": " << in.ks_side_force_N[side] << " N in kneesim, not modelled\n";
      continue;
    }
    const fe::ContactPairFe& p = r.sides[side];
    std::cout << "  " << n << ": block along the dome's normal, " << r.normal_tilt_rad[side] * 180 / units::kPi
              << " deg from the axis; the dome " << r.thickness_m[side] / mm
              << " mm thick along it under kneesim's centre\n";
    PrintKneeRow(n + " force", p.force_N.norm(), in.ks_side_force_Q_N[side].norm(), "N");
    PrintKneeRow(n + " centre of pressure x", p.centre.x() / mm, in.ks_side_cop_Q_m[side].x() / mm, "mm (Q)", false);
    PrintKneeRow(n + " centre of pressure y", p.centre.y() / mm, in.ks_side_cop_Q_m[side].y() / mm, "mm (Q)", false);
    PrintKneeRow(n + " contact area", p.area_m2 / (mm * mm), in.ks_side_area_m2[side] / (mm * mm), "mm^2");
    PrintKneeRow(n + " peak pressure", p.peak_pressure_Pa / MPa, in.ks_side_peak_pressure_Pa[side] / MPa, "MPa");
    std::cout << "  " << n << " loaded faces to the femur cap's edge: " << p.cap_edge_margin_m / mm << " mm"
              << (p.cap_edge_margin_m < 0 ? " (NEGATIVE: the contact reaches the cap's edge)" : "") << "\n";
  }
  std::cout << "  femur approach from kneesim's pose (FE): " << r.femur_descent_m / mm << " mm\n"
            << "  ccx wall time: " << std::setprecision(3) << r.wall_time_s << " s (one thread)\n";
  if (!work_folder.temporary) std::cout << "  deck and output kept in " << work.string() << "\n";
}
}  // namespace

void AddFeCheckCommand(CLI::App& app) {
  auto options = std::make_shared<FeCheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "fe-check",
      "Finite-element reference checks with CalculiX (ccx, on one core). --hertz: a rigid sphere pressed "
      "into an elastic block, FE force, contact area and peak pressure against the Hertz closed form. "
      "--sample N RESULTS_DIR: the tibio-femoral contact of a finished run's sample N at its solved pose, "
      "FE against kneesim per compartment; --patellofemoral --sample N RESULTS_DIR: the button against the "
      "femoral component at that pose; see docs/fe-reference.md.");
  cmd->add_flag("--hertz", options->hertz, "run the Hertz check (rigid sphere on an elastic half-space)");
  cmd->add_option("--element-size-mm", options->element_size_mm,
                  "element size over the contact zone, mm (default 0.4 for --hertz, 1.5 for --sample)");
  cmd->add_option("--sample", options->sample, "the knee pose check: sample N of the run in RESULTS_DIR")
      ->check(WholeNumberAtLeast(0));
  cmd->add_option("results_dir", options->results_dir, "a finished kneesim run's results folder (with --sample)");
  cmd->add_option("--smoothing-mm", options->smoothing_mm,
                  "--sample: spacing of the 3 x 3 smoothing stencil of the surface heights, mm (0: none)")
      ->capture_default_str();
  cmd->add_option("--penalty-N-per-mm3", options->penalty_N_per_mm3, "--sample: contact penalty K of p = K g, N/mm^3")
      ->capture_default_str();
  cmd->add_flag("--patellofemoral", options->patellofemoral,
                "--sample: the patello-femoral contact (the button against the femoral component) instead of the "
                "tibio-femoral one");
  cmd->add_flag("--elastoplastic", options->elastoplastic,
               "--sample: elastoplastic FE polyethylene (von Mises yield at the run's contact.yield_pressure_MPa, "
               "hardening matching its contact.hardening_ratio); default linear elastic");
  cmd->add_option("--force-N", options->force_N, "sphere force, N (default 500)");
  cmd->add_option("--sphere-radius-mm", options->sphere_radius_mm, "sphere radius, mm (default 20)");
  cmd->add_option("--keep", options->keep, "keep the deck and ccx output in this folder");
  cmd->callback([options, cmd] {
    if (cmd->count("--element-size-mm") == 0) options->element_size_mm = options->hertz ? 0.4 : 1.5;
    const bool knee = options->sample >= 0;
    if (options->hertz == knee) throw InputError("fe-check", "", "choose one check: --hertz or --sample N RESULTS_DIR");
    if (options->hertz && options->patellofemoral)
      throw InputError("fe-check", "--patellofemoral", "applies to --sample N RESULTS_DIR, not --hertz");
    if (options->hertz) {
      RunHertz(*options);
      return;
    }
    if (options->results_dir.empty()) throw InputError("fe-check --sample", "", "needs RESULTS_DIR");
    if (options->patellofemoral) RunPatellofemoralSample(*options);
    else RunKneeSample(*options);
  });
}

}  // namespace kneesim::app
