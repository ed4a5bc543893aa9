#include "native_patella_report.h"

#include <iomanip>
#include <iostream>
#include <sstream>

#include "kneesim/common/units.h"

namespace kneesim::app {
namespace {

constexpr double kMm = units::kMillimetre, kDeg = units::kDegree;

std::string Point(const Vector3& p) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << "[" << p.x() / kMm << ", " << p.y() / kMm << ", " << p.z() / kMm << "]";
  return s.str();
}

}  // namespace

void PrintFacetMeasurement(const FacetAngleMeasurement& m) {
  std::ostream& out = std::cout;
  const PatellarFrame& f = m.frame;
  out << std::fixed << std::setprecision(3);
  const auto axis = [&](int k) {
    const Vector3 a = f.R_MN.col(k);
    return "[" + std::to_string(a.x()).substr(0, 7) + ", " + std::to_string(a.y()).substr(0, 7) + ", " +
           std::to_string(a.z()).substr(0, 7) + "]";
  };
  out << "patellar frame (in the mesh's axes):\n"
      << "  lateral x_N:   " << axis(0) << "\n"
      << "  anterior y_N:  " << axis(1) << " (normal of the patellar plane)\n"
      << "  proximal z_N:  " << axis(2) << "\n"
      << "  origin:        " << Point(f.p_MNo) << " mm\n"
      << "width_mm:        " << f.width / kMm << "\n"
      << "height_mm:       " << f.height / kMm << "\n"
      << "thickness_mm:    " << f.thickness / kMm << "\n"
      << "sections (z_N mm, ridge x_N mm, lateral deg, medial deg):\n";
  for (const FacetSection& s : m.sections)
    out << "  " << std::setw(8) << s.z / kMm << " " << std::setw(8) << s.ridge_N.x() / kMm << " " << std::setw(8)
        << s.lateral_angle / kDeg << " " << std::setw(8) << s.medial_angle / kDeg << "\n";
  out << "lateral_facet_angle_deg: " << m.lateral_angle / kDeg << "\n"
      << "medial_facet_angle_deg:  " << m.medial_angle / kDeg << "\n";
}

void PrintNativePatellaReading(const NativePatellaMeshReading& r) {
  FacetAngleMeasurement m = r.facets;
  m.frame = r.frame;  // the sections were read in N; the frame is shown in the mesh's axes
  PrintFacetMeasurement(m);
  const NativePatella& n = r.patella;
  std::cout << std::fixed << std::setprecision(3)
            << "ridge_ml_offset_mm:      " << r.ridge_ml_offset / kMm << " (+ lateral of the centre)\n"
            << "ridge_apex_N_mm:         " << Point(n.ridge_apex_N) << "\n"
            << "articular_relief_mm:     " << r.articular_relief / kMm << " (90 % of its area within this of a plane)\n"
            << "articular_area_mm2:      " << r.articular_area / (kMm * kMm) << "\n"
            << "proximal_pole_N_mm:      " << Point(0.5 * (n.proximal_pole_N.medial_G + n.proximal_pole_N.lateral_G))
            << " (quadriceps tendon)\n"
            << "distal_pole_N_mm:        " << Point(0.5 * (n.distal_pole_N.medial_G + n.distal_pole_N.lateral_G))
            << " (patellar tendon)\n";
}

void PrintNativePatella(const NativePatellaParameters& p) {
  if (!p.mesh_path.empty()) {
    std::cout << "native patella from the mesh " << p.mesh_path << " (" << LengthUnitSymbol(p.mesh_unit)
              << ", lateral " << FormatSignedAxis(p.mesh_lateral_M) << ", anterior "
              << FormatSignedAxis(p.mesh_anterior_M) << ", " << (p.mesh_left_knee ? "left" : "right") << ")\n";
    PrintNativePatellaReading(LoadNativePatellaMesh(p, 0.0));
    return;
  }
  const NativePatella native = GenerateNativePatella(p, 0.0);
  std::cout << "parametric native patella (patella.native.*; lateral facet " << p.lateral_facet_angle_deg
            << " deg, medial " << p.medial_facet_angle_deg << " deg as set)\n";
  const PatellarFrame frame = FindPatellarFrame(native.body_N, Vector3::UnitX(), Vector3::UnitY(), "native patella");
  PrintFacetMeasurement(MeasureFacetAngles(native.body_N, frame, "native patella"));
}

}  // namespace kneesim::app
