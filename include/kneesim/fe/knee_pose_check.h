#pragma once
// The finite-element reference at one solved knee pose (docs/fe-reference.md, "The
// knee pose"): the tibio-femoral contact of a kneesim run's sample, CalculiX
// against kneesim, per compartment.
//
// Frame: I, the insert's frame (axes of G, origin O moved with the insert); x
// lateral (medial compartment x < 0), y anterior, z proximal. SI units.
//
// FE model, one block per loaded compartment (medial, lateral):
// - Insert: the polyethylene under the articular surface, a structured grid of
//   20-node bricks (C3D20R) over a rectangle around kneesim's centre of pressure
//   of the compartment, from the insert's base plane z_base up to the articular
//   surface. The grid is uniform of size h over the fine zone (each way 1 mm beyond
//   the farthest point within 25 mm whose initial gap between femur and insert is
//   below 0.2 mm, and at least 1.25 r + 1 mm, r = sqrt(A / pi) with A kneesim's
//   contact area) and grows by `growth` per element over a margin outside it; through the thickness, size h
//   over the top r, growing towards the base. Every node (mid-side nodes too) is
//   mapped (x, y, t) -> (x, y, z_base + t (z_s(x, y) - z_base)), z_s the articular
//   surface's height sampled by a vertical ray and smoothed (below), so the
//   quadratic top faces follow the surface, not its triangles. Linear elastic E, nu.
//   The base is fixed; the sides are free (the cut-off polyethylene beyond the
//   margin is left out).
// - Femur: rigid. A one-element-thick cap of C3D20R over the fine zone plus 1.5 mm
//   (cut where the femur's surface ends or rises 2 mm above the insert's),
//   element size h/2, its lower face on the femoral component's articular surface
//   at the solved pose (the same sampled, smoothed height). All cap nodes are held
//   in x and y and tied (*EQUATION) to the z of one reference node, which carries
//   the force -F_z: the femur is free to translate along z only, its orientation
//   and its x, y held at kneesim's pose. The cap starts at kneesim's pose, so it
//   overlaps the insert by kneesim's penetration and is held from the first iteration.
// - Contact: per compartment a pair, slave = the block's top, master = the cap;
//   SURFACE TO SURFACE, linear penalty p = K g (K below); frictionless. One static increment,
//   small strain (elastoplastic: von Mises with linear hardening, the force in
//   `plastic_increments` equal increments).
// - Smoothing: the surface heights are the 1-2-1 (binomial) weighted mean over a 3 x 3
//   stencil of spacing `smoothing_m` around the point: it removes the kinks between
//   the STL's flat facets (about 0.6 mm on the built-in implants) that a stiff
//   penalty turns into spurious pressure peaks, at a bias of about
//   kappa smoothing^2 / 2 (under 3 um for the condyles' 30 mm radii and 0.4 mm).

#include <array>
#include <filesystem>
#include <string>

#include "kneesim/fe/calculix_deck.h"
#include "kneesim/fe/contact_block_mesh.h"
#include "kneesim/geometry/triangle_mesh.h"
#include "kneesim/implant/implant_description.h"
#include "kneesim/output/results_csv_reader.h"

