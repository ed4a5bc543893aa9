// kneesim's benchmark (not a test): prints what one contact evaluation costs on the
// verification pairs of the contact tests, on the built-in implant and on the Grand
// Challenge 6 meshes at the first sample of the knee bend, and what a whole knee-bend
// cycle costs (samples/s, Newton iterations per sample, memory). Compare ratios within one run: the
// machines are shared.
//
//   ./build/kneesim_bench            contact evaluations and one knee-bend cycle
//   ./build/kneesim_bench --contact  contact evaluations only
//   ./build/kneesim_bench --cycle    the knee-bend cycles only: the default law and the augmented
//                                    Lagrangian, built-in and GC6, as ratios against the first
//   ./build/kneesim_bench --dynamic  the knee-bend cycles in the dynamic mode, against the
//                                    built-in quasi-static cycle of the same run
//   ./build/kneesim_bench --sweep    the published 3 x 7 sweep (tendon stiffness x patella
//                                    height, knee bend) with 1 and 2 workers
//   ./build/kneesim_bench --mesh-convergence   the downward knee bend at 2, 1.4, 1, 0.7 mm
//   ./build/kneesim_bench --fe       one CalculiX contact solve against one knee-bend cycle (needs ccx)
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "kneesim/fe/hertz_check.h"
#include "kneesim/implant/implant_description_io.h"
#include "kneesim/implant/opensim_implant_import.h"
#include "kneesim/implant/parametric_implant.h"
#include "kneesim/common/units.h"
#include "kneesim/output/run_summary.h"
#include "kneesim/loads/load_series_reader.h"
#include "kneesim/math/rotation.h"
#include "kneesim/model/knee_model.h"
#include "kneesim/solvers/cycle_solver.h"
#include "kneesim/solvers/quasi_static_cycle.h"
#include "kneesim/workflow/parameter_sweep.h"
#include "kneesim/workflow/run_checkpoint.h"
#include "kneesim/workflow/simulation_run.h"
#include "mechanics/test_meshes.h"  // the verification meshes of tests/mechanics

namespace kneesim {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// Repeats `f` for at least `min_seconds`; returns seconds per call.
double TimePerCall(const std::function<void()>& f, double min_seconds = 1.0) {
  f();  // warm
  long calls = 0;
  const auto start = Clock::now();
  do {
    f();
    ++calls;
  } while (Seconds(start) < min_seconds);
  return Seconds(start) / double(calls);
}

void BenchContact(const std::string& name, const ImplantDescription& implant, const LoadSeries& loads) {
  const KneeModel model(implant, KneeParameters{});
  const QuasiStaticCycleSolver solver(model);
  KneeState state = solver.MakeInitialState();
  solver.SolveSample(0, loads.samples[0], false, &state);  // seated at the first sample
  const RigidTransform X_GF = MakeRigidTransform(
      KneeModel::CalcFemurRotation(state.q.flexion, state.q.phi, state.q.psi), model.p_GC());
  const RigidTransform X_GI = MakeRigidTransform(Matrix3::Identity(), state.q.p_GI);
  PairWrench pair;
  const auto [X_GA_pf, X_GB_pf] = model.CalcPatellofemoralPoses(X_GF, state.q.X_GP);
  struct Row {
    const char* what;
    const MeshContactPair* contact;
    MeshContactState* contact_state;
    RigidTransform X_WA, X_WB;
  } rows[] = {{"tibio-femoral", &model.tibiofemoral_contact(), &state.tibiofemoral, X_GF, X_GI},
              {"patello-femoral", &model.patellofemoral_contact(), &state.patellofemoral, X_GA_pf, X_GB_pf}};
  for (Row& r : rows) {
    int active = 0;
    for (double p : r.contact_state->results.pressure) active += p > 0;
    for (bool stiffness : {false, true}) {
      r.contact_state->results.counters = {};
      long calls = 0;
      const double t = TimePerCall([&] {
        pair.SetZero();
        r.contact->Evaluate(r.X_WA, r.X_WB, r.contact_state, &pair, stiffness);
        ++calls;
      });
      const ProximityCounters& c = r.contact_state->results.counters;
      std::printf("%-18s %-16s %-9s nodes %6d active %5d  %8.0f evaluations/s  %7.1f us/evaluation  "
                  "queries/evaluation: local %.0f, walk steps %.0f, global %.2f\n",
                  name.c_str(), r.what, stiffness ? "+tangent" : "forces", r.contact->node_count(), active, 1.0 / t,
                  1e6 * t, double(c.local_queries) / calls, double(c.walk_steps) / calls,
                  double(c.global_queries) / calls);
    }
  }
}

// The pair's master lowered by u (m) along -z onto the fixed nodes, under a load W:
// F(u) = contact z force on the nodes' body + W.
class PressedPair : public NonlinearSystem {
 public:
  PressedPair(const MeshContactPair& pair, MeshContactState* state, RigidTransform X_WA0, double load_N)
      : pair_(pair), state_(state), X_WA0_(X_WA0), load_N_(load_N) {}
  int size() const override { return 1; }
  bool CalcResidual(const Eigen::VectorXd& u, Eigen::VectorXd* F) override {
    PairWrench w;
    pair_.Evaluate(Pose(u(0)), RigidTransform::Identity(), state_, &w, false);
    F->resize(1);
    (*F)(0) = w.wrench(11) + load_N_;
    return true;
  }
  bool CalcJacobian(const Eigen::VectorXd& u, Eigen::MatrixXd* J) override {
    PairWrench w;
    pair_.Evaluate(Pose(u(0)), RigidTransform::Identity(), state_, &w, true);
    J->resize(1, 1);
    (*J)(0, 0) = -w.stiffness(11, 5);  // d f_B,z / d(-z_A)
    return true;
  }

