#pragma once
// A native patella from a closed mesh (a user's segmentation) instead of the
// parametric shape: what the model needs, each feature by a stated geometric rule
// (docs/patella.md, "A native patella from a mesh"). In the patella's frame N (right
// knee: x lateral, y anterior, z proximal):
// - frame: FindPatellarFrame (patellar_facet_angle.h): y_N the anterior surface's
//   mean normal, x_N the given lateral axis in that plane, z_N = x_N x y_N (for a
//   left knee -x_N x y_N, so the mesh is mirrored medio-laterally into a right
//   patella); origin the centre of the mesh's extent along the three axes, which for
//   the parametric patella is its own origin;
// - patellar (anterior) plane: y_N = the most anterior point (half the thickness);
//   thickness, width, height: the extents along y_N, x_N, z_N;
// - articular surface (the contact patch): the triangles whose outward normal lies
//   within kArticularMaxTiltDeg of posterior (-y_N);
// - ridge: it must stand out of the posterior surface: the half-width of the band
//   about the articular surface's least-squares plane that holds 90 % of its area
//   (the plane refitted twice to the triangles within the band, so a rounded rim does
//   not tilt it) must reach kMinArticularRelief; its medio-lateral position is the
//   mean of the four facet-angle sections' ridge points; its apex (where the
//   placement puts the button's apex) the most posterior vertex;
// - poles: in the sagittal plane x_N = 0, the section's most proximal (distal) end,
//   midway between its anterior and posterior points within kPoleBand of that end;
//   the tendon's two attachment points the given spread apart, at most the body's
//   medio-lateral extent within kPoleWidthBand of the pole.

#include <string>

#include "kneesim/implant/native_patella.h"
#include "kneesim/implant/patellar_facet_angle.h"

namespace kneesim {

/// A triangle belongs to the articular surface when its outward normal lies within
/// this angle of posterior: every facet less steep than 70 deg against the patellar
/// plane (the parametric facets are at most 45 deg, with the ridge's sagittal slope
/// at most 48 deg); the side walls of a segmentation, steeper, are left out.
inline constexpr double kArticularMaxTiltDeg = 70.0;
/// Least relief of the articular surface (the 90 % band's half-width), m. Measured:
/// the flattest parametric patellae (5 deg facets) 1.37 mm, the defaults 4.2 mm; the
/// gc6-dm resected patella's flat cut 0.68 mm.
inline constexpr double kMinArticularRelief = 1e-3;
/// The poles: section points within this of the section's end, m: a file's round-off
/// (float32 coordinates: 4e-9 m at 0.1 m). A wider band would take in the articular
/// surface's slope below a flat end face (0.5 mm deeper per mm at the parametric pole).
inline constexpr double kPoleBand = 1e-6;
/// The attachments' medio-lateral limit: the body within this of the pole, m.
inline constexpr double kPoleWidthBand = 2e-3;

/// How a patella mesh is given: its approximate lateral and anterior axes in the
/// mesh's own frame M, and which knee it is.
struct PatellaMeshAxes {
  Vector3 lateral_M = Vector3::UnitX();
  Vector3 anterior_M = Vector3::UnitY();
  bool left_knee = false;
};

/// The patella extracted from a mesh, and what the extraction measured.
struct NativePatellaMeshReading {
  NativePatella patella;  ///< in N (a right patella), m
  /// N in the mesh's frame M (p_M = R_MN p_N + p_MNo; det R_MN = -1 for a left
  /// knee) and the extents along x_N, y_N, z_N (width, thickness, height), m.
  PatellarFrame frame;
  FacetAngleMeasurement facets;   ///< in N (the frame's R is identity there)
  double ridge_ml_offset = 0.0;   ///< mean x_N of the four sections' ridge points, m, + lateral
  double articular_relief = 0.0;  ///< the 90 % band's half-width about the articular plane, m
  double articular_area = 0.0;    ///< m^2
};

/// Extracts the patella from the closed mesh `mesh_M` (m). `tendon_spread` (m) is
/// the medial-lateral distance of each pole's two attachment points. Throws
/// InputError naming `source` (the file) for a mesh that is not one closed,
/// consistently oriented, outward body without self-crossings; that has no
/// articular ridge (a planar posterior surface: a resected patella); whose size is
/// no patella's (width or height outside 15-90 mm, thickness outside 8-50 mm: the
/// usual sign of a wrong unit); or whose sections FindPatellarFrame or
/// MeasureFacetAngles refuses.
NativePatellaMeshReading ExtractNativePatella(const TriangleMesh& mesh_M, const PatellaMeshAxes& axes,
                                              double tendon_spread, const std::string& source);

/// Reads p.mesh_path in p.mesh_unit and extracts the patella with p's axes.
NativePatellaMeshReading LoadNativePatellaMesh(const NativePatellaParameters& p, double tendon_spread);

/// The native patella the parameters give: from p.mesh_path when it is set, else the
/// parametric shape (GenerateNativePatella).
NativePatella MakeNativePatella(const NativePatellaParameters& p, double tendon_spread);

/// "+x", "-z", "y": a signed unit axis. Throws InputError naming `source` and `key`
/// for anything else.
Vector3 ParseSignedAxis(const std::string& text, const std::string& source, const std::string& key);

/// The text ParseSignedAxis reads back ("+x", ..., "-z") for a signed unit axis.
std::string FormatSignedAxis(const Vector3& axis);

}  // namespace kneesim
