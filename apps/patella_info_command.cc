// kneesim patella-info: the patellar frame, size and facet angles of a patella mesh
// (Sauer et al. 2022's four-plane method, docs/patella.md) with what the model
// extracts from it as a native patella, or of the parametric native patella; with
// --write-meshes, the native patella and its resurfacing on an implant as STL files.

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "kneesim/common/error.h"
#include "kneesim/common/units.h"
#include "kneesim/config/configuration.h"
#include "kneesim/geometry/mesh_io.h"
#include "kneesim/implant/patellar_facet_angle.h"
#include "kneesim/implant/patellar_resurfacing.h"
#include "kneesim/model/knee_parameters.h"
#include "native_patella_report.h"
#include "resources.h"

namespace kneesim::app {
namespace {

constexpr double kMm = units::kMillimetre;

struct PatellaInfoOptions {
  std::string file;
  std::string unit = "mm";
  std::string lateral = "+x", anterior = "+y", side = "right";
  std::vector<std::string> sets;
  std::string implant = "kneesim-uc-size4";
  std::string write_meshes;
};

void WriteMeshes(const PatellaInfoOptions& o, const KneeParameters& parameters) {
  std::vector<InputFile> inputs;
  const ImplantDescription implant = ResolveImplant(o.implant, &inputs);
  const PatellaParameters& p = parameters.patella;
  const PatellarResurfacing r = ResurfaceNativePatella(implant, p.native, p.button_ml_offset, p.button_pd_offset);
  const ImplantDescription native = MakeNativePatellaImplant(implant, p.native);
  const std::filesystem::path dir(o.write_meshes);
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw InputError(dir.string(), "", "cannot create the folder: " + error.message());
  const auto write = [&](const TriangleMesh& mesh, const std::string& name, const std::string& what) {
    WriteStlFile(mesh, dir / name, LengthUnit::kMillimetre, "kneesim " + what + ", G, mm");
    std::cout << "  " << (dir / name).string() << ": " << what << "\n";
  };
  std::cout << "meshes (knee frame G at full extension, mm):\n";
  write(native.patellar_button.body_G, "native_patella.stl", "native patella, seated (patella.kind = native)");
  write(r.native_body_G, "native_patella_before_cut.stl", "native patella where it was cut");
  write(r.cut_surface_G, "cut_surface.stl", "the resection's cut face, where it was cut");
  write(r.implant.patella_bone.body_G, "resected_patella.stl", "resected patella, seated (native-resurfaced)");
  write(r.implant.patellar_button.body_G, "patellar_button.stl", "button on the cut, seated (native-resurfaced)");
  std::cout << std::fixed << std::setprecision(3) << "button_thickness_mm:   " << r.button_thickness / kMm << "\n"
            << "bone_removed_mm:       " << r.bone_removed / kMm << "\n"
            << "cut_y_mm:              " << r.cut_y / kMm << "\n"
            << "cut_centroid_mm:       [" << r.cut_centroid_G.x() / kMm << ", " << r.cut_centroid_G.y() / kMm << ", "
            << r.cut_centroid_G.z() / kMm << "]\n"
            << "button_axis_mm:        [" << r.button_axis_point_G.x() / kMm << ", " << r.button_axis_point_G.y() / kMm
            << ", " << r.button_axis_point_G.z() / kMm << "]\n"
            << "seat_shift_y_mm:       " << r.seat_shift_y / kMm << "\n";
}

void RunPatellaInfo(const PatellaInfoOptions& o) {
  KneeParameters parameters;
  for (const std::string& set : o.sets) ApplyOverride(set, "--set", &parameters);
  NativePatellaParameters& p = parameters.patella.native;
  const Vector3 lateral = ParseSignedAxis(o.lateral, "--lateral", "");
  const Vector3 anterior = ParseSignedAxis(o.anterior, "--anterior", "");
  if (o.side != "right" && o.side != "left")
    throw InputError("--side", "", "expected right or left, got '" + o.side + "'");
  if (!o.file.empty()) {
    // MESH is patella.native.mesh with --unit, --lateral, --anterior and --side.
    p.mesh_path = o.file;
    p.mesh_unit = ParseLengthUnit(o.unit, "--unit", "");
    p.mesh_lateral_M = lateral;
    p.mesh_anterior_M = anterior;
    p.mesh_left_knee = o.side == "left";
    std::cout << "file:            " << o.file << "\n";
  }
  PrintNativePatella(p);
  if (!o.write_meshes.empty()) WriteMeshes(o, parameters);
}

}  // namespace

void AddPatellaInfoCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "patella-info",
      "Patellar frame, size and facet angles of a patella mesh (four planes orthogonal to the sagittal plane, "
      "averaged: Sauer et al. 2022), with the ridge, poles and contact patch the model extracts from it (a closed "
      "native patella; a resected one is refused), or with no MESH of the parametric native patella (--set "
      "patella.native.*). "
      "--write-meshes DIR: the native patella (MESH's, or the parametric), its cut and the resurfaced patella on "
      "--implant as STL (mm, knee frame). Exit code 3: unreadable mesh or bad option.");
  auto o = std::make_shared<PatellaInfoOptions>();
  command->add_option("MESH", o->file, "patella mesh (.stl, .obj, .ply); none: the parametric native patella");
  command->add_option("--unit", o->unit, "length unit of the mesh's coordinates: mm or m")->capture_default_str();
  command->add_option("--lateral", o->lateral, "the mesh's approximate lateral axis (+x, -x, ..., +z)")
      ->capture_default_str();
  command->add_option("--anterior", o->anterior, "the mesh's approximate anterior axis")->capture_default_str();
  command->add_option("--side", o->side, "the mesh is a right or a left patella (a left one is mirrored)")
      ->capture_default_str();
  command->add_option("--set", o->sets, "a parameter, KEY=VALUE (patella.native.*, patella.button.*; repeatable)");
  command->add_option("--implant", o->implant, "implant whose button --write-meshes resurfaces with")
      ->capture_default_str();
  command->add_option("--write-meshes", o->write_meshes,
                      "write native_patella.stl, cut_surface.stl, resected_patella.stl, patellar_button.stl... here");
  command->callback([o] { RunPatellaInfo(*o); });
}

}  // namespace kneesim::app
