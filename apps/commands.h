#pragma once
// Subcommands of the kneesim command line. Each Add...Command registers one
// subcommand on `app`; its callback throws on error, and main() maps exceptions to
// exit codes (see kExitCode... in main.cc).

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace kneesim::app {

// Exit codes of the command line.
inline constexpr int kExitOk = 0;
inline constexpr int kExitUsage = 2;          ///< bad command line
inline constexpr int kExitInput = 3;          ///< bad input file or configuration
inline constexpr int kExitNumerical = 4;      ///< a sample did not converge
inline constexpr int kExitInternal = 5;       ///< anything else
inline constexpr int kExitProblemsFound = 6;  ///< a check command found problems
inline constexpr int kExitMissingTool = 7;    ///< a program it needs (python3, matplotlib) is missing
/// `run --strict` / `sweep --strict`: a plausibility check flagged a sample (the run
/// stopped there; workflow/plausibility_check.h)
inline constexpr int kExitImplausible = 8;

/// Thrown by a command that finished but must exit with a non-zero code.
struct CommandExit {
  int code;
};

/// `kneesim run`: one activity cycle into a results folder (apps/run_command.cc).
void AddRunCommand(CLI::App& app);
/// `kneesim sweep`: parameter sweeps and their merge (apps/sweep_command.cc).
void AddSweepCommand(CLI::App& app);
struct RunOptions;
/// `kneesim sweep --cases CASES_CSV --slurm-array TASKS` with `run`'s options and the
/// sbatch options: writes RUN.out/slurm/ (apps/sweep_command.cc).
void WriteSweepSlurmArray(const RunOptions& run, const std::string& cases_csv, int tasks,
                          const std::vector<std::string>& sbatch_options);
/// `kneesim parameters`: all model parameters as a configuration file.
void AddParametersCommand(CLI::App& app);
/// `kneesim mesh-info FILE [--unit mm|m]`: mesh statistics and problems.
void AddMeshInfoCommand(CLI::App& app);
/// `kneesim loads-check FILE`: reads a load file and prints what was read.
void AddLoadsCheckCommand(CLI::App& app);
/// `kneesim loads generate`: writes the reconstructed activity cycles.
void AddLoadsCommand(CLI::App& app);
/// `kneesim implant generate ...` (apps/implant_command.cc).
void AddImplantCommand(CLI::App& app);
/// `kneesim implant-info`: placement, landmarks and contact checks of an implant.
void AddImplantInfoCommand(CLI::App& app);
/// `kneesim patella-info [MESH]`: patellar frame and facet angles (apps/patella_info_command.cc).
void AddPatellaInfoCommand(CLI::App& app);
/// `kneesim convert`: kinematic conventions (apps/convert_command.cc).
void AddConvertCommand(CLI::App& app);
/// `kneesim plot DIR`: figures and report.md of a results or sweep folder (apps/plot_command.cc).
void AddPlotCommand(CLI::App& app);
/// `kneesim plot DIR` as a function (kneesim run --plot); throws CommandExit as the command does.
void PlotFolder(const std::string& dir);
/// Runs plot/SCRIPT DIR as `kneesim plot` runs plot/kneesim_plot.py (the same choice of
/// interpreter: `python`, else $KNEESIM_PYTHON, python3, /usr/bin/python3); throws
/// CommandExit with 7 when no Python with matplotlib is found, 3 or 5 when it fails.
void RunPlotScript(const std::string& script, const std::string& dir, const std::string& python);
/// A script under plot/ and how to run it (RunPythonScript).
struct PythonScript {
  std::string script;                  ///< file name under DataDir()/plot
  std::vector<std::string> arguments;  ///< after the script's path
  std::string python;                  ///< --python, or "" for the default choice
  std::string modules;                 ///< what it needs, for the error: "SALib, numpy and matplotlib"
  std::string install_hint;            ///< how to get them: "run bash tools/setup.sh"
};
/// Runs a plot/ script with the first interpreter that has its modules (--python, else
/// $KNEESIM_PYTHON, else tools/setup.sh's DataDir()/.venv, python3, /usr/bin/python3);
/// the script exits 3 when a module is missing, 2 for bad input it named. Throws
/// CommandExit with 7 when no interpreter has the modules, 3 or 5 when it fails.
void RunPythonScript(const PythonScript& run);
/// `kneesim sensitivity`: Morris screening and Sobol' indices over a sweep (apps/sensitivity_command.cc).
void AddSensitivityCommand(CLI::App& app);
/// `kneesim study FILE.toml --out DIR`: a paired study over a cohort (apps/study_command.cc).
void AddStudyCommand(CLI::App& app);
/// `kneesim export RESULTS_DIR`: a results folder as OpenSim files (apps/export_command.cc).
void AddExportCommand(CLI::App& app);
/// `kneesim fe-check --hertz`: finite-element reference checks with CalculiX (apps/fe_check_command.cc).
void AddFeCheckCommand(CLI::App& app);

}  // namespace kneesim::app
