#include "kneesim/implant/native_patella_mesh.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <vector>

#include "kneesim/common/error.h"
#include "kneesim/common/units.h"
#include "kneesim/geometry/mesh_validation.h"

namespace kneesim {
namespace {

using units::kDegree;
using units::kMillimetre;

std::string Mm(double metres) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << metres / kMillimetre;
  return s.str();
}

// One closed, consistently oriented, outward body, or an error naming the file.
void RequireClosedBody(const TriangleMesh& mesh, const std::string& source) {
  const MeshReport r = ValidateMesh(mesh);
  if (!r.closed) {
    std::ostringstream s;
    s << "is not a closed surface (" << r.boundary_edge_count << " boundary edges, " << r.non_manifold_edge_count
      << " non-manifold edges): a native patella must be one closed body, its articular and anterior surfaces "
         "and sides";
    throw InputError(source, "", s.str());
  }
  if (!r.ok()) {
    std::string problems;
    for (const std::string& p : r.problems) problems += (problems.empty() ? "" : "; ") + p;
    throw InputError(source, "", "cannot be a native patella: " + problems);
  }
  if (r.component_count != 1)
    throw InputError(source, "", "has " + std::to_string(r.component_count) +
                                     " separate pieces: a native patella must be one closed body");
}

void RequireSize(double value, double lo, double hi, const char* what, const std::string& source) {
  if (value >= lo && value <= hi) return;
  std::ostringstream s;
  s << "is " << Mm(value) << " mm " << what << ": not a patella's size (expected " << lo / kMillimetre << "-"
    << hi / kMillimetre << " mm; check patella.native.mesh_unit, or --unit)";
  throw InputError(source, "", s.str());
}

// The triangles of `body` facing within kArticularMaxTiltDeg of -y, as a mesh of
// their own (only the vertices they use).
TriangleMesh CalcArticularSurface(const TriangleMesh& body) {
  const double cos_max = std::cos(kArticularMaxTiltDeg * kDegree);
  TriangleMesh out;
  std::vector<std::int32_t> index(body.vertex_count(), -1);
  for (std::size_t t = 0; t < body.triangle_count(); ++t) {
    const Vector3 n = body.CalcAreaNormal(std::int32_t(t));
    if (!(-n.y() >= cos_max * n.norm()) || !(n.norm() > 0)) continue;
    std::array<std::int32_t, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      std::int32_t& i = index[body.triangles[t][k]];
      if (i < 0) {
        i = std::int32_t(out.vertices.size());
        out.vertices.push_back(body.vertices[body.triangles[t][k]]);
      }
      tri[k] = i;
    }
    out.triangles.push_back(tri);
  }
  return out;
}

// The half-width of the band about the surface's plane that holds 90 % of its area:
// a least-squares plane through the triangles' centroids (weighted by area), refitted
// twice to the triangles within the band.
double CalcRelief(const TriangleMesh& surface) {
  const std::size_t n = surface.triangle_count();
  std::vector<Vector3> centroid(n);
  std::vector<double> area(n), distance(n);
  double total = 0;
  for (std::size_t t = 0; t < n; ++t) {
    const auto i = std::int32_t(t);
    centroid[t] = (surface.vertex(i, 0) + surface.vertex(i, 1) + surface.vertex(i, 2)) / 3;
    area[t] = surface.CalcTriangleArea(i);
    total += area[t];
  }
  std::vector<char> in_band(n, 1);
  double band = 0;
  for (int pass = 0; pass < 3; ++pass) {
    double w = 0;
    Vector3 mean = Vector3::Zero();
    for (std::size_t t = 0; t < n; ++t)
      if (in_band[t]) {
        w += area[t];
        mean += area[t] * centroid[t];
      }
    mean /= w;
    Matrix3 covariance = Matrix3::Zero();
    for (std::size_t t = 0; t < n; ++t)
      if (in_band[t]) covariance += area[t] * (centroid[t] - mean) * (centroid[t] - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Matrix3> solver(covariance);
    const Vector3 normal = solver.eigenvectors().col(0);  // the least spread
    for (std::size_t t = 0; t < n; ++t) distance[t] = std::abs(normal.dot(centroid[t] - mean));
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return distance[a] < distance[b]; });
    double held = 0;
    for (std::size_t k : order) {
      held += area[k];
      band = distance[k];
      if (held >= 0.9 * total) break;
    }
    for (std::size_t t = 0; t < n; ++t) in_band[t] = distance[t] <= band;
  }
  return band;
}

// A pole's attachments (`proximal`: the top): in the sagittal section x = 0 of the
// body (in N), the end's middle, and the body's half-width near it.
AttachmentPair CalcPole(const TriangleMesh& body, bool proximal, double tendon_spread, const std::string& source) {
  const double sign = proximal ? 1 : -1;
  std::vector<Vector3> points;  // where the body's edges cross x = 0
  for (const auto& t : body.triangles)
    for (int e = 0; e < 3; ++e) {
      const Vector3 &a = body.vertices[t[e]], &b = body.vertices[t[(e + 1) % 3]];
      if ((a.x() < 0) == (b.x() < 0)) continue;
      points.push_back(a + (a.x() / (a.x() - b.x())) * (b - a));
    }
  if (points.empty()) throw InputError(source, "", "the sagittal plane through the patella's centre misses the mesh");
  double end = -INFINITY;
  for (const Vector3& p : points) end = std::max(end, sign * p.z());
  double y_lo = INFINITY, y_hi = -INFINITY;
  for (const Vector3& p : points)
    if (sign * p.z() >= end - kPoleBand) {
      y_lo = std::min(y_lo, p.y());
      y_hi = std::max(y_hi, p.y());
    }
  double x_lo = INFINITY, x_hi = -INFINITY, z_extreme = -INFINITY;
  for (const Vector3& v : body.vertices) z_extreme = std::max(z_extreme, sign * v.z());
  for (const Vector3& v : body.vertices)
    if (sign * v.z() >= z_extreme - kPoleWidthBand) {
      x_lo = std::min(x_lo, v.x());
      x_hi = std::max(x_hi, v.x());
    }
  const double half = std::min({0.5 * tendon_spread, -x_lo, x_hi});
  AttachmentPair pair;  // the _G fields hold N here, as GenerateNativePatella's
  pair.medial_G = Vector3(-half, 0.5 * (y_lo + y_hi), sign * end);
  pair.lateral_G = Vector3(half, 0.5 * (y_lo + y_hi), sign * end);
  return pair;
}

}  // namespace

