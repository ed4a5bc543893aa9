#pragma once
// The pieces of the FE reference's contact decks (docs/fe-reference.md, "The knee
// pose", "The patello-femoral pose"), shared by the tibio-femoral and the
// patello-femoral deck: a compliant polyethylene block under one contact and a rigid
// cap on the metal surface above it, both mapped onto height fields of the meshes.
//
// Frame: the deck's frame (the insert's I for the knee, the button's Q for the
// patella), z the contact's normal axis: the compliant surface faces +z, the rigid
// one -z above it. SI units.
//
// - Heights: z_s(x, y) of a triangle mesh along lines parallel to z (the highest
//   crossing for the compliant surface, the lowest for the rigid one), smoothed by
//   the 1-2-1 weighted mean over a 3 x 3 stencil of spacing s: it removes the kinks
//   between the STL's flat facets that a stiff penalty turns into spurious pressure
//   peaks, at a bias of about kappa s^2 / 2.
// - Block: C3D20R bricks over a rectangle around kneesim's centre of pressure, from
//   the base plane z_base up to the surface: every node (mid-side nodes too) mapped
//   (x, y, t) -> (x, y, z_base + t (z_s - z_base)), so the block has the part's own
//   thickness at every (x, y) and its quadratic top faces follow the surface. Size h
//   over the fine zone (every point within 25 mm whose initial gap is below 0.2 mm,
//   plus 1 mm, and at least 1.25 r + 1 mm, r = sqrt(A / pi)), growing outside it
//   over a margin; size h through the top r, growing to the base.
// - Cap: one element of C3D20R, size h / 2, over the fine zone plus 1.5 mm, its
//   lower face on the rigid surface; cut where that surface ends or rises 2 mm above
//   the compliant one (past an edge the line's lowest crossing jumps to another part
//   of the component).

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kneesim/fe/calculix_dat_reader.h"
#include "kneesim/fe/calculix_deck.h"
#include "kneesim/geometry/triangle_mesh.h"

namespace kneesim::fe {

/// The height z(x, y) of a triangle mesh along lines parallel to z: the highest
/// crossing (an upward-facing surface) or the lowest (a downward-facing one).
/// Triangles are bucketed by their xy bounding boxes on a uniform grid. Keeps a
/// reference to `mesh`.
class HeightField {
 public:
  HeightField(const TriangleMesh& mesh, bool highest);
  /// Nothing where the line misses the mesh.
  std::optional<double> At(double x, double y) const;
  /// The 1-2-1 weighted mean over a 3 x 3 stencil of spacing s; nothing when the
  /// centre misses. A stencil point that misses (at the surface's edge) is left out
  /// with its mirror image, so the mean stays symmetric: exact on a plane.
  std::optional<double> SmoothAt(double x, double y, double s) const;

