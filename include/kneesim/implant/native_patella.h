#pragma once
// A parametric native (unresurfaced) patella: a closed mesh whose posterior face is
// the articular surface, a central ridge between a lateral and a medial facet
// (docs/patella.md).
//
// Frame N of the patella (right knee): x lateral, y anterior, z proximal; origin at
// the centre of its outline, midway between the anterior plane and the ridge's
// deepest point. The patellar plane is the flat anterior surface y = T/2 (T the
// thickness). Shape:
// - outline in the x-z plane: half-width a(z) = (W/2) sqrt(1 - 0.91 (2z/H)^2) for
//   |z| <= H/2 (an ellipse cut flat at the poles, where it is 0.3 of the width);
// - articular surface y = T/2 - d(x, z), depth below the anterior plane
//     d = T - z^2 / (2 H) - tan(alpha_L) (x - r)   lateral of the ridge (x >= r),
//     d = T - z^2 / (2 H) - tan(alpha_M) (r - x)   medial of it,
//   r the ridge's x, alpha_L and alpha_M the facet angles against the patellar plane,
//   the sagittal radius of the ridge equal to the height H;
// - a straight side wall from the articular surface's rim to the anterior plane.
// The articular surface is meshed in rows of constant z, with the ridge a vertex
// column: every triangle has an edge on a row, so in every transverse section the
// facets are straight lines of exactly the facets' slopes (facet_angle.h's readback).

#include <string>
#include <utility>
#include <vector>

#include "kneesim/geometry/mesh_io.h"
#include "kneesim/implant/implant_description.h"

namespace kneesim {

/// The shape parameters, in the keys' units (mm, deg). Defaults: the patella of a
/// woman of the mean dimensions measured intra-operatively by Taleb et al. 2021
/// (Stud Med Sci 32:206): height 34.2 +- 3.3 mm, width 42.9 +- 3.9 mm, thickness
/// 22.8 +- 2.0 mm; the ridge (the thickest point) 54 % of the width from the lateral
/// border (MRI, 43 young adults, Bone Joint J Orthop Proc 95-B supp 14, 2013); facet
/// angles 23 and 27 deg (an inter-facet (Wiberg) angle of 130 deg, the medial facet the
/// steeper and shorter, Wiberg type II). See docs/patella.md for the ranges.
struct NativePatellaParameters {
  double lateral_facet_angle_deg = 23.0;  ///< alpha_L, lateral facet against the patellar plane
  double medial_facet_angle_deg = 27.0;   ///< alpha_M
  double ridge_ml_offset_mm = -1.7;       ///< r, ridge x from the outline's centre, + lateral
  double width_mm = 43.0;                 ///< W, medio-lateral
  double height_mm = 34.0;                ///< H, proximo-distal
  double thickness_mm = 23.0;             ///< T, anterior plane to the ridge's deepest point
  double resolution_mm = 1.0;             ///< largest row and column spacing of the mesh
  /// A native patella from a closed mesh instead of the shape above
  /// (kneesim/implant/native_patella_mesh.h): the file's absolute path ("" for the
  /// parametric shape, the default). The shape keys above are then unused.
  std::string mesh_path;
  LengthUnit mesh_unit = LengthUnit::kMillimetre;     ///< unit of the file's coordinates
  Vector3 mesh_lateral_M = Vector3::UnitX();   ///< the mesh's approximate lateral axis, in its own frame M
  Vector3 mesh_anterior_M = Vector3::UnitY();  ///< its approximate anterior axis
  bool mesh_left_knee = false;  ///< the mesh is a left patella: mirrored medio-laterally into a right one
};

/// The patella, in its frame N (m).
struct NativePatella {
  TriangleMesh articular_surface_N;  ///< open, outward (posterior) normals
  TriangleMesh body_N;               ///< closed, outward normals
  AttachmentPair distal_pole_N;      ///< patellar tendon attachment
  AttachmentPair proximal_pole_N;    ///< quadriceps tendon attachment
  Vector3 ridge_apex_N = Vector3::Zero();  ///< deepest point of the ridge (r, -T/2, 0)
  double anterior_y = 0.0;           ///< the anterior plane y = T/2, m
};

/// Throws InputError naming the key (patella.native.<name>) and the value for a
/// geometry that cannot be built: facet angles outside [5, 45] deg, sizes outside
/// their ranges, a ridge farther than a quarter of the half-width from the centre (the poles
/// are 0.3 of it wide), or
/// facets so steep that the rim would be thinner than 1 mm.
void ValidateNativePatellaParameters(const NativePatellaParameters& p);

/// Builds the patella (validates first). `tendon_spread` (m) is the medial-lateral
/// distance of each pole's two attachment points (at most the pole's width).
NativePatella GenerateNativePatella(const NativePatellaParameters& p, double tendon_spread);

}  // namespace kneesim