 private:
  RigidTransform Pose(double u) const {
    RigidTransform X = X_WA0_;
    X.translation().z() -= u;
    return X;
  }
  const MeshContactPair& pair_;
  MeshContactState* state_;
  RigidTransform X_WA0_;
  double load_N_;
};

// The verification pairs of the contact tests: a sphere (R 20 mm, 120 x 120 cells)
// pressed 0.2 mm into a plane of nodes (160 x 160), and a shaft (R 20 mm) lowered
// 0.16 mm in a cup 0.1 mm larger (160 x 10 cells), elastic foundation.
void BenchAnalyticPairs() {
  NormalContactLaw law;
  law.kind = ContactLawKind::kElasticFoundation;
  law.foundation_stiffness = NormalContactLaw::CalcFoundationStiffness(600e6, 0.46, 8e-3);
  struct Case {
    const char* what;
    std::shared_ptr<MeshProximity> master;
    TriangleMesh nodes;
    RigidTransform X_WA;
    double depth;  // m, how far X_WA is below first touch
  };
  std::vector<Case> cases;
  cases.push_back({"sphere on plane", std::make_shared<MeshProximity>(test::MakeLowerSphereCap(0.02, 0.006, 120)),
                   test::MakeSquarePatch(0.01, 160), MakeRigidTransform(Matrix3::Identity(), Vector3(0, 0, 0.02 - 2e-4)), 2e-4});
  cases.push_back({"cylinder in cup",
                   std::make_shared<MeshProximity>(test::MakeLowerCylinderPatch(0.02, 85 * M_PI / 180, 0.014, 400, 14, false)),
                   test::MakeLowerCylinderPatch(0.0201, 80 * M_PI / 180, 0.01, 160, 10, true),
                   MakeRigidTransform(Matrix3::Identity(), Vector3(0, 0, -1.6e-4)), 6e-5});
  for (Case& c : cases) {
    const MeshContactPair pair(c.master, c.nodes, law, FrictionLaw{});
    MeshContactState state = pair.MakeState();
    PairWrench wrench;
    for (bool stiffness : {false, true}) {
      const double t = TimePerCall([&] {
        wrench.SetZero();
        pair.Evaluate(c.X_WA, RigidTransform::Identity(), &state, &wrench, stiffness);
      });
      int active = 0;
      for (double p : state.results.pressure) active += p > 0;
      std::printf("%-18s %-16s %-9s nodes %6d active %5d  %8.0f evaluations/s  %7.1f us/evaluation\n", "analytic",
                  c.what, stiffness ? "+tangent" : "forces", pair.node_count(), active, 1.0 / t, 1e6 * t);
    }
    // Newton from first touch to the load of this pose.
    const double load_N = -wrench.wrench(11);
    MeshContactState fresh = pair.MakeState();
    RigidTransform X_touch = c.X_WA;
    X_touch.translation().z() += c.depth;
    PressedPair pressed(pair, &fresh, X_touch, load_N);
    NewtonSolver newton(1);
    NewtonOptions options;
    options.residual_tolerance = 1e-6 * load_N;
    Eigen::VectorXd u = Eigen::VectorXd::Constant(1, 0.1 * c.depth);
    const NewtonReport report = newton.Solve(pressed, &u, options);
    std::printf("%-18s %-16s Newton from 10 %% of the depth to %.0f N: %s in %d iterations, %d evaluations, depth %.4f mm (pose %.4f mm)\n",
                "analytic", c.what, load_N, report.converged ? "converged" : "FAILED", report.iterations,
                report.residual_evaluations, u(0) * 1e3, c.depth * 1e3);
  }
}

// What one cycle cost.
struct CycleCost {
  std::string what;
  double wall_s = 0.0;
  int samples = 0;
  int total_samples = 0;
  double iterations_per_sample = 0.0;
};

// Runs one knee-bend cycle and returns its cost.
CycleCost BenchCycle(const std::string& name, const ImplantDescription& implant, const LoadSeries& loads,
                     const KneeParameters& parameters) {
  const auto build_start = Clock::now();
  const KneeModel model(implant, parameters);
  std::printf("%-18s model built in %.3f s (contact nodes, closest-point and distance-bound structures)\n",
              name.c_str(), Seconds(build_start));
  const std::unique_ptr<CycleSolver> solver = MakeCycleSolver(model);
  RunCheckpoint checkpoint;
  KneeState& state = checkpoint.state;
  state = solver->MakeInitialState();
  int samples = 0;
  long iterations = 0;
  const auto start = Clock::now();
  try {
    solver->SolveCycle(loads, &state, [&](const SampleResult& r) {
      ++samples;
      iterations += r.diagnostics.newton_iterations;
      checkpoint.results.push_back(r);
    });
  } catch (const std::exception& e) {
    std::printf("%s knee bend stopped: %s\n", name.c_str(), e.what());
  }
  const double t = Seconds(start);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("%-18s knee bend (%s): %d/%zu samples in %.2f s = %.1f samples/s, %.1f Newton iterations per sample, "
              "peak resident memory %.0f MB\n",
              name.c_str(), parameters.dynamics.is_dynamic_mode ? "dynamic" : "quasi-static", samples, loads.samples.size(), t, samples / t, double(iterations) / std::max(1, samples),
              usage.ru_maxrss / 1024.0);
  for (const auto& [pair, contact] : {std::pair<const char*, const MeshContactState*>{"tibio-femoral", &state.tibiofemoral},
                                      {"patello-femoral", &state.patellofemoral}}) {
    const ProximityCounters& c = contact->results.counters;
    std::printf("%-18s knee bend, %s closest-point queries per cycle: local %lld, walk steps %lld, global %lld\n",
                name.c_str(), pair, (long long)c.local_queries, (long long)c.walk_steps, (long long)c.global_queries);
  }
  // What a run pays for its checkpoints (kDefaultCheckpointInterval_s): one with
  // every sample of the cycle, written and read back.
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "kneesim-bench-checkpoint.bin";
  const double write_s = TimePerCall([&] { WriteRunCheckpoint(path, checkpoint); }, 0.5);
  const double read_s = TimePerCall([&] { ReadRunCheckpoint(path); }, 0.5);
  std::printf("%-18s checkpoint of %d samples: %.1f MB, write %.1f ms, read %.1f ms; one every %.0f s of wall time "
              "is at most %.2f %% of it\n",
              name.c_str(), samples, std::filesystem::file_size(path) / 1e6, 1e3 * write_s, 1e3 * read_s,
              kDefaultCheckpointInterval_s, 100 * write_s / kDefaultCheckpointInterval_s);
  std::filesystem::remove(path);
  return {name, t, samples, int(loads.samples.size()), double(iterations) / std::max(1, samples)};
}

// The cycles of one run as ratios against the first, so the figures survive a
// loaded machine (each cycle ran in the same minutes as the reference).
void PrintCycleRatios(const std::vector<CycleCost>& costs) {
  if (costs.empty()) return;
  const CycleCost& reference = costs.front();
  // A cycle that stopped early is compared per sample, and says so.
  std::printf("\n%-46s %9s %10s %13s %8s\n", "knee-bend cycle", "s/cycle", "samples/s", "Newton/sample",
              "x first");
  const double reference_rate = reference.samples / reference.wall_s;
  for (const CycleCost& c : costs) {
    const double rate = c.samples / c.wall_s;
    std::printf("%-46s %9.2f %10.1f %13.2f %8.2f", c.what.c_str(), c.wall_s, rate, c.iterations_per_sample,
                reference_rate / rate);
    if (c.samples < c.total_samples) std::printf("  (stopped after %d/%d samples: per sample)", c.samples, c.total_samples);
    std::printf("\n");
  }
}

// One finite-element contact solve (CalculiX, one core) against one whole knee-bend
// cycle, in the same run: the FE reference is the Hertz check at the mesh of its CTest
// case (0.5 mm, docs/fe-reference.md), the cycle the built-in implant's.
void BenchFeAgainstCycle(const ImplantDescription& implant, const LoadSeries& loads) {
  const double cycle_s = BenchCycle("kneesim-uc-size4", implant, loads, KneeParameters{}).wall_s;
  fe::HertzCheckOptions options;
  options.element_size_m = 0.5e-3;
  const std::filesystem::path work = std::filesystem::temp_directory_path() / "kneesim-bench-fe";
  std::filesystem::remove_all(work);
  const fe::HertzCheckResult fe = fe::RunHertzCheck(options, work);
  std::printf("fe reference       one CalculiX contact solve (Hertz, %zu quadratic hexahedra, %zu nodes): %.1f s wall "
              "= %.0f whole knee-bend cycles of %.2f s\n",
              fe.elements, fe.nodes, fe.wall_time_s, fe.wall_time_s / cycle_s, cycle_s);
  std::filesystem::remove_all(work);
}

// Mesh convergence: the downward knee bend (0 to 98 deg) on the built-in implant's
// geometry meshed at articular resolutions of 2, 1.4, 1 and 0.7 mm (the shipped meshes
// are 1 mm), with the quantities the validation compares.
void BenchMeshConvergence(const LoadSeries& full_cycle) {
  LoadSeries loads = full_cycle;
  loads.samples.resize(301);  // sample 300 is the deepest
  std::printf("mesh convergence, knee bend 0-98 deg (downward), built-in implant geometry:\n");
  std::printf("%8s %8s %8s %8s %12s %10s %10s %10s %10s %10s %10s\n", "res_mm", "TF_nodes", "PF_nodes", "time_s",
              "peak_PF_N", "med90_N", "lat90_N", "Mx90_Nm", "My90_Nm", "Mz90_Nm", "ap90_mm");
  for (double resolution : {2.0, 1.4, 1.0, 0.7}) {
    ParametricImplantParameters p = ParametersForSize(4);
    p.resolution_mm = resolution;
    const KneeModel model(GenerateParametricImplant(p), KneeParameters{});
    const QuasiStaticCycleSolver solver(model);
    KneeState state = solver.MakeInitialState();
    std::vector<SampleResult> results;
    const auto start = Clock::now();
    try {
      solver.SolveCycle(loads, &state, [&](const SampleResult& r) { results.push_back(r); });
    } catch (const std::exception& e) {
      std::printf("%8.2f stopped: %s\n", resolution, e.what());
      continue;
    }
    const double t = Seconds(start);
    const RunSummary s = CalcRunSummary(results);
    const SampleResult* at90 = &results.front();
    for (const SampleResult& r : results)
      if (std::abs(r.flexion - 90 * units::kDegree) < std::abs(at90->flexion - 90 * units::kDegree)) at90 = &r;
    const Vector3& m = at90->forces.m_contact_on_femur_O;
    std::printf("%8.2f %8d %8d %8.1f %12.1f %10.1f %10.1f %10.3f %10.3f %10.3f %10.3f\n", resolution,
                model.tibiofemoral_contact().node_count(), model.patellofemoral_contact().node_count(), t,
                s.pf_force_N.value, at90->forces.tibial_regions[0].normal_force,
                at90->forces.tibial_regions[1].normal_force, m.x(), m.y(), m.z(),
                at90->kinematics.femoral_ap / units::kMillimetre);
  }
}

void BenchSweep(const ImplantDescription& implant, const LoadSeries& loads) {
  const std::vector<SweepCase> cases =
      MakeGridCases({ParseSweepAxis("patellar_tendon.stiffness_N_per_mm=300,500,1000", "bench"),
                     ParseSweepAxis("patella.height_offset_mm=-6:2:6", "bench")});
  double one_worker_s = 0.0;
  for (int workers : {1, 2}) {
    SweepRequest request;
    request.base.implant = implant;
    request.base.loads = loads;
    request.base.activity = "knee-bend";
    request.cases = cases;
    request.workers = workers;
    request.output_dir = std::filesystem::temp_directory_path() / ("kneesim-bench-sweep-" + std::to_string(workers));
    std::filesystem::remove_all(request.output_dir);
    const auto start = Clock::now();
    const auto results = RunSweep(request);
    const double t = Seconds(start);
    int complete = 0;
    for (const SweepCaseResult& r : results) complete += r.status == "complete";
    if (workers == 1) one_worker_s = t;
    std::printf("sweep 3 x 7, %d worker%s: %d/%zu cases complete in %.1f s = %.2f s per case, speed-up %.2f\n",
                workers, workers > 1 ? "s" : "", complete, results.size(), t, t / results.size(),
                one_worker_s / t);
    std::filesystem::remove_all(request.output_dir);
  }
}

}  // namespace
}  // namespace kneesim

