// `kneesim export --format calculix --sample N RESULTS_DIR --out FILE.inp`, run as the
// user runs it (docs/fe-reference.md, "The knee pose"): the deck of a sample's pose
// is written with the sets and pairs the docs name, and it is the deck fe-check
// runs. No ccx needed.

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../test_support.h"

namespace kneesim {
namespace {

namespace fs = std::filesystem;

struct Run {
  int exit_code = -1;
  std::string out, err;
};

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Run RunCli(const fs::path& dir, const std::string& args) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string("\"") + KNEESIM_CLI_PATH + "\" " + args + " >\"" + out.string() + "\" 2>\"" +
                          err.string() + "\"";
  const int status = std::system(cmd.c_str());
  Run r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(out);
  r.err = ReadText(err);
  return r;
}

// How many lines of `text` start with `prefix`.
int CountLines(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) ++n;
  return n;
}

}  // namespace

TEST_CASE("export --format calculix writes the deck of a sample's pose with its named sets", "[apps][fe]") {
  const fs::path dir = test::ProcessTempDir("kneesim_export_calculix_test_");
  // The first two samples of the knee bend (31 header and comment lines).
  const fs::path loads = dir / "knee_bend_first2.csv";
  {
    std::ifstream in(fs::path(KNEESIM_SOURCE_DIR) / "loads" / "knee_bend.csv");
    std::ofstream out(loads);
    std::string line;
    for (int i = 0; i < 33 && std::getline(in, line); ++i) out << line << "\n";
  }
  const fs::path run = dir / "run";
  REQUIRE(RunCli(dir, "run --quiet --loads \"" + loads.string() + "\" --out \"" + run.string() + "\"").exit_code == 0);

  const fs::path deck = dir / "deck" / "knee1.inp";
  const Run r = RunCli(dir, "export \"" + run.string() + "\" --format calculix --sample 1 --element-size-mm 2 --out \"" +
                                deck.string() + "\"");
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  REQUIRE(fs::exists(deck));
  const std::string text = ReadText(deck);
  // The sets and pairs docs/fe-reference.md names, each once.
  for (const char* heading :
       {"*NSET, NSET=BASE", "*NSET, NSET=FEMUR\n", "*NSET, NSET=FEMURREF", "*SURFACE, NAME=INSMED", "*SURFACE, NAME=INSLAT",
        "*SURFACE, NAME=FEMMED", "*SURFACE, NAME=FEMLAT", "*CONTACT PAIR, INTERACTION=CMED",
        "*CONTACT PAIR, INTERACTION=CLAT", "*SOLID SECTION, ELSET=INSERTMED, MATERIAL=PE",
        "*SOLID SECTION, ELSET=INSERTLAT, MATERIAL=PE", "*CLOAD", "*END STEP"}) {
    INFO(heading);
    std::size_t count = 0;
    for (std::size_t at = text.find(heading); at != std::string::npos; at = text.find(heading, at + 1)) ++count;
    CHECK(count == 1);
  }
  // A linear elastic deck by default: no *PLASTIC; one complete step.
  CHECK(text.find("*PLASTIC") == std::string::npos);
  CHECK(CountLines(text, "*STEP") == 1);
  CHECK(r.out.find("ccx -i knee1") != std::string::npos);

  // --elastoplastic adds the plastic table; --sample is required.
  const fs::path ep = dir / "deck" / "knee1_ep.inp";
  REQUIRE(RunCli(dir, "export \"" + run.string() + "\" --format calculix --sample 1 --element-size-mm 2 --elastoplastic --out \"" +
                          ep.string() + "\"")
              .exit_code == 0);
  CHECK(CountLines(ReadText(ep), "*PLASTIC") == 1);
  const Run missing = RunCli(dir, "export \"" + run.string() + "\" --format calculix --out \"" + deck.string() + "\"");
  CHECK(missing.exit_code == 3);
  CHECK(missing.err.find("--sample") != std::string::npos);
  const Run absent = RunCli(dir, "export \"" + run.string() + "\" --format calculix --sample 7 --out \"" + deck.string() + "\"");
  CHECK(absent.exit_code == 3);
  CHECK(absent.err.find("results.csv") != std::string::npos);
  CHECK(absent.err.find("sample 7") != std::string::npos);
}

TEST_CASE("export --format calculix --patellofemoral writes the button's deck with its named sets", "[apps][fe]") {
  const fs::path dir = test::ProcessTempDir("kneesim_export_calculix_pf_test_");
  // The knee bend to 60 deg (sample 172; 31 header and comment lines), where the
  // button carries 1.7 kN on both sides of the groove.
  const fs::path loads = dir / "knee_bend_head.csv";
  {
    std::ifstream in(fs::path(KNEESIM_SOURCE_DIR) / "loads" / "knee_bend.csv");
    std::ofstream out(loads);
    std::string line;
    for (int i = 0; i < 31 + 173 && std::getline(in, line); ++i) out << line << "\n";
  }
  const fs::path run = dir / "run";
  REQUIRE(RunCli(dir, "run --quiet --loads \"" + loads.string() + "\" --set contact.law=elastic-foundation --out \"" +
                          run.string() + "\"")
              .exit_code == 0);
  const fs::path deck = dir / "deck" / "pf172.inp";
  const Run r = RunCli(dir, "export \"" + run.string() +
                                "\" --format calculix --patellofemoral --sample 172 --element-size-mm 1 --out \"" +
                                deck.string() + "\"");
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const std::string text = ReadText(deck);
  // The sets and pairs docs/fe-reference.md names for the button, each once.
  for (const char* heading :
       {"*NSET, NSET=BASE", "*NSET, NSET=FEMUR\n", "*NSET, NSET=FEMURREF", "*SURFACE, NAME=BUTMED",
        "*SURFACE, NAME=BUTLAT", "*SURFACE, NAME=FEMPFMED", "*SURFACE, NAME=FEMPFLAT",
        "*CONTACT PAIR, INTERACTION=CPFMED", "*CONTACT PAIR, INTERACTION=CPFLAT",
        "*SOLID SECTION, ELSET=BUTTONMED, MATERIAL=PE", "*SOLID SECTION, ELSET=BUTTONLAT, MATERIAL=PE", "*CLOAD",
        "*END STEP"}) {
    INFO(heading);
    std::size_t count = 0;
    for (std::size_t at = text.find(heading); at != std::string::npos; at = text.find(heading, at + 1)) ++count;
    CHECK(count == 1);
  }
  // The tibio-femoral deck's names are not in it.
  CHECK(text.find("INSMED") == std::string::npos);
  CHECK(CountLines(text, "*STEP") == 1);
  CHECK(r.out.find("ccx -i pf172") != std::string::npos);
  // --patellofemoral belongs to the CalculiX deck.
  const Run opensim = RunCli(dir, "export \"" + run.string() + "\" --patellofemoral");
  CHECK(opensim.exit_code == 3);
  CHECK(opensim.err.find("--patellofemoral") != std::string::npos);
}

}  // namespace kneesim