 private:
  int Cell(double v, double lo, int n) const;
  const TriangleMesh& mesh_;
  bool highest_;
  Eigen::Vector2d lo_;
  double cell_ = 0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<std::size_t>> buckets_;
};

/// The mesh and contact parameters of a block and its cap.
struct ContactBlockOptions {
  double element_size_m = 1e-3;  ///< h over the fine zone
  double growth = 1.5;           ///< element growth outside it
  double margin_m = 5e-3;        ///< block beyond the fine zone, each side
  double smoothing_m = 0.4e-3;   ///< spacing of the smoothing stencil
  double penalty_Pa_per_m = 1e13;  ///< K of p = K g
};

/// One contact's block: where it goes and its names in the deck.
struct ContactBlockSpec {
  std::string name;                                  ///< in messages ("medial", "patellofemoral")
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< kneesim's centre of pressure (x, y), m
  double area_m2 = 0;                                ///< kneesim's contact area
  double base_z_m = 0;                               ///< the fixed base plane's z at x = y = 0
  /// Its slopes dz/dx, dz/dy: the base is z = base_z_m + slope . (x, y) (a button's
  /// back seen in a frame along a patch's normal); zero for the insert.
  Eigen::Vector2d base_slope = Eigen::Vector2d::Zero();
  /// Where the block is built (the frame of the height fields) in the deck's frame:
  /// the appended nodes are moved by it. Identity when the block is built in the
  /// deck's frame.
  Eigen::Isometry3d X_deck_block = Eigen::Isometry3d::Identity();
  /// The block ends where the part is thinner than this (above the base), m: a
  /// dome's rim thins to nothing, and elements there would be flat.
  double min_thickness_m = 0;
  /// How the rectangle is fitted inside the surface: false, every side whose edge
  /// leaves it moves in at once (the insert's blocks); true, only the one farthest
  /// from the centre of those that leave it (near a dome's round rim, where moving
  /// all would shrink the rectangle onto its centre).
  bool fit_farthest_side_first = false;
  /// -1: the block stays 0.5 mm short of the midline on its x < midline side (the
  /// medial compartment, short of the other block), +1: on its x > midline side,
  /// 0: no midline.
  int side = 0;
  double midline_x_m = 0;  ///< the midline's x (a line x = const in the block's frame)
  std::string block_set, cap_set, slave, master, pair;
};

/// Where AppendContactBlock put things (deck indices, 0-based).
struct ContactBlockLayout {
  std::size_t first_element = 0, element_count = 0;  ///< the block's elements
  std::array<double, 4> cap_rectangle{};             ///< the cap's x0, x1, y0, y1, m
  std::vector<std::size_t> base_nodes;               ///< the block's base (to fix)
  std::vector<std::size_t> cap_nodes;                ///< every cap node
  double thickness_m = 0;                            ///< the block's height at the centre
  /// The spec's; cap_rectangle is in the block's frame.
  Eigen::Isometry3d X_deck_block = Eigen::Isometry3d::Identity();
};

/// Appends the block (elements `block_set`, material PE, top surface `slave`), its
/// cap (`cap_set`, material CAP, lower surface `master`) and the frictionless penalty
/// pair `pair` to `deck`. Throws InputError naming `src`, the spec's name and the
/// point when the block reaches beyond the compliant surface, the centre lies within
/// 2 h of an edge, or the part is thinner than 2 h there.
ContactBlockLayout AppendContactBlock(CalculixDeck* deck, const HeightField& compliant, const HeightField& rigid,
                                      const ContactBlockSpec& spec, const ContactBlockOptions& options,
                                      const std::string& src);

/// The polyethylene of the deck and the load path.
struct RigidCapLoad {
  double youngs_modulus_Pa = 600e6;
  double poisson_ratio = 0.46;
  double yield_stress_Pa = 0;       ///< > 0: von Mises with linear hardening H
  double hardening_modulus_Pa = 0;
  int plastic_increments = 5;       ///< equal load increments when plastic
  double force_z_N = 0;             ///< compression (> 0) pressed on the caps along -z
};

/// Finishes a deck of blocks and caps: node sets BASE (fixed), FEMURREF (the first
/// cap node: held in x, y, loaded with -force_z_N along z) and FEMUR (the other cap
/// nodes: held in x, y, z tied to FEMURREF), materials PE and CAP, one static step
/// printing the BASE reaction and FEMURREF's displacement. Returns FEMURREF's index.
std::size_t FinishRigidCapDeck(CalculixDeck* deck, const std::vector<std::size_t>& base,
                               const std::vector<std::size_t>& cap_nodes, const RigidCapLoad& load);

/// FE result of one contact pair.
struct ContactPairFe {
  bool in_contact = false;                             ///< the pair printed its statistics
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();   ///< force on the slave (block), N
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();    ///< centre of pressure (x, y), m
  double area_m2 = 0;
  double peak_pressure_Pa = 0;  ///< largest integration-point pressure on the block
  /// Smallest distance (x or y) from a loaded slave face's node to the cap's edge, m;
  /// negative when a loaded face reaches beyond the cap (the model's edge cuts the
  /// contact: the deck is too small).
  double cap_edge_margin_m = 0;
};

/// Reads the pair whose slave is `slave` from `last`, the .dat's last time block.
ContactPairFe ReadContactPair(const DatTimeBlock& last, const CalculixDeck& deck, const ContactBlockLayout& layout,
                              const std::string& slave);

}  // namespace kneesim::fe
