#include "kneesim/config/parameter_registry.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>

#include "kneesim/common/error.h"
#include "kneesim/common/units.h"
#include "kneesim/geometry/mesh_io.h"
#include "kneesim/implant/native_patella_mesh.h"

namespace kneesim {
namespace {

using units::kMegapascal;
using units::kDegree;
using units::kMillimetre;
using units::kNewtonPerMillimetre;

struct Entry {
  ParameterInfo info;
  // Real parameters: field accessor and the factor SI = external * factor.
  std::function<double*(KneeParameters&)> real;
  double factor = 1.0;
  std::function<int*(KneeParameters&)> integer;
  std::function<void(KneeParameters&, const std::string&, const std::string&)> set_text;
  std::function<std::string(const KneeParameters&)> get_text;
  double min = -INFINITY, max = INFINITY;  // allowed external range (inclusive unless open)
  bool min_open = false;
};

Entry Real(std::string key, std::function<double*(KneeParameters&)> field, double factor,
           double min, bool min_open, double max, std::string doc) {
  Entry e;
  e.info = {std::move(key), ParameterType::kReal, std::move(doc)};
  e.real = std::move(field);
  e.factor = factor;
  e.min = min;
  e.min_open = min_open;
  e.max = max;
  return e;
}

Entry Integer(std::string key, std::function<int*(KneeParameters&)> field, int min, int max,
              std::string doc) {
  Entry e;
  e.info = {std::move(key), ParameterType::kInteger, std::move(doc)};
  e.integer = std::move(field);
  e.min = min;
  e.max = max;
  return e;
}

// A text parameter with two values, `if_true` and `if_false`, held in a bool field;
// `noun` names the parameter in the error message.
Entry Choice(std::string key, std::string noun, std::string if_true, std::string if_false,
             std::function<bool*(KneeParameters&)> field, std::string doc) {
  Entry e;
  e.info = {key, ParameterType::kText, std::move(doc)};
  e.set_text = [=](KneeParameters& p, const std::string& value, const std::string& source) {
    if (value != if_true && value != if_false)
      throw InputError(source, key, "unknown " + noun + " '" + value + "' (expected " + if_true + " or " + if_false + ")");
    *field(p) = value == if_true;
  };
  e.get_text = [=](const KneeParameters& p) {
    KneeParameters copy = p;  // the field accessor is for writing
    return *field(copy) ? if_true : if_false;
  };
  return e;
}

const std::vector<Entry>& Entries() {
  static const std::vector<Entry> entries = [] {
    std::vector<Entry> v;
    const double inf = INFINITY;
    v.push_back(Real("patellar_tendon.stiffness_N_per_mm",
                     [](KneeParameters& p) { return &p.patellar_tendon.stiffness; }, kNewtonPerMillimetre,
                     0, true, inf, "Total stiffness of the patellar tendon (all lines). Sauer et al. 2021 swept 300, 500, 1000 N/mm."));
    v.push_back(Integer("patellar_tendon.lines", [](KneeParameters& p) { return &p.patellar_tendon.lines; }, 1, 16,
                        "Lines of action of the patellar tendon, spread from the medial to the lateral attachment."));
    v.push_back(Real("patellar_tendon.minimum_force_N",
                     [](KneeParameters& p) { return &p.patellar_tendon.minimum_tension; }, 1.0, 0, true, inf,
                     "Least tension the tendon carries (a patella with no tendon force is indeterminate); the excess over the split goes into F^r_z and is reported."));
    v.push_back(Integer("quadriceps.lines", [](KneeParameters& p) { return &p.quadriceps.lines; }, 1, 16,
                        "Lines of action of the quadriceps tendon, equal shares of its force."));
    v.push_back(Choice("quadriceps.wrap", "wrap", "trochlea", "none",
                       [](KneeParameters& p) { return &p.quadriceps.wrap_over_trochlea; },
                       "trochlea: the quadriceps lines wrap over a cylinder about the flexion axis resting on the trochlea under each line; none: straight lines to their origins (they pass through the femur from about 70 deg of flexion)."));
    v.push_back(Real("quadriceps.wrap_clearance_mm", [](KneeParameters& p) { return &p.quadriceps.wrap_clearance; },
                     kMillimetre, 0, false, 20,
                     "Added to the radius of the quadriceps wrap (e.g. the tendon's half-thickness); 0 rests the line of action on the trochlea."));
    v.push_back(Real("collaterals.mcl_stiffness_N_per_mm",
                     [](KneeParameters& p) { return &p.collaterals.mcl_stiffness; }, kNewtonPerMillimetre, 0, true, inf,
                     "Medial collateral ligament stiffness (Wilson et al.: 58-65 N/mm)."));
    v.push_back(Real("collaterals.lcl_stiffness_N_per_mm",
                     [](KneeParameters& p) { return &p.collaterals.lcl_stiffness; }, kNewtonPerMillimetre, 0, true, inf,
                     "Lateral collateral ligament stiffness."));
    v.push_back(Real("collaterals.medial_share", [](KneeParameters& p) { return &p.collaterals.medial_share; }, 1.0,
                     0, true, 1, "Medial share of the first sample's collateral load (ratio of ultimate tensile strengths, 0.55)."));
    v.push_back(Real("split.ground_reaction_N", [](KneeParameters& p) { return &p.split.ground_reaction; }, 1.0, 0,
                     false, inf, "Ground reaction F^G on the insert, +z (100 kg / two legs = 490.5 N)."));
    v.push_back(Integer("split.iterations", [](KneeParameters& p) { return &p.split.iterations; }, 0, 50,
                        "0: the published one-sample lag of the split. n: re-solve a sample up to n times with the split from its own kinematics."));
    v.push_back(Real("split.mismatch_tolerance_N", [](KneeParameters& p) { return &p.split.mismatch_tolerance; },
                     1.0, 0, true, inf, "Target |F_contact - F^B| of the split iterations."));
    {
      Entry e;
      e.info = {"contact.law", ParameterType::kText,
                "Normal contact law: elastoplastic (the default: foundation yielding at the yield pressure, with a permanent set per node), elastic-foundation (linear), bilinear (nonlinear elastic, softening above the yield pressure, no history), augmented-lagrangian (rigid polyethylene)."};
      e.set_text = [](KneeParameters& p, const std::string& value, const std::string& source) {
        p.contact.law.kind = ParseContactLawKind(value, source, "contact.law");
      };
      e.get_text = [](const KneeParameters& p) { return ToString(p.contact.law.kind); };
      v.push_back(e);
    }
    v.push_back(Real("contact.penalty_N_per_mm3", [](KneeParameters& p) { return &p.contact.law.penalty; }, 1e9,
                     0, true, inf, "Augmented-Lagrangian penalty per unit area (pressure per penetration)."));
    v.push_back(Real("contact.onset_pressure_MPa", [](KneeParameters& p) { return &p.contact.law.onset_pressure; },
                     kMegapascal, 0, false, inf,
                     "Pressure band over which every contact law's onset is rounded (C1); the laws are exact above half of it."));
    v.push_back(Real("contact.penetration_tolerance_mm",
                     [](KneeParameters& p) { return &p.contact.law.penetration_tolerance; }, kMillimetre, 0, true, inf,
                     "Augmented Lagrangian: largest accepted penetration."));
    v.push_back(Integer("contact.max_multiplier_updates",
                        [](KneeParameters& p) { return &p.contact.max_multiplier_updates; }, 0, 1000,
                        "Augmented Lagrangian: most multiplier (Uzawa) updates per sample."));
    v.push_back(Real("contact.friction_coefficient", [](KneeParameters& p) { return &p.contact.friction.coefficient; },
                     1.0, 0, false, 2, "Coulomb friction coefficient, CoCr on UHMWPE (0.05, Sauer et al. 2021)."));
    v.push_back(Real("contact.friction_regularisation_mm",
                     [](KneeParameters& p) { return &p.contact.friction.regularisation_slip; }, kMillimetre, 0, true, inf,
                     "Slip over which friction builds up to mu N (regularised stick)."));
    v.push_back(Real("contact.youngs_modulus_MPa", [](KneeParameters& p) { return &p.contact.youngs_modulus; },
                     kMegapascal, 0, true, inf, "Polyethylene Young's modulus E for the compliant laws."));
    v.push_back(Real("contact.poisson_ratio", [](KneeParameters& p) { return &p.contact.poisson_ratio; }, 1.0, 0,
                     false, 0.4999, "Polyethylene Poisson's ratio nu for the compliant laws."));
    v.push_back(Real("contact.insert_thickness_mm", [](KneeParameters& p) { return &p.contact.insert_thickness; },
                     kMillimetre, 0, false, inf,
                     "Insert polyethylene thickness h for the compliant laws; 0: measured from the insert's body mesh under the dwell points."));
    v.push_back(Real("contact.button_thickness_mm", [](KneeParameters& p) { return &p.contact.button_thickness; },
                     kMillimetre, 0, false, inf,
                     "Patellar button thickness h for the compliant laws; 0: measured from the button's body mesh at its apex."));
    v.push_back(Real("contact.yield_pressure_MPa", [](KneeParameters& p) { return &p.contact.law.yield_pressure; },
                     kMegapascal, 0, true, inf, "Elastoplastic and bilinear laws: yield pressure (UHMWPE 25 MPa)."));
    v.push_back(Real("contact.hardening_ratio", [](KneeParameters& p) { return &p.contact.law.hardening_ratio; }, 1.0,
                     0, false, 1, "Elastoplastic and bilinear laws: slope after yield as a fraction of the elastic slope (below 1 for elastoplastic)."));
    v.push_back(Real("patella.height_offset_mm", [](KneeParameters& p) { return &p.patella.height_offset; },
                     kMillimetre, -50, false, 50, "Proximo-distal offset of the patella's initial position (+ alta, - baja); the patellar tendon's reference length moves with it."));
    {
      Entry e;
      e.info = {"patella.kind", ParameterType::kText,
                "resurfaced: the implant's own patellar button and landmarks (the default); native: the parametric native patella (patella.native.*) or the one patella.native.mesh gives, its cartilage on the femoral component; native-resurfaced: that patella resurfaced with the implant's button (resection by the button's thickness, button on the cut's area centroid plus patella.button.*_offset_mm). docs/patella.md."};
      e.set_text = [](KneeParameters& p, const std::string& value, const std::string& source) {
        if (value == "resurfaced") p.patella.kind = PatellaKind::kResurfaced;
        else if (value == "native") p.patella.kind = PatellaKind::kNative;
        else if (value == "native-resurfaced") p.patella.kind = PatellaKind::kNativeResurfaced;
        else throw InputError(source, "patella.kind", "unknown patella '" + value + "' (expected resurfaced, native or native-resurfaced)");
      };
      e.get_text = [](const KneeParameters& p) {
        switch (p.patella.kind) {
          case PatellaKind::kNative: return std::string("native");
          case PatellaKind::kNativeResurfaced: return std::string("native-resurfaced");
          case PatellaKind::kResurfaced: break;
        }
        return std::string("resurfaced");
      };
      v.push_back(e);
    }
    v.push_back(Real("patella.native.lateral_facet_angle_deg",
                     [](KneeParameters& p) { return &p.patella.native.lateral_facet_angle_deg; }, 1.0, 5, false, 45,
                     "Native patella: angle between the lateral facet and the patellar plane (the anterior surface), as Sauer et al. 2022 measured it (default 23: an inter-facet angle of 130 with the medial default)."));
    v.push_back(Real("patella.native.medial_facet_angle_deg",
                     [](KneeParameters& p) { return &p.patella.native.medial_facet_angle_deg; }, 1.0, 5, false, 45,
                     "Native patella: angle between the medial facet and the patellar plane (default 27, the medial facet the steeper)."));
    v.push_back(Real("patella.native.ridge_ml_offset_mm",
                     [](KneeParameters& p) { return &p.patella.native.ridge_ml_offset_mm; }, 1.0, -6, false, 6,
                     "Native patella: the central ridge's medio-lateral position from the outline's centre, + lateral (default -1.7: the thickest point 54 % of the width from the lateral border); at most a quarter of the half-width."));
    v.push_back(Real("patella.native.width_mm", [](KneeParameters& p) { return &p.patella.native.width_mm; }, 1.0, 30,
                     false, 60, "Native patella: medio-lateral width (default 43, Taleb et al. 2021: 42.9 +- 3.9 mm)."));
    v.push_back(Real("patella.native.height_mm", [](KneeParameters& p) { return &p.patella.native.height_mm; }, 1.0,
                     25, false, 50, "Native patella: proximo-distal height (default 34, Taleb et al. 2021: 34.2 +- 3.3 mm)."));
    v.push_back(Real("patella.native.thickness_mm", [](KneeParameters& p) { return &p.patella.native.thickness_mm; },
                     1.0, 15, false, 32,
                     "Native patella: anterior surface to the ridge's deepest point, cartilage included (default 23, Taleb et al. 2021: 22.8 +- 2.0 mm)."));
    v.push_back(Real("patella.native.resolution_mm", [](KneeParameters& p) { return &p.patella.native.resolution_mm; },
                     1.0, 0.25, false, 5, "Native patella: largest row and column spacing of its mesh."));
    {
      // A native patella from a mesh (kneesim/implant/native_patella_mesh.h).
      Entry e;
      e.info = {"patella.native.mesh", ParameterType::kText,
                "Native patella from a closed mesh (STL, OBJ, PLY; a segmentation) instead of the parametric shape, for patella.kind native and native-resurfaced: its path, relative to the working directory, stored absolute; \"\" (default): the parametric shape. Frame, articular surface, ridge, poles and thickness are extracted from it and it is placed as the parametric one (docs/patella.md); the shape keys above are then unused."};
      e.set_text = [](KneeParameters& p, const std::string& value, const std::string& source) {
        if (value.find_first_of("\"\\\n\r\t") != std::string::npos)
          throw InputError(source, "patella.native.mesh",
                           "the path '" + value + "' holds a quote, a backslash or a control character, which a configuration file cannot carry");
        p.patella.native.mesh_path = value.empty() ? std::string() : std::filesystem::absolute(value).lexically_normal().string();
      };
      e.get_text = [](const KneeParameters& p) { return p.patella.native.mesh_path; };
      v.push_back(e);
    }
    {
      Entry e;
      e.info = {"patella.native.mesh_unit", ParameterType::kText,
                "Native patella mesh: the length unit of its coordinates, mm or m."};
      e.set_text = [](KneeParameters& p, const std::string& value, const std::string& source) {
        p.patella.native.mesh_unit = ParseLengthUnit(value, source, "patella.native.mesh_unit");
      };
      e.get_text = [](const KneeParameters& p) { return std::string(LengthUnitSymbol(p.patella.native.mesh_unit)); };
      v.push_back(e);
    }
    for (const bool lateral : {true, false}) {
      const std::string key = lateral ? "patella.native.mesh_lateral_axis" : "patella.native.mesh_anterior_axis";
      Entry e;
      e.info = {key, ParameterType::kText,
                lateral ? "Native patella mesh: its approximate lateral axis in the mesh's own frame (+x, -x, +y, -y, +z, -z), the knee's medio-lateral axis: the facet-angle sections are orthogonal to the sagittal plane it defines."
                        : "Native patella mesh: its approximate anterior axis in the mesh's own frame (+x ... -z); the patellar plane's normal is the mean normal of the surface facing within 30 deg of it."};
      e.set_text = [key, lateral](KneeParameters& p, const std::string& value, const std::string& source) {
        (lateral ? p.patella.native.mesh_lateral_M : p.patella.native.mesh_anterior_M) = ParseSignedAxis(value, source, key);
      };
      e.get_text = [lateral](const KneeParameters& p) {
        return FormatSignedAxis(lateral ? p.patella.native.mesh_lateral_M : p.patella.native.mesh_anterior_M);
      };
      v.push_back(e);
    }
    v.push_back(Choice("patella.native.mesh_side", "side", "left", "right",
                       [](KneeParameters& p) { return &p.patella.native.mesh_left_knee; },
                       "Native patella mesh: right or left patella; a left one is mirrored medio-laterally into a right one (the model is a right knee)."));
    v.push_back(Real("patella.native.cartilage_youngs_modulus_MPa",
                     [](KneeParameters& p) { return &p.patella.cartilage.youngs_modulus; }, kMegapascal, 0, true, inf,
                     "Native patella: cartilage Young's modulus E of its elastic-foundation contact on the femoral component (5, as knee FE models: Li et al. 1999, Pena et al. 2006)."));
    v.push_back(Real("patella.native.cartilage_poisson_ratio",
                     [](KneeParameters& p) { return &p.patella.cartilage.poisson_ratio; }, 1.0, 0, false, 0.4999,
                     "Native patella: cartilage Poisson's ratio nu (0.46)."));
    v.push_back(Real("patella.native.cartilage_thickness_mm",
                     [](KneeParameters& p) { return &p.patella.cartilage.thickness; }, kMillimetre, 0, true, 10,
                     "Native patella: cartilage layer thickness h (4.1, mean patellar cartilage on MRI, SD 1.3 mm)."));
    v.push_back(Real("patella.button.ml_offset_mm", [](KneeParameters& p) { return &p.patella.button_ml_offset; },
                     kMillimetre, -15, false, 15,
                     "native-resurfaced: the button's axis from the cut's area centroid, medio-lateral, + lateral (Sauer et al. 2022 medialized by 2.5 mm: -2.5)."));
    v.push_back(Real("patella.button.pd_offset_mm", [](KneeParameters& p) { return &p.patella.button_pd_offset; },
                     kMillimetre, -15, false, 15, "native-resurfaced: the button's axis from the cut's area centroid, proximo-distal, + proximal."));
    // Placement and attachments (implant/component_placement.h): G at full extension,
    // x lateral, y anterior, z proximal, a right knee.
    v.push_back(Real("placement.femoral_component.flexion_deg",
                     [](KneeParameters& p) { return &p.placement.femoral_flexion; }, kDegree, -15, false, 15,
                     "Femoral component rotation about C, about x (lateral), the knee's flexion sense: + flexes the component on the femur (its flange tilts anteriorly)."));
    v.push_back(Real("placement.femoral_component.varus_valgus_deg",
                     [](KneeParameters& p) { return &p.placement.femoral_varus_valgus; }, kDegree, -10, false, 10,
                     "Femoral component rotation about C, about y (anterior), after the flexion: + lowers the lateral condyle and raises the medial one."));
    v.push_back(Real("placement.femoral_component.internal_rotation_deg",
                     [](KneeParameters& p) { return &p.placement.femoral_internal_rotation; }, kDegree, -15, false, 15,
                     "Femoral component rotation about C, about z (proximal), last: + internal (the flange turns medially; right knee)."));
    for (int axis = 0; axis < 3; ++axis) {
      const std::string a(1, "xyz"[axis]);
      v.push_back(Real("placement.femoral_component.translation_" + a + "_mm",
                       [axis](KneeParameters& p) { return &p.placement.femoral_translation(axis); }, kMillimetre, -10,
                       false, 10, "Femoral component translation along " + a + " (G: x lateral, y anterior, z proximal), after its rotation; C and the femur's attachments stay."));
    }
    v.push_back(Real("placement.insert.posterior_slope_deg",
                     [](KneeParameters& p) { return &p.placement.insert_posterior_slope; }, kDegree, -10, false, 15,
                     "Tibial insert tilt about the lateral axis through O: + the articular surface falls posteriorly (added posterior slope)."));
    v.push_back(Real("placement.insert.ml_offset_mm", [](KneeParameters& p) { return &p.placement.insert_ml_offset; },
                     kMillimetre, -10, false, 10, "Tibial insert translation on the tibia, medio-lateral, + lateral; the tibia's attachments and O stay."));
    v.push_back(Real("placement.insert.ap_offset_mm", [](KneeParameters& p) { return &p.placement.insert_ap_offset; },
                     kMillimetre, -10, false, 10, "Tibial insert translation on the tibia, antero-posterior, + anterior."));
    const std::pair<const char*, Vector3 ComponentPlacement::*> attachments[] = {
        {"patellar_tendon_tibial", &ComponentPlacement::patellar_tendon_tibial_offset},
        {"patellar_tendon_patellar", &ComponentPlacement::patellar_tendon_patellar_offset},
        {"quadriceps_medial_origin", &ComponentPlacement::quadriceps_medial_origin_offset},
        {"quadriceps_lateral_origin", &ComponentPlacement::quadriceps_lateral_origin_offset},
        {"mcl_femoral", &ComponentPlacement::mcl_femoral_offset},
        {"mcl_tibial", &ComponentPlacement::mcl_tibial_offset},
        {"lcl_femoral", &ComponentPlacement::lcl_femoral_offset},
        {"lcl_tibial", &ComponentPlacement::lcl_tibial_offset}};
    for (const auto& attachment : attachments) {
      // (Copies, not structured bindings: clang 14, the fuzz build's, cannot capture those.)
      const char* const name = attachment.first;
      Vector3 ComponentPlacement::*const field = attachment.second;
      for (int axis = 0; axis < 3; ++axis) {
        const std::string a(1, "xyz"[axis]);
        v.push_back(Real(std::string("attachments.") + name + "_offset_" + a + "_mm",
                         [field, axis](KneeParameters& p) { return &(p.placement.*field)(axis); }, kMillimetre, -20,
                         false, 20,
                         std::string("Offset of the ") + name + " attachment along " + a +
                             " of the body it is on (aligned with G at full extension: x lateral, y anterior, z proximal)."));
      }
    }
    v.push_back(Real("solver.force_tolerance_N", [](KneeParameters& p) { return &p.solver.force_tolerance; }, 1.0, 0,
                     true, inf, "Newton: tolerance of every force equation."));
    v.push_back(Real("solver.moment_tolerance_Nm", [](KneeParameters& p) { return &p.solver.moment_tolerance; }, 1.0,
                     0, true, inf, "Newton: tolerance of every moment equation."));
    v.push_back(Integer("solver.max_iterations", [](KneeParameters& p) { return &p.solver.max_iterations; }, 1, 10000,
                        "Newton (KINSOL): most iterations per solve before pseudo-transient continuation takes over."));
    v.push_back(Integer("solver.continuation_iterations",
                        [](KneeParameters& p) { return &p.solver.continuation_iterations; }, 1, 100000,
                        "Pseudo-transient continuation: most iterations per solve."));
    v.push_back(Real("solver.initial_seating_mm", [](KneeParameters& p) { return &p.solver.initial_seating; },
                     kMillimetre, 0, true, 1, "First sample: initial overlap of the contacts (Newton needs contact stiffness)."));
    v.push_back(Choice("dynamics.mode", "mode", "dynamic", "quasi-static",
                       [](KneeParameters& p) { return &p.dynamics.is_dynamic_mode; },
                       "quasi-static: equilibrium at every sample (the published workflow); dynamic: the same model integrated in time with the implant components' inertia (SUNDIALS IDA), compliant contact laws only."));
    v.push_back(Real("dynamics.femoral_component_inertia_kg_m2",
                     [](KneeParameters& p) { return &p.dynamics.femoral_component_inertia; }, 1.0, 0, true, inf,
                     "Dynamic mode: femoral component's moment of inertia about C (isotropic)."));
    v.push_back(Real("dynamics.insert_mass_kg", [](KneeParameters& p) { return &p.dynamics.insert_mass; }, 1.0, 0,
                     true, inf, "Dynamic mode: mass of the insert and tibial tray."));
    v.push_back(Real("dynamics.patella_mass_kg", [](KneeParameters& p) { return &p.dynamics.patella_mass; }, 1.0, 0,
                     true, inf, "Dynamic mode: mass of the resurfaced patella (centre of mass at its origin)."));
    v.push_back(Real("dynamics.patella_inertia_kg_m2", [](KneeParameters& p) { return &p.dynamics.patella_inertia; },
                     1.0, 0, true, inf, "Dynamic mode: patella's moment of inertia about its origin (isotropic)."));
    v.push_back(Real("dynamics.damping_ratio", [](KneeParameters& p) { return &p.dynamics.damping_ratio; }, 1.0, 0,
                     false, inf, "Dynamic mode: damping ratio of every mode of the linearised model (1: critical; the contact's kilohertz vibrations settle within a millisecond)."));
    v.push_back(Real("dynamics.relative_tolerance", [](KneeParameters& p) { return &p.dynamics.relative_tolerance; },
                     1.0, 0, true, 0.1, "Dynamic mode: IDA's relative error tolerance per step."));
    return v;
  }();
  return entries;
}

const Entry* FindEntry(const std::string& key) {
  for (const Entry& e : Entries())
    if (e.info.key == key) return &e;
  return nullptr;
}

// The shortest decimal text of external value `value` that converts back to the same
// SI value (value * factor), so printed configurations read back exactly.
std::string FormatReal(double value, double factor = 1.0) {
  // -0 would print as "-0", which TOML reads as the integer 0: the printed text would
  // not print back the same. No parameter gives the sign of zero a meaning.
  if (value == 0.0) value = 0.0;
  char text[64];
  int precision = 1;
  for (; precision <= 17; ++precision) {
    std::snprintf(text, sizeof text, "%.*g", precision, value);
    if (std::strtod(text, nullptr) * factor == value * factor) break;
  }
  // Whole numbers up to 1e15 print without an exponent (500, not 5e+02).
  if (std::isfinite(value) && std::abs(value) >= 1 && std::abs(value) < 1e15) {
    const int digits = int(std::floor(std::log10(std::abs(value)))) + 1;
    if (digits > precision && digits <= 17) std::snprintf(text, sizeof text, "%.*g", digits, value);
  }
  return text;
}

// [+-]digits: the integers of a configuration (TOML's underscores, hex, octal and
// binary integers reach SetParameter as plain decimal text, see ApplyConfigurationFile).
bool IsDecimalInteger(const std::string& text) {
  std::size_t i = text.empty() || (text[0] != '+' && text[0] != '-') ? 0 : 1;
  if (i == text.size()) return false;
  for (; i < text.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) return false;
  return true;
}

// [+-]digits[.digits][(e|E)[+-]digits], also .5 and 5.: a decimal number, nothing else.
bool IsDecimalNumber(const std::string& text) {
  std::size_t i = text.empty() || (text[0] != '+' && text[0] != '-') ? 0 : 1;
  const auto digits = [&text, &i] {
    const std::size_t start = i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
    return i - start;
  };
  std::size_t mantissa = digits();
  if (i < text.size() && text[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == text.size();
}

}  // namespace

const std::vector<ParameterInfo>& ListParameters() {
  static const std::vector<ParameterInfo> list = [] {
    std::vector<ParameterInfo> v;
    for (const Entry& e : Entries()) v.push_back(e.info);
    return v;
  }();
  return list;
}

const ParameterInfo* FindParameter(const std::string& key) {
  const Entry* e = FindEntry(key);
  return e ? &e->info : nullptr;
}

void SetParameter(KneeParameters* p, const std::string& key, const std::string& value,
                  const std::string& source) {
  const Entry* e = FindEntry(key);
  if (!e) throw InputError(source, key, "unknown parameter (`kneesim parameters` lists them all)");
  const std::string where = "key " + key;
  if (e->info.type == ParameterType::kText) {
    e->set_text(*p, value, source);
    return;
  }
  // The text must be a decimal number as TOML writes one: strtod alone also takes hex
  // (0x10), leading blanks and, for an integer key, "2.0", which the configuration
  // file refuses (an integer key takes a TOML integer). --set and the file agree.
  if (!IsDecimalNumber(value)) throw InputError(source, where, "expected a finite number, got '" + value + "'");
  const double number = std::strtod(value.c_str(), nullptr);
  if (!std::isfinite(number)) throw InputError(source, where, "expected a finite number, got '" + value + "'");
  if (e->info.type == ParameterType::kInteger && !IsDecimalInteger(value)) {
    throw InputError(source, where, "expected a whole number, got '" + value + "'");
  }
  const bool below = e->min_open ? !(number > e->min) : !(number >= e->min);
  if (below || !(number <= e->max)) {
    std::ostringstream s;
    s << "value " << value << " out of range: must be " << (e->min_open ? "> " : ">= ")
      << FormatReal(e->min) << (std::isfinite(e->max) ? " and <= " + FormatReal(e->max) : "");
    throw InputError(source, where, s.str());
  }
  if (e->info.type == ParameterType::kInteger) {
    *e->integer(*p) = int(number);
  } else {
    *e->real(*p) = number * e->factor;
  }
}

std::string GetParameter(const KneeParameters& parameters, const std::string& key) {
  const Entry* e = FindEntry(key);
  KNEESIM_DEMAND(e != nullptr);
  KneeParameters copy = parameters;
  switch (e->info.type) {
    case ParameterType::kText: return e->get_text(parameters);
    case ParameterType::kInteger: return std::to_string(*e->integer(copy));
    case ParameterType::kReal: return FormatReal(*e->real(copy) / e->factor, e->factor);
  }
  return {};
}

}  // namespace kneesim
