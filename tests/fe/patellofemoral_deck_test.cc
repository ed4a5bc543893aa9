// The patello-femoral pose's FE input and deck (include/kneesim/fe/
// patellofemoral_pose_check.h), without running ccx: on the knee bend's 95 deg pose
// the button's blocks are the dome's own material between its back and its surface,
// each on its side of the button, and kneesim's contact is re-evaluated as the run
// left it.

#include <cmath>
#include <set>

#include <catch2/catch.hpp>

#include "kneesim/common/units.h"
#include "kneesim/fe/contact_block_mesh.h"
#include "kneesim/fe/patellofemoral_pose_check.h"

#include "../test_support.h"
#include "knee_bend_run.h"

namespace kneesim::fe {
namespace {

constexpr double mm = units::kMillimetre;

TEST_CASE("patello-femoral deck: the button's blocks fill the dome from its back to its surface, per side",
          "[fe][patellofemoral]") {
  const std::filesystem::path dir = test::ProcessTempDir("kneesim_pf_deck_");
  RunRequest request;
  const int sample = test_support::kSample95;
  const ResultsTable table = test_support::RunKneeBend(dir, sample, ContactLawKind::kElasticFoundation, &request);
  const PatellofemoralPoseInput in = MakePatellofemoralPoseInput(request.implant, request.parameters, table, sample);
  // Q is orthonormal and the back plane is z = 0: no body vertex behind it.
  CHECK((in.X_PQ.linear().transpose() * in.X_PQ.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK(in.button_base_z_m == 0);
  // The elastic law keeps no history: the re-evaluation is the row's contact.
  CHECK(in.ks_area_m2 == Approx(in.row_area_m2).epsilon(1e-6));
  CHECK(in.ks_peak_pressure_Pa == Approx(in.row_peak_pressure_Pa).epsilon(1e-6));
  // The sides' sums make up the whole.
  CHECK(in.ks_side_area_m2[0] + in.ks_side_area_m2[1] == Approx(in.ks_area_m2).epsilon(1e-12));
  CHECK(std::max(in.ks_side_peak_pressure_Pa[0], in.ks_side_peak_pressure_Pa[1]) == in.ks_peak_pressure_Pa);
  const Eigen::Vector3d sum_Q = in.ks_side_force_Q_N[0] + in.ks_side_force_Q_N[1];
  CHECK((sum_Q - in.ks_force_on_button_Q_N).norm() < 1e-6 * in.ks_force_on_button_Q_N.norm());

  KneePoseOptions o;
  o.element_size_m = 1 * mm;
  PatellofemoralLayout lay;
  const CalculixDeck deck = BuildPatellofemoralDeck(in, o, &lay);
  REQUIRE(lay.modelled[0]);
  REQUIRE(lay.modelled[1]);
  REQUIRE(deck.element_blocks.size() == 4);  // button, cap, button, cap
  const HeightField dome(in.button_surface_Q, /*highest=*/true);
  // Every node of a button block lies in the dome: on or above the back, on or below
  // its surface. The surface nodes follow the dome smoothed in the block's own
  // frame: a bias of kappa s^2 / 2 = 4 um along the block's axis (R = 19.3 mm,
  // s = 0.4 mm), read here along Q's z, which near the rim is up to 56 deg from the
  // surface's normal and up to 30 deg from the block's axis (4 um / cos^3 30 deg /
  // cos 56 deg = 11 um); 20 um allowed.
  constexpr double kTol_m = 2e-5;
  for (int side = 0; side < 2; ++side) {
    std::set<std::size_t> nodes;
    for (const auto& e : deck.element_blocks[static_cast<std::size_t>(2 * side)].connectivity)
      nodes.insert(e.begin(), e.end());
    for (std::size_t n : nodes) {
      const Eigen::Vector3d& p = deck.nodes[n];
      REQUIRE(p.z() >= -1e-9);
      const std::optional<double> zs = dome.At(p.x(), p.y());
      REQUIRE(zs);
      REQUIRE(p.z() <= *zs + kTol_m);
    }
    // Each side's contact surface (its slave faces: the top faces S2 of the top
    // layer, nodes 5-8 and 13-16) lies on the dome and on its side of the button's
    // midline x = 0. (The blocks' columns run along the dome's normal, tilted
    // 35-41 deg outwards: under the apex the two blocks' lower parts overlap, each a
    // free-standing cut of the dome; docs/fe-reference.md.)
    const std::string slave = side == 0 ? "BUTMED" : "BUTLAT";
    std::size_t first = 0;
    for (int b = 0; b < 2 * side; ++b) first += deck.element_blocks[static_cast<std::size_t>(b)].connectivity.size();
    std::size_t faces = 0;
    for (const auto& surface : deck.surfaces) {
      if (surface.name != slave) continue;
      for (const auto& f : surface.faces) {
        REQUIRE(f.face == 2);
        const auto& e = deck.element_blocks[static_cast<std::size_t>(2 * side)].connectivity.at(f.element - first);
        for (int k : {4, 5, 6, 7, 12, 13, 14, 15}) {
          const Eigen::Vector3d& p = deck.nodes[e[static_cast<std::size_t>(k)]];
          INFO("side " << side << " node at (" << p.transpose() / mm << ") mm in Q");
          const std::optional<double> zs = dome.At(p.x(), p.y());
          REQUIRE(zs);
          REQUIRE(std::abs(p.z() - *zs) < kTol_m);
          REQUIRE((side == 0 ? p.x() < 0 : p.x() > 0));
        }
        ++faces;
      }
    }
    CHECK(faces > 0);
    // Under the contact, on the dome's slope, the layer along the normal is
    // thinner than the apex thickness kneesim's foundation takes for the button.
    CHECK(lay.blocks[side].thickness_m > 1 * mm);
    CHECK(lay.blocks[side].thickness_m < in.ks_layer_thickness_m);
  }
  // The back is fixed on its plane; the femur carries the axial force.
  for (const auto& set : deck.node_sets)
    if (set.name == "BASE")
      for (std::size_t n : set.nodes) CHECK(std::abs(deck.nodes[n].z()) < 1e-9);
  REQUIRE(deck.step.forces.size() == 1);
  CHECK(deck.step.forces[0].force_N == -in.force_z_N);
}

TEST_CASE("patello-femoral input: the rigid law and the native patella are refused by key", "[fe][patellofemoral]") {
  // Refused before any row is read: no run needed.
  const ImplantDescription implant = ReadImplantDescription(std::filesystem::path(KNEESIM_SOURCE_DIR) / "meshes" /
                                                            "kneesim-uc-size4" / "implant.toml");
  const ResultsTable table;
  KneeParameters p;
  p.contact.law.kind = ContactLawKind::kAugmentedLagrangian;
  CHECK_THAT(test::InputErrorOf([&] { MakePatellofemoralPoseInput(implant, p, table, 0); }),
             Catch::Contains("contact.law"));
  p = KneeParameters{};
  p.patella.kind = PatellaKind::kNative;
  CHECK_THAT(test::InputErrorOf([&] { MakePatellofemoralPoseInput(implant, p, table, 0); }),
             Catch::Contains("patella.kind"));
}

}  // namespace
}  // namespace kneesim::fe