namespace kneesim::fe {

/// What kneesim says about one compartment, and where the FE block goes.
struct KneeCompartmentTarget {
  std::string name;                               ///< "medial" or "lateral"
  double force_N = 0;                             ///< kneesim's compartment force; 0: not modelled
  Eigen::Vector2d cop_I = Eigen::Vector2d::Zero();  ///< kneesim's centre of pressure (x, y), m, in I
  double area_m2 = 0;                             ///< kneesim's contact area
};

/// The pose, geometry and load of the FE model (all in I, SI).
struct KneePoseInput {
  TriangleMesh insert_surface_I;  ///< the insert's articular surface (outward normals up)
  double insert_base_z_m = 0;     ///< z of the insert's base plane (fixed)
  TriangleMesh femur_surface_I;   ///< the femoral component's articular surface at the solved pose
  double force_z_N = 0;           ///< total contact force along +z on the femur (kneesim's contact_z_N)
  std::array<KneeCompartmentTarget, 2> compartments;  ///< medial, lateral
};

/// The FE input of row `row` of a run's results.csv (`table`, docs/results-columns.md)
/// on `implant`, the run's implant: the femur's articular surface moved to the row's
/// pose (x_G = R_GF (x_G0 - p_GC) + p_GC, from the R_GF_* columns and the
/// landmark p_GC) and then into I (minus p_GI, the p_GI_*_mm columns); the insert's
/// surface as it is (I at rest is G); the base plane at the lowest z of the insert's
/// body mesh; kneesim's contact_z_N as the load; its medial_/lateral_ force, centre
/// of pressure and area as the compartments' targets. Throws InputError naming the
/// table and the column when one is missing, or the implant when the insert has no
/// body mesh.
KneePoseInput MakeKneePoseInput(const ImplantDescription& implant, const ResultsTable& table, std::size_t row);

/// Parameters of the FE model.
struct KneePoseOptions {
  double element_size_m = 1.0e-3;    ///< h, insert, over the fine zone
  double growth = 1.5;               ///< element growth outside the fine zone
  double margin_m = 5e-3;            ///< block beyond the fine zone, each side
  double smoothing_m = 0.4e-3;       ///< spacing of the smoothing stencil
  double youngs_modulus_Pa = 600e6;  ///< polyethylene E
  double poisson_ratio = 0.46;       ///< polyethylene nu
  /// K of p = K g: 1e4 N/mm^3, ten times softer than the Hertz check's. With the
  /// Hertz check's 1e5 the areas and peaks did not converge (docs/fe-reference.md):
  /// the overclosure, 5e-5 mm at 5 MPa, is far below the gap's ripple from the STL's
  /// facets, and single integration points took 20-37 MPa. At 1e4 the overclosure
  /// at the median 5 MPa is 5e-4 mm, about 2.5 % of the femur's 0.02 mm approach:
  /// the penalty adds that much compliance.
  double penalty_Pa_per_m = 1e13;
  /// Elastoplastic polyethylene when > 0: von Mises yield at this stress with linear
  /// isotropic hardening (flow stress yield + H eps_p, *PLASTIC); 0: linear elastic.
  double yield_stress_Pa = 0;
  /// H of the flow stress, Pa (used when yield_stress_Pa > 0).
  double hardening_modulus_Pa = 0;
  /// Load increments of the static step when elastoplastic (the plastic answer
  /// depends on the path; the elastic deck is solved in one increment).
  int plastic_increments = 5;
  /// The mesh and contact parameters as the shared block builder takes them.
  ContactBlockOptions block() const;
};

/// The hardening modulus H of the FE's flow stress that gives the same ratio r of
/// tangent to elastic slope as kneesim's elastoplastic foundation (contact_law.h,
/// law d): in uniaxial stress the tangent after yield is E H / (E + H) = r E, so
/// H = r E / (1 - r). Requires 0 <= r < 1, E > 0.
double CalcMatchingHardeningModulus(double youngs_modulus_Pa, double hardening_ratio);

/// FE result of one compartment (I frame).
struct KneeCompartmentFe {
  bool modelled = false;
  double force_N = 0;                               ///< magnitude of the pair's force on the insert
  double force_z_N = 0;                             ///< its z (compression +)
  Eigen::Vector2d centre_I = Eigen::Vector2d::Zero();  ///< pair's centre of pressure (x, y), m
  double area_m2 = 0;                               ///< contact area
  double peak_pressure_Pa = 0;                      ///< largest integration-point pressure
  std::size_t elements = 0;                         ///< insert block's elements
  /// The smallest distance (x or y) from a loaded slave face's node to the edge of the
  /// femur cap, m; negative when a loaded face reaches beyond the cap (the contact
  /// is then cut by the model's edge, not the geometry's: the deck is too small).
  double cap_edge_margin_m = 0;
};

/// FE result of the pose.
struct KneePoseFeResult {
  std::array<KneeCompartmentFe, 2> compartments;  ///< medial, lateral
  double force_z_N = 0;           ///< sum of the compartments' z forces
  double base_reaction_z_N = 0;   ///< reaction of the fixed bases (equilibrium)
  double femur_descent_m = 0;     ///< the reference node's downward displacement from kneesim's pose
  std::size_t elements = 0, nodes = 0;
  double wall_time_s = 0;         ///< ccx wall time
  std::filesystem::path deck;     ///< the .inp that was run
};

/// Where BuildKneePoseDeck put things: per compartment the insert block's element
/// range [first, first + count) (deck indices), for the pressures.
struct KneePoseLayout {
  std::array<std::size_t, 2> first_element{0, 0};
  std::array<std::size_t, 2> element_count{0, 0};
  /// The femur caps' rectangles in I: x0, x1, y0, y1, m.
  std::array<std::array<double, 4>, 2> cap_rectangle{};
  std::size_t reference_node = 0;
  std::array<ContactBlockLayout, 2> blocks{};  ///< each compartment's block and cap
};

/// The deck (node sets BASE, FEMUR, FEMURREF; surfaces INSMED/INSLAT slaves,
/// FEMMED/FEMLAT masters; element sets INSERTMED/INSERTLAT of material PE,
/// FEMURMED/FEMURLAT of the rigid caps; contact pairs CMED/CLAT). Throws InputError naming the compartment and the point
/// when a block reaches beyond the insert's or the femur's surface, when no
/// compartment carries force, or a parameter is not positive.
CalculixDeck BuildKneePoseDeck(const KneePoseInput& input, const KneePoseOptions& options, KneePoseLayout* layout);

/// Writes `work_dir`/knee.inp, runs ccx on one thread and reads the result. Throws
/// InputError when ccx is missing and NumericalError when it does not finish.
KneePoseFeResult RunKneePoseCheck(const KneePoseInput& input, const KneePoseOptions& options,
                                  const std::filesystem::path& work_dir);

}  // namespace kneesim::fe
