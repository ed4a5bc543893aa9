// kneesim implant-info: prints an implant's placement in the knee frame G, its
// landmarks, the femur's centre of rotation and the placement checks.
//   kneesim implant-info DESCRIPTION   DIR/implant.toml, or a name --implant takes
//                                      (kneesim-uc-size4, generated:4, gc6)
//   kneesim implant-info --gc6 [DIR]   the Grand Challenge 6 "DM" implant placed from
//                                      DIR/DM.osim (default ../shared/implants/gc6-dm)
// Exit code 6 (kExitProblemsFound) when a placement check fails or a mesh has a
// problem mesh-info would report. With --set/--config choosing a native patella
// (patella.kind native or native-resurfaced, or patella.native.mesh), also that
// patella: its facet angles as `kneesim patella-info` prints them, and where it sits.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "resources.h"
#include "kneesim/common/error.h"
#include "kneesim/geometry/mesh_validation.h"
#include "kneesim/implant/implant_placement_check.h"
#include "kneesim/config/configuration.h"
#include "kneesim/implant/opensim_implant_import.h"
#include "kneesim/implant/patellar_resurfacing.h"
#include "native_patella_report.h"

namespace kneesim::app {
namespace {

constexpr double kMmPerM = 1e3;

std::string Mm(const Vector3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%8.3f, %8.3f, %8.3f) mm", p.x() * kMmPerM, p.y() * kMmPerM,
                p.z() * kMmPerM);
  return text;
}

std::string Mm(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f mm", v * kMmPerM);
  return text;
}

