// kneesim export RESULTS_DIR [--format opensim] [--out DIR]: a finished results
// folder as files for other tools. opensim writes kinematics.mot (the OpenSim-JAM
// knee coordinates) and forces.sto into RESULTS_DIR/opensim/ by default
// (docs/opensim-export.md). calculix --sample N --out FILE.inp writes the CalculiX
// deck of the tibio-femoral contact at sample N's solved pose, the deck that
// `kneesim fe-check --sample N` runs (docs/fe-reference.md), for ccx by hand.

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "option_checks.h"
#include "kneesim/common/error.h"
#include "kneesim/common/input_file.h"
#include "kneesim/common/units.h"
#include "kneesim/fe/calculix_deck.h"
#include "kneesim/fe/knee_pose_check.h"
#include "kneesim/fe/patellofemoral_pose_check.h"
#include "knee_pose_sample.h"
#include "kneesim/output/opensim_export.h"
#include "kneesim/output/results_csv_reader.h"

namespace kneesim::app {
namespace {

struct ExportOptions {
  std::string results_dir;
  std::string format = "opensim";
  std::string out;  // empty: RESULTS_DIR/opensim; calculix: the deck's file (required)
  // --format calculix: the deck's sample and FE options (fe-check --sample's defaults).
  int sample = -1;
  double element_size_mm = 1.5;
  double smoothing_mm = 0.4;
  double penalty_N_per_mm3 = 1e4;
  bool elastoplastic = false;
  bool patellofemoral = false;  // calculix: the button against the femur (fe-check --patellofemoral's deck)
};

// Warns when summary.json says the run stopped early: the export then covers only
// the samples that were solved.
void WarnIfIncomplete(const std::filesystem::path& dir) {
  CheckInputFile(dir / "summary.json", kMaxResultsFileBytes, "run summary");
  std::ifstream in(dir / "summary.json");
  if (!in) return;
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (summary.is_object() && summary.contains("complete") && summary["complete"] == false) {
    std::cerr << "kneesim: warning: " << (dir / "summary.json").string()
              << " says the run is incomplete; exporting the samples that were solved\n";
  }
}

// The FE deck of one sample's pose (the deck fe-check --sample runs).
void ExportCalculix(const ExportOptions& o) {
  if (o.sample < 0) throw InputError("export --format calculix", "--sample", "is required (the sample whose pose to write)");
  if (o.out.empty()) throw InputError("export --format calculix", "--out", "is required (the deck's file, e.g. knee.inp)");
  const KneePoseSample sample = LoadKneePoseSample(o.results_dir, o.sample);
  const fe::KneePoseOptions fo =
      MakeKneePoseOptions(sample.parameters, o.element_size_mm, o.smoothing_mm, o.penalty_N_per_mm3, o.elastoplastic);
  const std::filesystem::path out(o.out);
  const std::string run_it = std::string("  run it with: cd ") +
                             (out.has_parent_path() ? out.parent_path().string() : std::string(".")) +
                             " && OMP_NUM_THREADS=1 ccx -i " + out.stem().string() + "\n";
  if (o.patellofemoral) {
    const fe::PatellofemoralPoseInput in =
        fe::MakePatellofemoralPoseInput(sample.implant, sample.parameters, sample.table, sample.row);
    fe::CalculixDeck deck = fe::BuildPatellofemoralDeck(in, fo, nullptr);
    deck.title += "; kneesim export of sample " + std::to_string(o.sample) + " of " + o.results_dir;
    if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
    fe::WriteCalculixDeck(deck, out);
    std::cout << "kneesim export: the patello-femoral CalculiX deck of sample " << o.sample << " (flexion "
              << sample.At("flexion_deg") << " deg, axial contact force " << in.force_z_N << " N, "
              << sample.implant_name << ")\n  " << out.string() << "  (" << deck.ElementCount() << " elements, "
              << deck.nodes.size() << " nodes; mm, N, MPa; frame Q of the button: z along its axis towards the "
              << "femur; " << (o.elastoplastic ? "elastoplastic" : "linear elastic")
              << " polyethylene)\n  sets: BASE (the button's back, fixed), FEMUR and FEMURREF (the rigid femur, "
                 "loaded along z at FEMURREF), BUTTONMED/BUTTONLAT (the button's x < 0 and x >= 0 sides), "
                 "FEMURPFMED/FEMURPFLAT; contact pairs CPFMED/CPFLAT between BUTMED/BUTLAT (slave) and "
                 "FEMPFMED/FEMPFLAT\n"
              << run_it;
    return;
  }
  fe::KneePoseLayout layout;
  fe::CalculixDeck deck = fe::BuildKneePoseDeck(sample.input, fo, &layout);
  deck.title += "; kneesim export of sample " + std::to_string(o.sample) + " of " + o.results_dir;
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  fe::WriteCalculixDeck(deck, out);
  std::cout << "kneesim export: the CalculiX deck of sample " << o.sample << " (flexion " << sample.At("flexion_deg")
            << " deg, contact force z " << sample.input.force_z_N << " N, " << sample.implant_name << ")\n  "
            << out.string() << "  (" << deck.ElementCount() << " elements, " << deck.nodes.size()
            << " nodes; mm, N, MPa; " << (o.elastoplastic ? "elastoplastic" : "linear elastic")
            << " polyethylene)\n  sets: BASE (fixed), FEMUR and FEMURREF (the rigid femur, loaded along z at "
               "FEMURREF), INSERTMED/INSERTLAT, FEMURMED/FEMURLAT; contact pairs CMED/CLAT between "
               "INSMED/INSLAT (slave) and FEMMED/FEMLAT\n"
            << run_it;
}

void Export(const ExportOptions& o) {
  if (o.format == "calculix") {
    ExportCalculix(o);
    return;
  }
  if (o.sample >= 0) throw InputError("export --format opensim", "--sample", "applies to --format calculix only");
  if (o.patellofemoral)
    throw InputError("export --format opensim", "--patellofemoral", "applies to --format calculix only");
  const std::filesystem::path dir = o.results_dir;
  if (!std::filesystem::is_directory(dir))
    throw InputError(o.results_dir, "", "is not a folder (expected a results folder written by kneesim run)");
  const std::filesystem::path csv = dir / "results.csv";
  if (!std::filesystem::exists(csv))
    throw InputError(csv.string(), "", "not found: RESULTS_DIR must hold the results.csv of a kneesim run");
  WarnIfIncomplete(dir);
  const ResultsTable table = ReadResultsCsv(csv);
  const std::filesystem::path out = o.out.empty() ? dir / "opensim" : std::filesystem::path(o.out);
  const OpenSimExportFiles files = WriteOpenSimExport(table, out);
  std::cout << "kneesim export: " << table.rows.size() << " samples of " << csv.string() << "\n"
            << "  " << files.kinematics.string() << "  (knee_r and pf_r coordinates, deg and m)\n"
            << "  " << files.forces.string() << "  (contact forces and moments, tendon and ligament forces)\n";
}

}  // namespace

void AddExportCommand(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Write a results folder in another tool's format. --format opensim: kinematics.mot with "
      "the OpenSim-JAM (lenhart2015) knee coordinates knee_flex_r ... pf_tz_r in OpenSim axes "
      "(degrees, meters) and forces.sto (contact, tendon and ligament forces, N and N m); see "
      "docs/opensim-export.md. --format calculix --sample N --out FILE.inp: the CalculiX deck of the "
      "tibio-femoral contact at sample N's solved pose (the deck of fe-check --sample; with --patellofemoral "
      "the patello-femoral one; "
      "docs/fe-reference.md).");
  cmd->add_option("results_dir", options->results_dir, "results folder of kneesim run (holds results.csv)")
      ->required();
  cmd->add_option("--format", options->format, "output format (default opensim)")
      ->check(CLI::IsMember({"opensim", "calculix"}));
  cmd->add_option("--out", options->out,
                  "opensim: output folder (default RESULTS_DIR/opensim); calculix: the deck's file (required)");
  cmd->add_option("--sample", options->sample, "calculix: the sample whose pose the deck holds")
      ->check(WholeNumberAtLeast(0));
  cmd->add_option("--element-size-mm", options->element_size_mm, "calculix: element size over the contact, mm")
      ->capture_default_str();
  cmd->add_option("--smoothing-mm", options->smoothing_mm,
                  "calculix: spacing of the 3 x 3 smoothing stencil of the surface heights, mm (0: none)")
      ->capture_default_str();
  cmd->add_option("--penalty-N-per-mm3", options->penalty_N_per_mm3, "calculix: contact penalty K of p = K g, N/mm^3")
      ->capture_default_str();
  cmd->add_flag("--elastoplastic", options->elastoplastic,
                "calculix: elastoplastic polyethylene (the run's yield pressure and hardening ratio)");
  cmd->add_flag("--patellofemoral", options->patellofemoral,
                "calculix: the patello-femoral deck (the button against the femoral component, fe-check "
                "--patellofemoral's) instead of the tibio-femoral one");
  cmd->callback([options] { Export(*options); });
}

}  // namespace kneesim::app