int main(int argc, char** argv) {
  using namespace kneesim;
  const bool contact_only = argc > 1 && std::strcmp(argv[1], "--contact") == 0;
  const bool sweep = argc > 1 && std::strcmp(argv[1], "--sweep") == 0;
  const bool mesh = argc > 1 && std::strcmp(argv[1], "--mesh-convergence") == 0;
  const bool dynamic = argc > 1 && std::strcmp(argv[1], "--dynamic") == 0;
  const bool fe = argc > 1 && std::strcmp(argv[1], "--fe") == 0;
  const bool cycle_only = dynamic || (argc > 1 && std::strcmp(argv[1], "--cycle") == 0);
  KneeParameters parameters;
  parameters.dynamics.is_dynamic_mode = dynamic;
  const std::filesystem::path root(KNEESIM_SOURCE_DIR);
  const std::filesystem::path gc6 = std::filesystem::path(KNEESIM_SHARED_DIR) / "implants" / "gc6-dm";
  try {
    const LoadSeries loads = ReadLoadSeries(root / "loads" / "knee_bend.csv", LoadReadOptions{});
    const ImplantDescription uc = ReadImplantDescription(root / "meshes" / "kneesim-uc-size4" / "implant.toml");
    if (sweep) {
      BenchSweep(uc, loads);
      return 0;
    }
    if (mesh) {
      BenchMeshConvergence(loads);
      return 0;
    }
    if (fe) {
      BenchFeAgainstCycle(uc, loads);
      return 0;
    }
    const bool have_gc6 = std::filesystem::is_directory(gc6);
    if (!have_gc6) std::printf("gc6-dm: %s absent, skipped\n", gc6.string().c_str());
    if (!cycle_only) {
      BenchAnalyticPairs();
      BenchContact("kneesim-uc-size4", uc, loads);
      if (have_gc6) BenchContact("gc6-dm", LoadGc6DmImplant(gc6), loads);
    }
    if (contact_only) return 0;
    // The default (compliant) law on the built-in implant first: the reference of the
    // ratios; then the rigid insert (augmented Lagrangian) and GC6 with each law.
    KneeParameters rigid = parameters;
    rigid.contact.law.kind = ContactLawKind::kAugmentedLagrangian;
    const std::string law = ToString(parameters.contact.law.kind);
    std::vector<CycleCost> costs;
    if (dynamic) {  // the dynamic mode against the quasi-static one, in the same run
      KneeParameters quasi_static = parameters;
      quasi_static.dynamics.is_dynamic_mode = false;
      costs.push_back(BenchCycle("kneesim-uc-size4", uc, loads, quasi_static));
      costs.back().what = "kneesim-uc-size4, " + law + ", quasi-static";
    }
    const std::string mode = dynamic ? ", dynamic" : "";
    costs.push_back(BenchCycle("kneesim-uc-size4", uc, loads, parameters));
    costs.back().what = "kneesim-uc-size4, " + law + mode;
    if (!dynamic) {  // the dynamic mode takes compliant laws only
      costs.push_back(BenchCycle("kneesim-uc-size4 (AL)", uc, loads, rigid));
      costs.back().what = "kneesim-uc-size4, augmented-lagrangian";
    }
    if (have_gc6) {
      const ImplantDescription gc6_implant = LoadGc6DmImplant(gc6);
      costs.push_back(BenchCycle("gc6-dm", gc6_implant, loads, parameters));
      costs.back().what = "gc6-dm, " + law + mode;
      if (!dynamic) {
        costs.push_back(BenchCycle("gc6-dm (AL)", gc6_implant, loads, rigid));
        costs.back().what = "gc6-dm, augmented-lagrangian";
      }
    }
    PrintCycleRatios(costs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kneesim_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