NativePatellaMeshReading ExtractNativePatella(const TriangleMesh& mesh_M, const PatellaMeshAxes& axes,
                                              double tendon_spread, const std::string& source) {
  RequireClosedBody(mesh_M, source);
  NativePatellaMeshReading out;
  // The frame, a left patella's mirrored (z_N proximal whichever the side).
  out.frame = FindPatellarFrame(mesh_M, axes.lateral_M, axes.anterior_M, source);
  if (axes.left_knee) out.frame.R_MN.col(2) = -out.frame.R_MN.col(2);
  const PatellarFrame& f = out.frame;
  RequireSize(f.width, 15 * kMillimetre, 90 * kMillimetre, "wide", source);
  RequireSize(f.height, 15 * kMillimetre, 90 * kMillimetre, "high", source);
  RequireSize(f.thickness, 8 * kMillimetre, 50 * kMillimetre, "thick", source);
  NativePatella& patella = out.patella;
  TriangleMesh& body = patella.body_N;
  body.vertices.reserve(mesh_M.vertex_count());
  for (const Vector3& v : mesh_M.vertices) body.vertices.push_back(f.R_MN.transpose() * (v - f.p_MNo));
  body.triangles = mesh_M.triangles;
  if (axes.left_knee)  // a reflection: keep the normals outward
    for (auto& t : body.triangles) std::swap(t[1], t[2]);
  patella.anterior_y = 0.5 * f.thickness;

  // The contact patch, and its ridge.
  patella.articular_surface_N = CalcArticularSurface(body);
  if (patella.articular_surface_N.triangle_count() == 0)
    throw InputError(source, "",
                     "no triangle faces posterior: the mesh has no articular surface (check the anterior axis)");
  RefuseDegenerateContactMesh(patella.articular_surface_N, source);
  out.articular_area = patella.articular_surface_N.CalcArea();
  out.articular_relief = CalcRelief(patella.articular_surface_N);
  if (!(out.articular_relief >= kMinArticularRelief)) {
    throw InputError(source, "",
                     "no articular ridge found: the posterior surface is planar within " + Mm(out.articular_relief) +
                         " mm (90 % of its area; a native patella's ridge and facets stand out at least " +
                         Mm(kMinArticularRelief) + " mm): a resected patella cannot be a native one");
  }
  PatellarFrame in_n;  // N in itself
  in_n.width = f.width;
  in_n.thickness = f.thickness;
  in_n.height = f.height;
  out.facets = MeasureFacetAngles(body, in_n, source);
  for (const FacetSection& s : out.facets.sections) out.ridge_ml_offset += s.ridge_N.x() / 4;
  // The apex: the most posterior vertex (vertices tied within 1 um averaged, so a
  // symmetric mesh's apex does not depend on round-off).
  double y_min = INFINITY;
  for (const Vector3& v : patella.articular_surface_N.vertices) y_min = std::min(y_min, v.y());
  Vector3 sum = Vector3::Zero();
  int count = 0;
  for (const Vector3& v : patella.articular_surface_N.vertices)
    if (v.y() <= y_min + 1e-6) {
      sum += v;
      ++count;
    }
  patella.ridge_apex_N = sum / count;
  patella.ridge_apex_N.y() = y_min;

  patella.distal_pole_N = CalcPole(body, false, tendon_spread, source);
  patella.proximal_pole_N = CalcPole(body, true, tendon_spread, source);
  return out;
}

NativePatellaMeshReading LoadNativePatellaMesh(const NativePatellaParameters& p, double tendon_spread) {
  MeshReadOptions read;
  read.unit = p.mesh_unit;
  const TriangleMesh mesh = ReadMeshFile(p.mesh_path, read);
  PatellaMeshAxes axes;
  axes.lateral_M = p.mesh_lateral_M;
  axes.anterior_M = p.mesh_anterior_M;
  axes.left_knee = p.mesh_left_knee;
  return ExtractNativePatella(mesh, axes, tendon_spread, p.mesh_path);
}

NativePatella MakeNativePatella(const NativePatellaParameters& p, double tendon_spread) {
  if (p.mesh_path.empty()) return GenerateNativePatella(p, tendon_spread);
  return LoadNativePatellaMesh(p, tendon_spread).patella;
}

Vector3 ParseSignedAxis(const std::string& text, const std::string& source, const std::string& key) {
  std::string t = text;
  double sign = 1;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    sign = t[0] == '-' ? -1 : 1;
    t = t.substr(1);
  }
  if (t == "x") return sign * Vector3::UnitX();
  if (t == "y") return sign * Vector3::UnitY();
  if (t == "z") return sign * Vector3::UnitZ();
  throw InputError(source, key, "expected an axis +x, -x, +y, -y, +z or -z, got '" + text + "'");
}

std::string FormatSignedAxis(const Vector3& axis) {
  for (int k = 0; k < 3; ++k)
    if (axis[k] != 0) return std::string(axis[k] < 0 ? "-" : "+") + "xyz"[k];
  return "+x";
}

}  // namespace kneesim
