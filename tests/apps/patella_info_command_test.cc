// `kneesim patella-info` and the patella keys through the real binary: the facet
// angles printed for the parametric patella, the meshes it writes, and bad values
// refused with exit code 3 naming the key and the value (docs/bad-input.md, P rows).

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../test_support.h"
#include "kneesim/geometry/mesh_io.h"
#include "kneesim/geometry/mesh_validation.h"
#include "kneesim/implant/native_patella.h"
#include "kneesim/output/results_csv_reader.h"
#include "short_loads.h"

namespace kneesim {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

CliRun RunKneesim(const std::string& arguments, const fs::path& dir) {
  const fs::path log = dir / "kneesim.log";
  const std::string command =
      std::string("'") + KNEESIM_CLI_PATH + "' " + arguments + " > '" + log.string() + "' 2>&1 < /dev/null";
  const int status = std::system(command.c_str());
  CliRun run;
  if (WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  std::ifstream in(log, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  run.output = text.str();
  return run;
}

TEST_CASE("patella-info: the parametric patella's facet angles as set, and the resurfacing's meshes", "[apps]") {
  const fs::path dir = test::ProcessTempDir("patella-info");
  const CliRun run = RunKneesim(
      "patella-info --set patella.native.lateral_facet_angle_deg=17.5 --set patella.button.ml_offset_mm=-2.5 "
      "--write-meshes '" + (dir / "meshes").string() + "'",
      dir);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("lateral_facet_angle_deg: 17.500") &&
                             Catch::Contains("medial_facet_angle_deg:  27.000"));
  for (const char* name : {"native_patella.stl", "resected_patella.stl", "patellar_button.stl", "cut_surface.stl"}) {
    const TriangleMesh mesh = ReadMeshFile(dir / "meshes" / name, MeshReadOptions{});
    CHECK(mesh.triangle_count() > 0);
    if (std::string(name) != "cut_surface.stl") CHECK(ValidateMesh(mesh).closed);
  }
}

TEST_CASE("run with a native-resurfaced patella: its meshes in the results folder, closed", "[apps]") {
  const fs::path dir = test::ProcessTempDir("patella-run");
  // The knee bend's first samples.
  std::ifstream in(std::string(KNEESIM_SOURCE_DIR) + "/loads/knee_bend.csv");
  std::ofstream out(dir / "loads.csv");
  int data_lines = 0;
  for (std::string line; std::getline(in, line) && data_lines < 5;) {
    out << line << "\n";
    if (!line.empty() && line[0] != '#') ++data_lines;  // the header, then 4 samples
  }
  out.close();
  const CliRun run = RunKneesim("run --quiet --loads '" + (dir / "loads.csv").string() +
                                    "' --set patella.kind=native-resurfaced --out '" + (dir / "out").string() + "'",
                                dir);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  for (const char* name : {"resected_patella.stl", "patellar_button.stl"}) {
    const MeshReport report = ValidateMesh(ReadMeshFile(dir / "out" / "patella" / name, MeshReadOptions{}));
    CHECK(report.closed);
    CHECK(report.inconsistent_edge_count == 0);
  }
}

TEST_CASE("patella keys: bad values are refused with exit 3 naming the key and the value", "[apps]") {
  const fs::path dir = test::ProcessTempDir("patella-keys");
  struct Row {
    std::string arguments, expected_a, expected_b;
  };
  for (const Row& row : {
           Row{"patella-info --set patella.native.lateral_facet_angle_deg=60", "key patella.native.lateral_facet_angle_deg",
               "value 60 out of range"},
           Row{"patella-info --set patella.native.medial_facet_angle_deg=44 --set patella.native.thickness_mm=18",
               "patella.native.medial_facet_angle_deg", "value 44 makes the medial facet so steep"},
           Row{"patella-info --set patella.native.ridge_ml_offset_mm=5.5", "patella.native.ridge_ml_offset_mm",
               "value 5.5 puts the ridge"},
           Row{"run --set patella.kind=fused --quiet --out '" + (dir / "run").string() + "'", "patella.kind",
               "unknown patella 'fused'"},
           Row{"patella-info --lateral +w", "--lateral", "'+w'"},
       }) {
    const CliRun run = RunKneesim(row.arguments, dir);
    INFO(row.arguments << "\n" << run.output);
    CHECK(run.exit_code == 3);
    CHECK_THAT(run.output, Catch::Contains(row.expected_a) && Catch::Contains(row.expected_b));
  }
}

// The parametric native patella's mesh, as patella-info writes it, is the model's
// patella through patella.native.mesh: it differs from the parametric shape only by
// its file's float32 coordinates (about 4e-9 m) and its vertex order. The solve stops
// within 0.05 N on every force equation (solver.force_tolerance_N): against tendons of
// 500 N/mm and a cartilage foundation of about 10^3 N/mm over the patch, that leaves
// the patella's pose uncertain by about 1e-4 mm and 1e-3 deg. The tolerances below
// are ten times those, and the PF force's 0.5 N ten times the equation tolerance.
TEST_CASE("native patella from a mesh through the binary: the parametric patella's written mesh runs the same "
          "knee bend as the parametric patella",
          "[apps]") {
  const fs::path dir = test::ProcessTempDir("patella-mesh-run");
  const CliRun info = RunKneesim("patella-info --write-meshes '" + (dir / "meshes").string() + "'", dir);
  INFO(info.output);
  REQUIRE(info.exit_code == 0);
  // The written mesh read back by patella-info: the parametric patella's figures.
  const fs::path mesh = dir / "meshes" / "native_patella.stl";
  const CliRun back = RunKneesim("patella-info '" + mesh.string() + "'", dir);
  INFO(back.output);
  REQUIRE(back.exit_code == 0);
  CHECK_THAT(back.output, Catch::Contains("width_mm:        43.000") && Catch::Contains("height_mm:       34.000") &&
                              Catch::Contains("thickness_mm:    23.000") &&
                              Catch::Contains("lateral_facet_angle_deg: 23.000") &&
                              Catch::Contains("medial_facet_angle_deg:  27.000") &&
                              Catch::Contains("ridge_ml_offset_mm:      -1.700"));
  // Every 5th sample of the knee bend's first 1.5 s: 31 samples, 0 to 49 deg of flexion.
  std::vector<std::size_t> samples;
  for (std::size_t i = 0; i <= 150; i += 5) samples.push_back(i);
  const fs::path loads = test::WriteKneeBendSamples(dir / "loads.csv", samples);
  const auto run = [&](const std::string& name, const std::string& sets) {
    const CliRun r = RunKneesim("run --quiet --loads '" + loads.string() + "' --set patella.kind=native " + sets +
                                    " --out '" + (dir / name).string() + "'",
                                dir);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    return ReadResultsCsv(dir / name / "results.csv");
  };
  const ResultsTable parametric = run("parametric", "");
  const ResultsTable from_mesh = run("mesh", "--set 'patella.native.mesh=" + mesh.string() + "'");
  REQUIRE(from_mesh.rows.size() == samples.size());
  REQUIRE(parametric.rows.size() == samples.size());
  struct Column {
    const char* name;
    double tolerance;
  };
  double largest_pf = 0;
  for (const Column c : {Column{"pf_force_N", 0.5}, Column{"patella_shift_mm", 1e-3}, Column{"patella_tilt_deg", 1e-2},
                         Column{"patella_flexion_deg", 1e-2}, Column{"patella_spin_deg", 1e-2},
                         Column{"p_FP_x_mm", 1e-3}, Column{"p_FP_y_mm", 1e-3}, Column{"p_FP_z_mm", 1e-3},
                         Column{"pt_force_N", 0.5}}) {
    const std::size_t a = parametric.FindColumn(c.name), b = from_mesh.FindColumn(c.name);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      INFO(c.name << " at sample " << samples[i]);
      CHECK(std::abs(parametric.rows[i][a] - from_mesh.rows[i][b]) <= c.tolerance);
      if (std::string(c.name) == "pf_force_N") largest_pf = std::max(largest_pf, parametric.rows[i][a]);
    }
  }
  CHECK(largest_pf > 100);  // the patella is loaded: the comparison is not of zeros
}

TEST_CASE("native patella from a mesh: a resected, an open or a non-manifold mesh is refused with exit 3 naming "
          "the file",
          "[apps]") {
  const fs::path dir = test::ProcessTempDir("patella-mesh-bad");
  // An open mesh: the parametric patella's articular surface alone. A non-manifold
  // one: its body with a triangle written twice.
  const NativePatella native = GenerateNativePatella(NativePatellaParameters{}, 0.0);
  const fs::path open = dir / "articular_surface.stl";
  WriteStlFile(native.articular_surface_N, open, LengthUnit::kMillimetre, "test");
  TriangleMesh doubled = native.body_N;
  doubled.triangles.push_back(doubled.triangles.front());
  const fs::path non_manifold = dir / "doubled.stl";
  WriteStlFile(doubled, non_manifold, LengthUnit::kMillimetre, "test");
  struct Row {
    std::string arguments, expected_a, expected_b;
  };
  const std::string loads = test::WriteShortLoads(dir / "loads.csv", 2).string();
  for (const Row& row : {
           Row{"patella-info '" + open.string() + "'", open.string() + ": is not a closed surface", "boundary edges"},
           Row{"run --quiet --loads '" + loads + "' --set patella.kind=native --set 'patella.native.mesh=" +
                   non_manifold.string() + "' --out '" + (dir / "run").string() + "'",
               non_manifold.string() + ": is not a closed surface", "3 non-manifold edges"},
           Row{"patella-info '" + (dir / "missing.stl").string() + "'", (dir / "missing.stl").string(), ""},
           Row{"patella-info --set patella.native.mesh_side=up", "patella.native.mesh_side", "'up'"},
       }) {
    const CliRun run = RunKneesim(row.arguments, dir);
    INFO(row.arguments << "\n" << run.output);
    CHECK(run.exit_code == 3);
    CHECK_THAT(run.output, Catch::Contains(row.expected_a) && Catch::Contains(row.expected_b));
  }
}

TEST_CASE("native patella from a mesh: the gc6-dm resected patella is refused by patella-info and run", "[apps][gc6]") {
  KNEESIM_REQUIRE_GC6_OR_SKIP();
  const fs::path dir = test::ProcessTempDir("patella-mesh-gc6");
  const std::string bone = (test::Gc6Dir() / "patella_bone.stl").lexically_normal().string();
  const std::string loads = test::WriteShortLoads(dir / "loads.csv", 2).string();
  for (const std::string& arguments :
       {"patella-info '" + bone + "' --unit m --lateral +z --anterior +x",
        "run --quiet --loads '" + loads + "' --set patella.kind=native-resurfaced --set 'patella.native.mesh=" + bone +
            "' --set patella.native.mesh_unit=m --set patella.native.mesh_lateral_axis=+z "
            "--set patella.native.mesh_anterior_axis=+x --out '" + (dir / "run").string() + "'"}) {
    const CliRun run = RunKneesim(arguments, dir);
    INFO(arguments << "\n" << run.output);
    CHECK(run.exit_code == 3);
    CHECK_THAT(run.output, Catch::Contains(bone + ": no articular ridge found: the posterior surface is planar within") &&
                               Catch::Contains("a resected patella cannot be a native one"));
    CHECK_THAT(run.output, !Catch::Contains("lateral_facet_angle_deg"));
  }
}

TEST_CASE("implant-info with a native patella prints its facet angles and its seat", "[apps]") {
  const fs::path dir = test::ProcessTempDir("implant-info-native");
  const CliRun native = RunKneesim(
      "implant-info kneesim-uc-size4 --set patella.kind=native-resurfaced --set patella.native.medial_facet_angle_deg=31",
      dir);
  INFO(native.output);
  CHECK(native.exit_code == 0);  // the built-in implant passes its placement checks
  CHECK_THAT(native.output, Catch::Contains("parametric native patella") &&
                                Catch::Contains("lateral_facet_angle_deg: 23.000") &&
                                Catch::Contains("medial_facet_angle_deg:  31.000") &&
                                Catch::Contains("seated on the trochlea") &&
                                Catch::Contains("resurfaced (patella.kind = native-resurfaced): button 8.500 mm thick"));
  // A native mesh (with the implant's own patella running): its own angles, from the file.
  NativePatellaParameters p;
  p.lateral_facet_angle_deg = 17;
  const fs::path mesh = dir / "native_17.stl";
  WriteStlFile(GenerateNativePatella(p, 0.0).body_N, mesh, LengthUnit::kMillimetre, "test");
  const CliRun from_mesh = RunKneesim("implant-info kneesim-uc-size4 --set 'patella.native.mesh=" + mesh.string() + "'", dir);
  INFO(from_mesh.output);
  CHECK(from_mesh.exit_code == 0);
  CHECK_THAT(from_mesh.output, Catch::Contains("native patella from the mesh " + mesh.string()) &&
                                   Catch::Contains("lateral_facet_angle_deg: 17.000") &&
                                   Catch::Contains("medial_facet_angle_deg:  27.000") &&
                                   Catch::Contains("ridge_ml_offset_mm:      -1.700"));
}

}  // namespace
}  // namespace kneesim