// Pose as its origin in G and its rotation matrix R_G (columns: the frame's axes in G).
void PrintPose(const char* name, const RigidTransform& X) {
  const Matrix3 R = X.linear();
  std::printf("  %-20s origin %s, R = [%7.4f %7.4f %7.4f; %7.4f %7.4f %7.4f; %7.4f %7.4f %7.4f]\n",
              name, Mm(Vector3(X.translation())).c_str(), R(0, 0), R(0, 1), R(0, 2), R(1, 0),
              R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
}

void PrintPair(const char* name, const AttachmentPair& p) {
  std::printf("  %-30s medial %s\n  %-30s lateral %s\n", name, Mm(p.medial_G).c_str(), "",
              Mm(p.lateral_G).c_str());
}

// The parts' meshes: counts, sizes, area or volume, and their mesh-info problems.
// Returns the problems, each naming the part and the mesh.
std::vector<std::string> PrintParts(const ImplantDescription& implant) {
  std::vector<std::string> problems;
  std::printf("\nparts (meshes in G, m -> mm):\n");
  for (const ImplantPart* part : {&implant.femoral_component, &implant.tibial_insert, &implant.patellar_button,
                                  &implant.patella_bone}) {
    const char* name = part == &implant.femoral_component ? "femoral_component"
                       : part == &implant.tibial_insert   ? "tibial_insert"
                       : part == &implant.patellar_button ? "patellar_button"
                                                          : "patella_bone";
    for (const bool body : {false, true}) {
      const TriangleMesh& mesh = body ? part->body_G : part->contact_surface_G;
      if (mesh.triangle_count() == 0) continue;
      const MeshReport r = ValidateMesh(mesh);
      const Vector3 extent = r.bounds[1] - r.bounds[0];
      std::printf("  %-18s %-7s %7zu triangles %7zu vertices  %6.1f x %6.1f x %6.1f mm  ", name,
                  body ? "body" : "contact", r.triangle_count, r.vertex_count, extent.x() * kMmPerM,
                  extent.y() * kMmPerM, extent.z() * kMmPerM);
      if (r.volume_m3) std::printf("volume %.0f mm^3\n", *r.volume_m3 * 1e9);
      else std::printf("area %.0f mm^2, %s\n", r.area_m2 * 1e6, r.closed ? "closed" : "open patch");
      // A body mesh is for display and the polyethylene thickness (a ray cast): its
      // problems are notes; a contact mesh's are problems.
      for (const std::string& p : r.problems) {
        if (body) std::printf("    NOTE %s body mesh (display and thickness only): %s\n", name, p.c_str());
        else problems.push_back(std::string(name) + " contact mesh: " + p);
      }
    }
  }
  return problems;
}

// The native patella the parameters choose, if any: what patella-info prints of it,
// and where it is seated on this implant (the placement checks below are the
// implant's own, with its button).
void PrintNativePatellaSection(const ImplantDescription& implant, const KneeParameters& parameters) {
  const PatellaParameters& p = parameters.patella;
  if (p.kind == PatellaKind::kResurfaced && p.native.mesh_path.empty()) return;
  std::printf("\n");
  std::fflush(stdout);
  PrintNativePatella(p.native);
  std::cout.flush();
  const ImplantDescription native = MakeNativePatellaImplant(implant, p.native);
  std::printf("seated on the trochlea at full extension (G):\n");
  std::printf("  %-30s %s\n", "patella centre", Mm(native.landmarks.patella_centre_G).c_str());
  PrintPair("patella distal pole (PT)", native.landmarks.patella_distal_pole);
  PrintPair("patella proximal pole (vasti)", native.landmarks.patella_proximal_pole);
  if (p.kind == PatellaKind::kNativeResurfaced) {
    const PatellarResurfacing r = ResurfaceNativePatella(implant, p.native, p.button_ml_offset, p.button_pd_offset);
    std::printf("resurfaced (patella.kind = native-resurfaced): button %s thick, cut at y = %s, cut centroid %s, "
                "button axis %s\n",
                Mm(r.button_thickness).c_str(), Mm(r.cut_y).c_str(), Mm(r.cut_centroid_G).c_str(),
                Mm(r.button_axis_point_G).c_str());
  }
}

// The placement figures and checks, PASS or PROBLEM each; throws CommandExit{6} when a
// check or a mesh fails.
void PrintChecks(const ImplantDescription& implant) {
  const std::vector<std::string> mesh_problems = PrintParts(implant);
  const ImplantPlacementCheck check = CheckImplantPlacement(implant);
  std::printf("\ncondyles' sagittal circles: medial radius %s, lateral radius %s, mean centre %s\n",
              Mm(check.medial_condyle_radius).c_str(), Mm(check.lateral_condyle_radius).c_str(),
              Mm(check.condyle_centre_G).c_str());
  std::printf("centre of rotation C %s\n", Mm(implant.landmarks.p_GC).c_str());
  std::printf("\nplacement checks (full extension, in G):\n");
  int failed = 0;
  for (const PlacementCheckResult& r : ListPlacementChecks(check)) {
    std::printf("  %-7s %-30s %s\n", r.pass ? "PASS" : "PROBLEM", r.check.c_str(), r.message.c_str());
    failed += r.pass ? 0 : 1;
  }
  for (const std::string& p : mesh_problems) std::printf("  PROBLEM %s\n", p.c_str());
  failed += int(mesh_problems.size());
  if (failed == 0) std::printf("placement checks: all pass\n");
  else std::printf("placement checks: %d problems found\n", failed);
  std::fflush(stdout);
  if (failed > 0) throw CommandExit{kExitProblemsFound};
}

void ShowGc6(const std::filesystem::path& dir, const KneeParameters& parameters) {
  OpenSimImportReport report;
  const ImplantDescription implant = LoadGc6DmImplant(dir, &report);
  const ImplantLandmarks& lm = implant.landmarks;
  std::printf("implant %s\n  model  %s\n  meshes %s\n", implant.name.c_str(),
              report.osim_path.string().c_str(), report.mesh_dir.string().c_str());
  std::printf("frame G: x lateral, y anterior, z proximal (right knee); axes of the insert's "
              "frame; origin midway between the dwell points\n");

  std::printf("\njoint coordinates (rad or m): model default -> used\n");
  auto print_coordinates = [](const auto& model, const auto& used) {
    for (std::size_t i = 0; i < used.size(); ++i) {
      std::printf("  %-14s %12.6f -> %12.6f%s\n", used[i].first.c_str(), model[i].second,
                  used[i].second, model[i].second == used[i].second ? "" : "  (changed)");
    }
  };
  print_coordinates(report.knee_coordinates_model, report.knee_coordinates);
  print_coordinates(report.patellofemoral_coordinates_model, report.patellofemoral_coordinates);
  std::printf("  at the model's defaults (knee flexion 0) the closest approach was: medial "
              "condyle %s, lateral condyle %s, dome %s (negative = overlap)\n",
              Mm(report.unseated_condyle_clearance_medial).c_str(),
              Mm(report.unseated_condyle_clearance_lateral).c_str(),
              Mm(report.unseated_dome_clearance).c_str());
  std::printf("  femur seated on the insert: %s; patella seated on the femur: %s\n",
              report.femur_seated ? "yes" : "no", report.patella_seated ? "yes" : "no");

  std::printf("\nplacement of the mesh frames in G:\n");
  PrintPose("femoral component", report.X_G_femoral_component);
  PrintPose("tibial insert", report.X_G_tibial_insert);
  PrintPose("patellar button", report.X_G_patellar_button);
  PrintPose("OpenSim tibia body", report.X_G_tibia_body);

  std::printf("\nlandmarks in G:\n");
  std::printf("  %-30s %s\n", "dwell point medial", Mm(lm.dwell_point_medial_G).c_str());
  std::printf("  %-30s %s\n", "dwell point lateral", Mm(lm.dwell_point_lateral_G).c_str());
  std::printf("  %-30s %s\n", "centre of rotation C", Mm(lm.p_GC).c_str());
  std::printf("  %-30s %s\n", "femoral epicondyle medial", Mm(lm.femoral_epicondyle_medial_G).c_str());
  std::printf("  %-30s %s\n", "femoral epicondyle lateral",
              Mm(lm.femoral_epicondyle_lateral_G).c_str());
  std::printf("  %-30s %s\n", "tibial MCL attachment", Mm(lm.tibial_mcl_attachment_G).c_str());
  std::printf("  %-30s %s\n", "tibial LCL attachment", Mm(lm.tibial_lcl_attachment_G).c_str());
  PrintPair("tibial tuberosity (PT)", lm.tibial_tuberosity);
  PrintPair("patella distal pole (PT)", lm.patella_distal_pole);
  PrintPair("patella proximal pole (vasti)", lm.patella_proximal_pole);
  PrintPair("quadriceps origin (vasti)", lm.quadriceps_origin);
  std::printf("  %-30s %s\n", "patella centre", Mm(lm.patella_centre_G).c_str());

  std::printf("\ncondyle circles (sagittal y-z fit, %d/%d points):\n",
              report.medial_condyle.point_count, report.lateral_condyle.point_count);
  for (const auto* fit : {&report.medial_condyle, &report.lateral_condyle}) {
    std::printf("  %-8s lowest %s centre %s radius %s rms %s\n",
                fit == &report.medial_condyle ? "medial" : "lateral",
                Mm(fit->lowest_point_G).c_str(), Mm(fit->centre_G).c_str(),
                Mm(fit->radius).c_str(), Mm(fit->rms_residual).c_str());
  }

  std::printf("\nligaments (straight lines at the reference pose):\n");
  for (const LigamentSummary& s : report.ligaments) {
    std::printf("  %-5s %2d bundles: centroid-to-centroid %s, mean bundle %s, mean slack %s\n",
                s.name.c_str(), s.bundle_count, Mm(s.centroid_length).c_str(),
                Mm(s.mean_bundle_length).c_str(), Mm(s.mean_slack_length).c_str());
  }

  PrintNativePatellaSection(implant, parameters);
  PrintChecks(implant);
}

// Any description: parts, landmarks, placement checks.
void ShowDescription(const std::string& name, const KneeParameters& parameters) {
  std::vector<InputFile> inputs;
  const ImplantDescription implant = ResolveImplant(name, &inputs);
  const ImplantLandmarks& lm = implant.landmarks;
  std::printf("implant %s\n  source %s\n", implant.name.c_str(), implant.source.c_str());
  std::printf("frame G: x lateral, y anterior, z proximal (right knee; a left knee is mirrored in x); origin "
              "midway between the dwell points\n");
  std::printf("\nlandmarks in G:\n");
  std::printf("  %-30s %s\n", "dwell point medial", Mm(lm.dwell_point_medial_G).c_str());
  std::printf("  %-30s %s\n", "dwell point lateral", Mm(lm.dwell_point_lateral_G).c_str());
  std::printf("  %-30s %s\n", "centre of rotation C", Mm(lm.p_GC).c_str());
  std::printf("  %-30s %s\n", "patella centre", Mm(lm.patella_centre_G).c_str());
  PrintNativePatellaSection(implant, parameters);
  PrintChecks(implant);
}

}  // namespace

