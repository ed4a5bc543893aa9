// kneesim: command-line entry point. Registers the subcommands and turns the
// library's exceptions into exit codes; the library itself never exits.

#include <iostream>
#include <string>

#include "commands.h"
#include "kneesim/common/error.h"

int main(int argc, char** argv) {
  using namespace kneesim::app;
  CLI::App app{
      "kneesim " KNEESIM_VERSION
      ": simulates a total knee replacement through a whole activity cycle "
      "(knee bend, sit down, stand up) driven by standardized in-vivo tibial loads."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(KNEESIM_VERSION));
  AddRunCommand(app);
  AddSweepCommand(app);
  AddSensitivityCommand(app);
  AddStudyCommand(app);
  AddParametersCommand(app);
  AddMeshInfoCommand(app);
  AddLoadsCheckCommand(app);
  AddLoadsCommand(app);
  AddImplantCommand(app);
  AddImplantInfoCommand(app);
  AddPatellaInfoCommand(app);
  AddConvertCommand(app);
  AddPlotCommand(app);
  AddExportCommand(app);
  AddFeCheckCommand(app);
  // An unknown subcommand would only be reported as "A subcommand is required"; name it.
  if (argc > 1 && argv[1][0] != '-') {
    const std::string name = argv[1];
    std::string known;
    bool found = false;
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      found = found || sub->check_name(name);
      known += (known.empty() ? "" : ", ") + sub->get_name();
    }
    if (!found) {
      std::cerr << "kneesim: error: unknown command '" << name << "' (commands: " << known
                << "; kneesim --help describes them)\n";
      return kExitUsage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  } catch (const CommandExit& e) {
    return e.code;
  } catch (const kneesim::InputError& e) {
    std::cerr << "kneesim: error: " << e.what() << "\n";
    return kExitInput;
  } catch (const kneesim::NumericalError& e) {
    std::cerr << "kneesim: numerical failure: " << e.what() << "\n";
    return kExitNumerical;
  } catch (const std::exception& e) {
    std::cerr << "kneesim: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitOk;
}
