// `kneesim plot DIR [--python PROGRAM]`: figures (PNG and SVG in DIR/figures) and a
// Markdown report (DIR/report.md) of a run's results folder or a sweep folder.
//
// The drawing is done by plot/kneesim_plot.py (matplotlib, numpy) under DataDir(),
// started as `PYTHON SCRIPT DIR` with fork/exec, no shell, so any path works. PYTHON is
// --python, else $KNEESIM_PYTHON, else tools/setup.sh's DataDir()/.venv when it exists,
// else `python3` on PATH and then /usr/bin/python3 (the Debian interpreter that
// python3-matplotlib installs into, when PATH finds another one without matplotlib). Exit codes: 0 written; 3 bad input (a missing folder or file,
// named); 7 python3 or matplotlib missing; 5 the script failed otherwise.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "kneesim/common/error.h"
#include "resources.h"

namespace kneesim::app {
namespace {

namespace fs = std::filesystem;

// plot/kneesim_plot.py's exit codes.
constexpr int kScriptBadInput = 2;
constexpr int kScriptMissingModule = 3;

struct PlotOptions {
  std::string dir;
  std::string python;
};

// What became of one child process.
struct ChildOutcome {
  int exec_errno = 0;   // non-zero: the program could not be started (errno of execvp)
  int exit_code = -1;   // its exit status when it exited
  int signal = 0;       // the signal that ended it, or 0
};

// Runs args[0] (looked up on PATH when it has no slash) with args, without a shell, and
// waits for it. A close-on-exec pipe carries execvp's errno back, so a missing program is
// told apart from a program that exits non-zero.
ChildOutcome RunProgram(const std::vector<std::string>& args) {
  int status_pipe[2];
  if (pipe2(status_pipe, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("kneesim plot: pipe2 failed: ") + std::strerror(errno));
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = fork();
  if (pid < 0) {
    close(status_pipe[0]);
    close(status_pipe[1]);
    throw std::runtime_error(std::string("kneesim plot: fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    close(status_pipe[0]);
    setenv("KNEESIM_PLOT_CALLER", "kneesim", 1);  // the script then leaves the last word to us
    execvp(argv[0], argv.data());
    const int error = errno;
    [[maybe_unused]] ssize_t written = write(status_pipe[1], &error, sizeof error);
    _exit(127);
  }
  close(status_pipe[1]);
  ChildOutcome outcome;
  int exec_errno = 0;
  ssize_t n;
  do {
    n = read(status_pipe[0], &exec_errno, sizeof exec_errno);
  } while (n < 0 && errno == EINTR);
  close(status_pipe[0]);
  if (n == ssize_t(sizeof exec_errno)) outcome.exec_errno = exec_errno;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("kneesim plot: waitpid failed: ") + std::strerror(errno));
  }
  if (WIFEXITED(status)) outcome.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
  return outcome;
}

// Names the missing file when `dir` is neither a run's results folder nor a sweep's.
void CheckResultsFolder(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir.string(), "", "no such results folder");
  const bool run = fs::exists(dir / "results.csv") || fs::exists(dir / "summary.json");
  if (run) {
    for (const char* name : {"results.csv", "summary.json"})
      if (!fs::is_regular_file(dir / name))
        throw InputError((dir / name).string(), "",
                         "missing: a run's results folder has results.csv and summary.json");
    return;
  }
  if (!fs::is_regular_file(dir / "summary.csv"))
    throw InputError((dir / "results.csv").string(), "",
                     "missing: the folder is neither a run's results folder (results.csv, summary.json) "
                     "nor a sweep folder (summary.csv, cases/)");
}

std::vector<std::string> PythonCandidates(const std::string& python) {
  if (!python.empty()) return {python};
  if (const char* env = std::getenv("KNEESIM_PYTHON"); env && *env) return {env};
  std::vector<std::string> candidates;
  // tools/setup.sh's environment (Debian's packages plus SALib from PyPI), when there.
  const fs::path venv = DataDir() / ".venv" / "bin" / "python3";
  if (fs::exists(venv)) candidates.push_back(venv.string());
  candidates.push_back("python3");
  candidates.push_back("/usr/bin/python3");
  return candidates;
}

}  // namespace

// Runs plot/SCRIPT ARGS... with the first interpreter that has the modules (see the top).
void RunPythonScript(const PythonScript& run) {
  const fs::path script = DataDir() / "plot" / run.script;
  if (!fs::is_regular_file(script))
    throw InputError(script.string(), "",
                     "the script is missing: set KNEESIM_DATA_DIR to the folder that holds plot/ "
                     "(the source tree, or PREFIX/share/kneesim when installed)");

  std::string tried;
  bool module_missing = false;
  for (const std::string& interpreter : PythonCandidates(run.python)) {
    std::vector<std::string> command = {interpreter, script.string()};
    command.insert(command.end(), run.arguments.begin(), run.arguments.end());
    const ChildOutcome c = RunProgram(command);
    tried += (tried.empty() ? "" : ", ") + interpreter;
    if (c.exec_errno != 0) continue;  // not installed: try the next interpreter
    if (c.exit_code == kScriptMissingModule) {
      module_missing = true;  // the script said which module; try the next interpreter
      continue;
    }
    if (c.exit_code == 0) return;
    if (c.exit_code == kScriptBadInput) throw CommandExit{kExitInput};  // the script named the file
    std::cerr << "kneesim: error: " << interpreter << " " << script.string() << " failed ("
              << (c.signal ? "signal " + std::to_string(c.signal) : "exit code " + std::to_string(c.exit_code))
              << "); its messages are above\n";
    throw CommandExit{kExitInternal};
  }
  if (module_missing)
    std::cerr << "kneesim: error: no Python with " << run.modules << " (tried " << tried << "): " << run.install_hint
              << ", or name an interpreter with --python or $KNEESIM_PYTHON\n";
  else
    std::cerr << "kneesim: error: cannot start Python (tried " << tried << "): install python3 and "
              << run.modules << ", or name an interpreter with --python or $KNEESIM_PYTHON\n";
  throw CommandExit{kExitMissingTool};
}

namespace {

// Runs plot/SCRIPT DIR and names the report it wrote.
void RunScript(const std::string& script_name, const fs::path& dir, const std::string& python) {
  RunPythonScript({script_name, {dir.string()}, python, "matplotlib and numpy",
                   "install python3-matplotlib and python3-numpy"});
  std::cout << "report: " << (dir / "report.md").string() << "\n";
}

void Plot(const PlotOptions& o) {
  CheckResultsFolder(o.dir);
  RunScript("kneesim_plot.py", o.dir, o.python);
}

}  // namespace

void PlotFolder(const std::string& dir) { Plot(PlotOptions{dir, ""}); }

void RunPlotScript(const std::string& script, const std::string& dir, const std::string& python) {
  RunScript(script, dir, python);
}

void AddPlotCommand(CLI::App& app) {
  auto options = std::make_shared<PlotOptions>();
  CLI::App* plot = app.add_subcommand(
      "plot", "Figures (DIR/figures/*.png, *.svg) and a Markdown report (DIR/report.md) of a run's results "
              "folder or a sweep folder, drawn with matplotlib.");
  plot->add_option("dir", options->dir, "results folder of `kneesim run` or folder of `kneesim sweep`")
      ->required();
  plot->add_option("--python", options->python,
                   "Python interpreter with matplotlib and numpy (default $KNEESIM_PYTHON, else python3, "
                   "then /usr/bin/python3)");
  plot->callback([options] { Plot(*options); });
}

}  // namespace kneesim::app