void AddImplantInfoCommand(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "implant-info",
      "Validate and describe an implant: its parts and meshes, landmarks, the femur's centre of rotation and "
      "the placement checks (contact gaps, interpenetration, dwell points on the insert, centre of rotation at "
      "the condyles' centre, normals facing the mating part). Exit code 0: all pass; 6: a check failed; 3: "
      "unreadable description");
  auto description = std::make_shared<std::string>();
  sub->add_option("DESCRIPTION", *description,
                  "DIR/implant.toml, or kneesim-uc-size3|4|5, generated:3|4|5, gc6 (as run --implant)");
  auto gc6_dir = std::make_shared<std::string>();
  auto* gc6 = sub->add_option("--gc6", *gc6_dir,
                              "The Grand Challenge 6 'DM' implant, placed from DIR/DM.osim "
                              "(default: " KNEESIM_DEFAULT_SHARED_DIR "/implants/gc6-dm)")
                  ->expected(0, 1)
                  ->type_name("DIR");
  auto config = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  sub->add_option("--config", *config, "a model configuration (TOML): with a native patella, it is shown too");
  sub->add_option("--set", *sets,
                  "a parameter, KEY=VALUE (repeatable): patella.kind=native or native-resurfaced, or "
                  "patella.native.mesh=FILE, shows that native patella's facet angles and seat");
  sub->callback([gc6, gc6_dir, description, config, sets] {
    KneeParameters parameters;
    if (!config->empty()) ApplyConfigurationFile(*config, &parameters);
    for (const std::string& set : *sets) ApplyOverride(set, "--set", &parameters);
    if (gc6->count() > 0 && !description->empty())
      throw InputError("implant-info", "", "give either DESCRIPTION or --gc6 [DIR], not both");
    if (gc6->count() == 0 && description->empty())
      throw InputError("implant-info", "", "nothing to show: give DESCRIPTION (DIR/implant.toml) or --gc6 [DIR]");
    if (gc6->count() == 0) {
      ShowDescription(*description, parameters);
      return;
    }
    const std::filesystem::path dir =
        gc6_dir->empty()
            ? std::filesystem::path(KNEESIM_DEFAULT_SHARED_DIR) / "implants" / "gc6-dm"
            : std::filesystem::path(*gc6_dir);
    ShowGc6(dir, parameters);
  });
}

}  // namespace kneesim::app
