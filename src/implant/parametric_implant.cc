#include "kneesim/implant/parametric_implant.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "kneesim/common/error.h"
#include "kneesim/common/units.h"

namespace kneesim {
namespace {

using units::kDegree;
using units::kMillimetre;
using units::kPi;

// ---------------------------------------------------------------------------
// The parameter table: one place that names every numeric parameter.
using Member = double ParametricImplantParameters::*;
struct ParameterEntry {
  const char* name;
  Member member;
};

const std::vector<ParameterEntry>& ParameterTable() {
  using P = ParametricImplantParameters;
  static const std::vector<ParameterEntry> table = {
      {"femur_distal_radius_mm", &P::femur_distal_radius_mm},
      {"femur_distal_arc_end_deg", &P::femur_distal_arc_end_deg},
      {"femur_posterior_radius_mm", &P::femur_posterior_radius_mm},
      {"femur_posterior_arc_end_deg", &P::femur_posterior_arc_end_deg},
      {"femur_anterior_arc_start_deg", &P::femur_anterior_arc_start_deg},
      {"femur_anterior_radius_mm", &P::femur_anterior_radius_mm},
      {"femur_flange_height_mm", &P::femur_flange_height_mm},
      {"femur_thickness_mm", &P::femur_thickness_mm},
      {"femur_width_mm", &P::femur_width_mm},
      {"condyle_distance_mm", &P::condyle_distance_mm},
      {"femur_frontal_radius_mm", &P::femur_frontal_radius_mm},
      {"femur_notch_depth_mm", &P::femur_notch_depth_mm},
      {"trochlear_groove_radius_ratio", &P::trochlear_groove_radius_ratio},
      {"trochlear_groove_depth_mm", &P::trochlear_groove_depth_mm},
      {"trochlear_groove_lateral_offset_mm", &P::trochlear_groove_lateral_offset_mm},
      {"trochlear_medial_arc_deg", &P::trochlear_medial_arc_deg},
      {"trochlear_lateral_arc_deg", &P::trochlear_lateral_arc_deg},
      {"trochlear_facet_radius_mm", &P::trochlear_facet_radius_mm},
      {"trochlear_blend_start_deg", &P::trochlear_blend_start_deg},
      {"trochlear_blend_end_deg", &P::trochlear_blend_end_deg},
      {"insert_conformity_ratio", &P::insert_conformity_ratio},
      {"insert_width_mm", &P::insert_width_mm},
      {"insert_anterior_edge_mm", &P::insert_anterior_edge_mm},
      {"insert_posterior_edge_mm", &P::insert_posterior_edge_mm},
      {"insert_eminence_height_mm", &P::insert_eminence_height_mm},
      {"insert_min_thickness_mm", &P::insert_min_thickness_mm},
      {"patella_dome_diameter_mm", &P::patella_dome_diameter_mm},
      {"patella_dome_height_mm", &P::patella_dome_height_mm},
      {"patella_contact_height_mm", &P::patella_contact_height_mm},
      {"patella_length_mm", &P::patella_length_mm},
      {"patella_width_mm", &P::patella_width_mm},
      {"patella_thickness_mm", &P::patella_thickness_mm},
      {"epicondyle_outset_mm", &P::epicondyle_outset_mm},
      {"lateral_epicondyle_posterior_mm", &P::lateral_epicondyle_posterior_mm},
      {"lateral_epicondyle_proximal_mm", &P::lateral_epicondyle_proximal_mm},
      {"mcl_length_mm", &P::mcl_length_mm},
      {"lcl_length_mm", &P::lcl_length_mm},
      {"mcl_tibial_anterior_mm", &P::mcl_tibial_anterior_mm},
      {"lcl_fibular_posterior_mm", &P::lcl_fibular_posterior_mm},
      {"tendon_attachment_spread_mm", &P::tendon_attachment_spread_mm},
      {"patellar_tendon_length_ratio", &P::patellar_tendon_length_ratio},
      {"tuberosity_lateral_offset_mm", &P::tuberosity_lateral_offset_mm},
      {"tuberosity_posterior_offset_mm", &P::tuberosity_posterior_offset_mm},
      {"quadriceps_lateral_angle_deg", &P::quadriceps_lateral_angle_deg},
      {"quadriceps_posterior_angle_deg", &P::quadriceps_posterior_angle_deg},
      {"quadriceps_origin_distance_mm", &P::quadriceps_origin_distance_mm},
      {"resolution_mm", &P::resolution_mm},
      {"body_resolution_mm", &P::body_resolution_mm},
  };
  return table;
}

// ---------------------------------------------------------------------------
// Structured meshing of a parametric surface P(u, v) on a rectangle.
//
// Rows at u_j, vertices at v_i; odd rows are shifted by half a step (a triangular
// lattice, near-equilateral triangles). Row and column positions follow the surface
// metric (the largest |dP/du| over v, |dP/dv| over u) so that every surface edge
// stays below the target. Neighbouring rows are zipped, always closing the shorter of
// the two candidate edges.
using SurfaceFn = std::function<Vector3(double u, double v)>;

struct Lattice {
  std::vector<Eigen::Vector2d> uv;
  std::vector<std::array<std::int32_t, 3>> triangles;  // CCW in (u, v)
  std::vector<std::int32_t> boundary;  // closed loop, CCW in (u, v), from (u0, v0)
};

// Positions along [a, b] whose spacing, weighted by density g (sampled uniformly on
// [a, b]), is at most `step`: the ends, and interior points at cumulative fractions
// (i + phase) / n. phase = 0.5 shifts a row by half a step (the triangular lattice).
std::vector<double> MetricSamples(const std::vector<double>& g, double a, double b, double step,
                                  double phase = 0.0, int min_count = 1) {
  const int n = int(g.size()) - 1;
  std::vector<double> cumulative(n + 1, 0.0);
  const double h = (b - a) / n;
  for (int k = 0; k < n; ++k) cumulative[k + 1] = cumulative[k] + h * std::max(g[k], g[k + 1]);
  const int count = std::max(min_count, int(std::ceil(cumulative[n] / step)));
  std::vector<double> targets;
  targets.push_back(0.0);
  for (int i = 0; i < count; ++i) {
    const double f = (i + phase) / count;
    if (f > 0.0) targets.push_back(cumulative[n] * f);
  }
  targets.push_back(cumulative[n]);
  std::vector<double> out;
  int k = 0;
  for (double target : targets) {
    while (k < n - 1 && cumulative[k + 1] < target) ++k;
    const double span = cumulative[k + 1] - cumulative[k];
    const double t = span > 0 ? (target - cumulative[k]) / span : 0.0;
    out.push_back(a + h * (k + std::clamp(t, 0.0, 1.0)));
  }
  out.front() = a;
  out.back() = b;
  return out;
}

// Triangulates the strip between polylines A (lower) and B (upper), appending CCW
// triangles (seen with A below B and both running left to right).
void Zip(const std::vector<Vector3>& pos, const std::vector<std::int32_t>& A,
         const std::vector<std::int32_t>& B, std::vector<std::array<std::int32_t, 3>>* out) {
  std::size_t i = 0;
  std::size_t j = 0;
  while (i + 1 < A.size() || j + 1 < B.size()) {
    bool advance_a;
    if (i + 1 == A.size()) {
      advance_a = false;
    } else if (j + 1 == B.size()) {
      advance_a = true;
    } else {
      advance_a = (pos[A[i + 1]] - pos[B[j]]).squaredNorm() <=
                  (pos[A[i]] - pos[B[j + 1]]).squaredNorm();
    }
    if (advance_a) {
      out->push_back({A[i], B[j], A[i + 1]});
      ++i;
    } else {
      out->push_back({A[i], B[j], B[j + 1]});
      ++j;
    }
  }
}

double MaxEdgeLength(const std::vector<Vector3>& pos,
                     const std::vector<std::array<std::int32_t, 3>>& triangles) {
  double longest = 0;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) longest = std::max(longest, (pos[t[k]] - pos[t[(k + 1) % 3]]).norm());
  return longest;
}

// One attempt: rows spaced (sqrt 3 / 2) safety edge apart along the surface, and along
// each row vertices safety edge apart, shifted by half a step on odd rows.
Lattice MakeLatticeOnce(const SurfaceFn& P, double u0, double u1, double v0, double v1,
                        double edge, double safety, std::vector<Vector3>* pos) {
  constexpr int kProbes = 240;
  const double du = (u1 - u0) / kProbes;
  const double dv = (v1 - v0) / kProbes;
  const auto speed_u = [&](double u, double v) {
    const double a = std::max(u - 1e-4 * du, u0), b = std::min(u + 1e-4 * du, u1);
    return (P(b, v) - P(a, v)).norm() / (b - a);
  };
  const auto speed_v = [&](double u, double v) {
    const double a = std::max(v - 1e-4 * dv, v0), b = std::min(v + 1e-4 * dv, v1);
    return (P(u, b) - P(u, a)).norm() / (b - a);
  };
  std::vector<double> gu(kProbes + 1, 0.0);
  for (int i = 0; i <= kProbes; ++i)
    for (int k = 0; k <= kProbes; k += 4) gu[i] = std::max(gu[i], speed_u(u0 + i * du, v0 + k * dv));
  const std::vector<double> us = MetricSamples(gu, u0, u1, safety * edge * std::sqrt(3.0) / 2);

  // The metric along v near each row (at the row and halfway to its neighbours); every
  // row gets the same number of steps, so odd rows stay shifted by half a step.
  std::vector<std::vector<double>> gvs(us.size(), std::vector<double>(kProbes + 1, 0.0));
  int count = 1;
  for (std::size_t j = 0; j < us.size(); ++j) {
    const double ua = j > 0 ? 0.5 * (us[j - 1] + us[j]) : us[j];
    const double ub = j + 1 < us.size() ? 0.5 * (us[j] + us[j + 1]) : us[j];
    double total = 0;
    for (int k = 0; k <= kProbes; ++k) {
      const double v = v0 + k * dv;
      gvs[j][k] = std::max({speed_v(ua, v), speed_v(us[j], v), speed_v(ub, v)});
      if (k > 0) total += dv * std::max(gvs[j][k], gvs[j][k - 1]);
    }
    count = std::max(count, int(std::ceil(total / (safety * edge))));
  }
  Lattice lattice;
  pos->clear();
  std::vector<std::vector<std::int32_t>> rows(us.size());
  for (std::size_t j = 0; j < us.size(); ++j) {
    const std::vector<double> row_v =
        MetricSamples(gvs[j], v0, v1, safety * edge, 0.5 * (j % 2), count);
    for (double v : row_v) {
      rows[j].push_back(std::int32_t(lattice.uv.size()));
      lattice.uv.emplace_back(us[j], v);
      pos->push_back(P(us[j], v));
    }
  }
  for (std::size_t j = 0; j + 1 < rows.size(); ++j) Zip(*pos, rows[j], rows[j + 1], &lattice.triangles);
  // Boundary, counterclockwise in (u, v): v = v0 side with u increasing, then the last
  // row with v increasing, then v = v1 with u decreasing, then the first row back.
  auto& b = lattice.boundary;
  for (std::size_t j = 0; j < rows.size(); ++j) b.push_back(rows[j].front());
  for (std::size_t i = 1; i < rows.back().size(); ++i) b.push_back(rows.back()[i]);
  for (std::size_t j = rows.size() - 1; j-- > 0;) b.push_back(rows[j].back());
  for (std::size_t i = rows.front().size() - 2; i > 0; --i) b.push_back(rows.front()[i]);
  return lattice;
}

// A lattice whose longest edge is at most `edge`: the spacing starts at 0.92 edge and
// shrinks where the parameter lines are skewed on the surface until the bound holds.
Lattice MakeLattice(const SurfaceFn& P, double u0, double u1, double v0, double v1,
                    double edge) {
  double safety = 0.92;
  std::vector<Vector3> pos;
  Lattice lattice;
  for (int attempt = 0; attempt < 6; ++attempt) {
    lattice = MakeLatticeOnce(P, u0, u1, v0, v1, edge, safety, &pos);
    const double longest = MaxEdgeLength(pos, lattice.triangles);
    if (longest <= edge) break;
    safety *= 0.98 * edge / longest;
  }
  return lattice;
}

// Orientation: rows are zipped counterclockwise in the (u, v) plane (u first), and
// the boundary runs counterclockwise too, so EvaluateLattice(flip = false) yields
// normals along dP/du x dP/dv.
TriangleMesh EvaluateLattice(const Lattice& lattice, const SurfaceFn& P, bool flip) {
  TriangleMesh mesh;
  mesh.vertices.reserve(lattice.uv.size());
  for (const auto& uv : lattice.uv) mesh.vertices.push_back(P(uv.x(), uv.y()));
  mesh.triangles = lattice.triangles;
  if (flip)
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

// A closed body from two evaluations of one lattice: `outer` (kept) and `inner`
// (flipped), joined along the boundary by a wall.
TriangleMesh ClosedShell(const Lattice& lattice, const SurfaceFn& outer, const SurfaceFn& inner,
                         bool outer_flip) {
  TriangleMesh a = EvaluateLattice(lattice, outer, outer_flip);
  TriangleMesh b = EvaluateLattice(lattice, inner, !outer_flip);
  const auto offset = std::int32_t(a.vertices.size());
  a.Append(b);
  std::vector<std::int32_t> la = lattice.boundary;
  std::vector<std::int32_t> lb;
  for (std::int32_t k : lattice.boundary) lb.push_back(k + offset);
  la.push_back(la.front());
  lb.push_back(lb.front());
  std::vector<std::array<std::int32_t, 3>> wall;
  // Each wall triangle uses its boundary edge opposite to the face it joins.
  if (!outer_flip) {
    Zip(a.vertices, la, lb, &wall);
  } else {
    Zip(a.vertices, lb, la, &wall);
  }
  a.triangles.insert(a.triangles.end(), wall.begin(), wall.end());
  return a;
}

// A stack of closed rings (each starting at azimuth 0, running counterclockwise about
// `axis`), zipped in order; a ring of one vertex is a pole.
TriangleMesh RingStack(const std::vector<std::vector<Vector3>>& rings) {
  TriangleMesh mesh;
  std::vector<std::vector<std::int32_t>> index(rings.size());
  for (std::size_t r = 0; r < rings.size(); ++r) {
    for (const Vector3& p : rings[r]) {
      index[r].push_back(std::int32_t(mesh.vertices.size()));
      mesh.vertices.push_back(p);
    }
    if (index[r].size() > 1) index[r].push_back(index[r].front());
  }
  for (std::size_t r = 0; r + 1 < rings.size(); ++r) Zip(mesh.vertices, index[r], index[r + 1], &mesh.triangles);
  return mesh;
}

// Removes unused vertices.
TriangleMesh Compact(const TriangleMesh& in) {
  std::vector<std::int32_t> map(in.vertices.size(), -1);
  TriangleMesh out;
  for (const auto& t : in.triangles) {
    std::array<std::int32_t, 3> nt;
    for (int c = 0; c < 3; ++c) {
      if (map[t[c]] < 0) {
        map[t[c]] = std::int32_t(out.vertices.size());
        out.vertices.push_back(in.vertices[t[c]]);
      }
      nt[c] = map[t[c]];
    }
    out.triangles.push_back(nt);
  }
  return out;
}

// ---------------------------------------------------------------------------
// The femoral sagittal reference curve Gamma, arc length s from the posterior end.
// Profile angle alpha: the outward normal is u(alpha) = (0, -sin a, -cos a).
class SagittalCurve {
 public:
  SagittalCurve(const ParametricImplantParameters& p, const Vector3& C) {
    Rd_ = p.femur_distal_radius_mm * kMillimetre;
    Rp_ = p.femur_posterior_radius_mm * kMillimetre;
    Ra_ = p.femur_anterior_radius_mm * kMillimetre;
    a_pe_ = p.femur_posterior_arc_end_deg * kDegree;
    a_1_ = p.femur_distal_arc_end_deg * kDegree;
    a_a_ = p.femur_anterior_arc_start_deg * kDegree;
    C_ = C;
    Cp_ = C + (Rd_ - Rp_) * U(a_1_);
    Ca_ = C + (Rd_ - Ra_) * U(a_a_);
    s1_ = Rp_ * (a_pe_ - a_1_);
    s2_ = s1_ + Rd_ * (a_1_ - a_a_);
    s3_ = s2_ + Ra_ * (a_a_ + kPi / 2);
    flange_start_ = Ca_ + Ra_ * U(-kPi / 2);
    const double top = C.z() + p.femur_flange_height_mm * kMillimetre;
    length_ = s3_ + (top - flange_start_.z());
  }
  static Vector3 U(double a) { return {0.0, -std::sin(a), -std::cos(a)}; }
  double length() const { return length_; }
  double flange_y() const { return flange_start_.y(); }
  double flange_start_z() const { return flange_start_.z(); }

  // Profile angle at s (on the flange: -90 deg minus the flange distance in R_a units,
  // so that angle-based blending keeps working monotonically).
  double Angle(double s) const {
    if (s < s1_) return a_pe_ - s / Rp_;
    if (s < s2_) return a_1_ - (s - s1_) / Rd_;
    if (s < s3_) return a_a_ - (s - s2_) / Ra_;
    return -kPi / 2 - (s - s3_) / Ra_;
  }
  // s at a profile angle (inverse of Angle).
  double ArcLengthAt(double a) const {
    if (a > a_1_) return (a_pe_ - a) * Rp_;
    if (a > a_a_) return s1_ + (a_1_ - a) * Rd_;
    if (a > -kPi / 2) return s2_ + (a_a_ - a) * Ra_;
    return s3_ + (-kPi / 2 - a) * Ra_;
  }
  Vector3 Point(double s) const {
    if (s < s1_) return Cp_ + Rp_ * U(Angle(s));
    if (s < s2_) return C_ + Rd_ * U(Angle(s));
    if (s < s3_) return Ca_ + Ra_ * U(Angle(s));
    return flange_start_ + Vector3(0, 0, s - s3_);
  }
  Vector3 Normal(double s) const { return s < s3_ ? U(Angle(s)) : Vector3(0, 1, 0); }

 private:
  double Rd_, Rp_, Ra_, a_pe_, a_1_, a_a_;
  Vector3 C_, Cp_, Ca_, flange_start_;
  double s1_, s2_, s3_, length_;
};

double SmoothStep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Everything the femoral surface needs, in metres and radians.
struct FemurShape {
  double Rf, xc, notch, Rg, Dg, xg, phi_m, phi_l, rf, half_width;
  double blend_s0, blend_s1;

  // Condylar frontal height (outward positive, 0 at the crests).
  double Condylar(double x) const {
    const double d = std::abs(std::abs(x) - xc);
    double h = -notch;
    if (d < Rf) h = std::max(h, -(Rf - std::sqrt(Rf * Rf - d * d)));
    return h;
  }
  bool InNotch(double x) const { return Condylar(x) <= -notch + 1e-12; }
  // Trochlear frontal height: groove circle then convex facet.
  double Trochlear(double x) const {
    const double d = std::abs(x - xg);
    const double phi = x >= xg ? phi_l : phi_m;
    const double w = Rg * std::sin(phi);
    if (d <= w) return -Dg + Rg - std::sqrt(Rg * Rg - d * d);
    const double Hw = -Dg + Rg * (1 - std::cos(phi));
    const double cd = w + rf * std::sin(phi);
    const double cH = Hw - rf * std::cos(phi);
    const double e = std::min(std::abs(d - cd), rf);
    return cH + std::sqrt(rf * rf - e * e);
  }
  double Blend(double s) const { return SmoothStep((s - blend_s0) / (blend_s1 - blend_s0)); }
  double Height(double s, double x) const {
    const double b = Blend(s);
    return (1 - b) * Condylar(x) + b * Trochlear(x);
  }
};

Vector3 SolveBelow(const Vector3& top, double dx, double dy, double length,
                   const std::string& what) {
  const double r2 = length * length - dx * dx - dy * dy;
  if (!(r2 > 0)) {
    throw InputError("parametric implant", what,
                     "the length is too short for the attachment offsets");
  }
  return top + Vector3(dx, dy, -std::sqrt(r2));
}

}  // namespace

double SizeScaleFactor(int size) {
  if (size < 3 || size > 5) {
    throw InputError("parametric implant", "size",
                     "size " + std::to_string(size) + " is not in the family (3, 4, 5)");
  }
  return 1.0 + 0.06 * (size - 4);
}

ParametricImplantParameters ParametersForSize(int size) {
  const double s = SizeScaleFactor(size);
  ParametricImplantParameters p;
  p.size = size;
  p.name = "kneesim-uc-size" + std::to_string(size);
  for (const auto& entry : ParameterTable()) {
    const std::string name = entry.name;
    const bool length = name.size() > 3 && name.compare(name.size() - 3, 3, "_mm") == 0;
    if (!length || name == "insert_min_thickness_mm" || name == "resolution_mm" ||
        name == "body_resolution_mm")
      continue;
    p.*entry.member *= s;
  }
  return p;
}

std::vector<std::pair<std::string, double>> ListParameters(const ParametricImplantParameters& p) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& entry : ParameterTable()) out.emplace_back(entry.name, p.*entry.member);
  return out;
}

void SetParameter(ParametricImplantParameters* p, const std::string& key, double value,
                  const std::string& source) {
  for (const auto& entry : ParameterTable()) {
    if (key == entry.name) {
      p->*entry.member = value;
      return;
    }
  }
  throw InputError(source, key, "unknown implant parameter '" + key + "'");
}

void ValidateParameters(const ParametricImplantParameters& p) {
  auto fail = [](const std::string& key, double value, const std::string& why) {
    std::ostringstream msg;
    msg << key << " = " << value << ": " << why;
    throw InputError("parametric implant", key, msg.str());
  };
  for (const auto& entry : ParameterTable()) {
    const std::string name = entry.name;
    const double v = p.*entry.member;
    if (!std::isfinite(v)) fail(name, v, "not a finite number");
    const bool may_be_signed = name == "femur_anterior_arc_start_deg" ||
                               name == "trochlear_blend_start_deg" ||
                               name == "trochlear_blend_end_deg" ||
                               name == "trochlear_groove_lateral_offset_mm" ||
                               name == "patella_contact_height_mm" ||
                               name == "insert_posterior_edge_mm" ||
                               name == "quadriceps_lateral_angle_deg" ||
                               name == "quadriceps_posterior_angle_deg" ||
                               name == "lateral_epicondyle_posterior_mm" ||
                               name == "lateral_epicondyle_proximal_mm" ||
                               name == "mcl_tibial_anterior_mm" ||
                               name == "lcl_fibular_posterior_mm" ||
                               name == "tuberosity_lateral_offset_mm" ||
                               name == "tuberosity_posterior_offset_mm";
    if (!may_be_signed && !(v > 0)) fail(name, v, "must be positive");
  }
  if (!(p.resolution_mm >= 0.5 && p.resolution_mm <= 5.0))
    fail("resolution_mm", p.resolution_mm, "must be in [0.5, 5] mm");
  if (!(p.body_resolution_mm >= 0.5 && p.body_resolution_mm <= 10.0))
    fail("body_resolution_mm", p.body_resolution_mm, "must be in [0.5, 10] mm");
  if (!(p.femur_posterior_radius_mm < p.femur_distal_radius_mm))
    fail("femur_posterior_radius_mm", p.femur_posterior_radius_mm,
         "must be below femur_distal_radius_mm (a J-curve)");
  if (!(p.femur_anterior_radius_mm < p.femur_distal_radius_mm))
    fail("femur_anterior_radius_mm", p.femur_anterior_radius_mm,
         "must be below femur_distal_radius_mm");
  if (!(p.femur_distal_arc_end_deg > 0 && p.femur_distal_arc_end_deg < p.femur_posterior_arc_end_deg &&
        p.femur_posterior_arc_end_deg < 180))
    fail("femur_posterior_arc_end_deg", p.femur_posterior_arc_end_deg,
         "need 0 < femur_distal_arc_end_deg < femur_posterior_arc_end_deg < 180");
  if (!(p.femur_anterior_arc_start_deg < 0 && p.femur_anterior_arc_start_deg > -90))
    fail("femur_anterior_arc_start_deg", p.femur_anterior_arc_start_deg, "must be in (-90, 0)");
  if (!(p.trochlear_blend_start_deg < 0 &&
        p.trochlear_blend_end_deg < p.trochlear_blend_start_deg))
    fail("trochlear_blend_end_deg", p.trochlear_blend_end_deg,
         "need trochlear_blend_end_deg < trochlear_blend_start_deg < 0");
  if (!(p.femur_notch_depth_mm + p.femur_thickness_mm < 0.95 * p.femur_posterior_radius_mm))
    fail("femur_notch_depth_mm", p.femur_notch_depth_mm,
         "notch depth + thickness must stay below the posterior radius");
  if (!(p.condyle_distance_mm < p.femur_width_mm))
    fail("condyle_distance_mm", p.condyle_distance_mm, "must be below femur_width_mm");
  if (!(p.femur_frontal_radius_mm > 0.5 * (p.femur_width_mm - p.condyle_distance_mm)))
    fail("femur_frontal_radius_mm", p.femur_frontal_radius_mm,
         "must exceed the condyle's overhang (femur_width_mm - condyle_distance_mm) / 2");
  if (!(p.insert_conformity_ratio > 0.5 && p.insert_conformity_ratio <= 1.0))
    fail("insert_conformity_ratio", p.insert_conformity_ratio, "must be in (0.5, 1]");
  if (!(p.femur_frontal_radius_mm / p.insert_conformity_ratio >
        0.5 * (p.insert_width_mm - p.condyle_distance_mm)))
    fail("insert_width_mm", p.insert_width_mm, "too wide for the insert's frontal radius");
  if (!(p.patella_dome_height_mm < 0.5 * p.patella_dome_diameter_mm))
    fail("patella_dome_height_mm", p.patella_dome_height_mm,
         "must be below the dome radius (a cap smaller than a hemisphere)");
  if (!(p.patella_thickness_mm > p.patella_dome_height_mm + 1.0))
    fail("patella_thickness_mm", p.patella_thickness_mm, "must exceed the dome height by 1 mm");
  if (!(p.trochlear_groove_radius_ratio >= 1.0))
    fail("trochlear_groove_radius_ratio", p.trochlear_groove_radius_ratio,
         "must be at least 1 (a groove tighter than the dome would pinch it)");
  if (!(p.trochlear_medial_arc_deg < 80 && p.trochlear_lateral_arc_deg < 80))
    fail("trochlear_lateral_arc_deg", p.trochlear_lateral_arc_deg, "arc angles must be below 80");
  if (!(p.insert_posterior_edge_mm < 0 && p.insert_anterior_edge_mm > 0))
    fail("insert_posterior_edge_mm", p.insert_posterior_edge_mm,
         "the insert must span the dwell points (posterior edge < 0 < anterior edge)");
}

namespace {

// What the parts share: the resolutions, the femur's sagittal curve and frontal shape
// about C, and the dome's sphere.
struct ParametricGeometry {
  explicit ParametricGeometry(const ParametricImplantParameters& p);
  double edge, body_edge;  ///< m: articular and body mesh resolutions
  double Rd;               ///< m: distal sagittal radius
  Vector3 C;               ///< the femur's lowest points sit on the dwell points
  SagittalCurve gamma;
  double dome_a, dome_h, Rs;  ///< m: dome base radius, height, sphere radius
  FemurShape shape;
};

ParametricGeometry::ParametricGeometry(const ParametricImplantParameters& p)
    : edge(p.resolution_mm * kMillimetre),
      body_edge(std::max(p.body_resolution_mm, p.resolution_mm) * kMillimetre),
      Rd(p.femur_distal_radius_mm * kMillimetre),
      C(0.0, 0.0, Rd),
      gamma(p, C),
      dome_a(0.5 * p.patella_dome_diameter_mm * kMillimetre),
      dome_h(p.patella_dome_height_mm * kMillimetre),
      // Dome sphere radius from its base radius a and height h: R = (a^2 + h^2) / 2h.
      Rs((dome_a * dome_a + dome_h * dome_h) / (2 * dome_h)) {
  const double mm = kMillimetre;
  shape.Rf = p.femur_frontal_radius_mm * mm;
  shape.xc = 0.5 * p.condyle_distance_mm * mm;
  shape.notch = p.femur_notch_depth_mm * mm;
  shape.Rg = Rs * p.trochlear_groove_radius_ratio;
  shape.Dg = p.trochlear_groove_depth_mm * mm;
  shape.xg = p.trochlear_groove_lateral_offset_mm * mm;
  shape.phi_m = p.trochlear_medial_arc_deg * kDegree;
  shape.phi_l = p.trochlear_lateral_arc_deg * kDegree;
  shape.rf = p.trochlear_facet_radius_mm * mm;
  shape.half_width = 0.5 * p.femur_width_mm * mm;
  shape.blend_s0 = gamma.ArcLengthAt(p.trochlear_blend_start_deg * kDegree);
  shape.blend_s1 = gamma.ArcLengthAt(p.trochlear_blend_end_deg * kDegree);
}

// The femoral component: the articular patch (all but the condylar notch) and the
// closed shell of the component's thickness.
ImplantPart MakeFemoralComponent(const ParametricImplantParameters& p, const ParametricGeometry& g) {
  const double t_femur = p.femur_thickness_mm * kMillimetre;
  const SagittalCurve& gamma = g.gamma;
  const FemurShape& shape = g.shape;
  const SurfaceFn femur_outer = [&](double s, double x) -> Vector3 {
    return Vector3(x, 0, 0) + gamma.Point(s) + shape.Height(s, x) * gamma.Normal(s);
  };
  const SurfaceFn femur_inner = [&](double s, double x) -> Vector3 {
    return Vector3(x, 0, 0) + gamma.Point(s) + (shape.Height(s, x) - t_femur) * gamma.Normal(s);
  };
  // u = s (posterior to anterior), v = x: dP/ds x dP/dx is outward.
  const double L = gamma.length();
  const double W2 = shape.half_width;
  const Lattice fine = MakeLattice(femur_outer, 0.0, L, -W2, W2, g.edge);
  TriangleMesh outer = EvaluateLattice(fine, femur_outer, false);
  TriangleMesh patch;
  patch.vertices = outer.vertices;
  for (const auto& t : outer.triangles) {
    bool all_notch = true;
    for (int k = 0; k < 3; ++k) {
      const auto& uv = fine.uv[t[k]];
      all_notch = all_notch && shape.Blend(uv.x()) < 0.5 && shape.InNotch(uv.y());
    }
    if (!all_notch) patch.triangles.push_back(t);
  }
  ImplantPart part;
  part.name = "femoral_component";
  part.contact_surface_G = Compact(patch);
  const Lattice coarse = MakeLattice(femur_outer, 0.0, L, -W2, W2, g.body_edge);
  part.body_G = ClosedShell(coarse, femur_outer, femur_inner, false);
  return part;
}

// The tibial insert: two dishes conforming to the condyles by the conformity ratio,
// over a flat base at the minimum thickness.
ImplantPart MakeTibialInsert(const ParametricImplantParameters& p, const ParametricGeometry& g) {
  const double mm = kMillimetre;
  const double c = p.insert_conformity_ratio;
  const double Ris = g.Rd / c;
  const double Rif = g.shape.Rf / c;
  const double emin = p.insert_eminence_height_mm * mm;
  const double Wi2 = 0.5 * p.insert_width_mm * mm;
  const double y_post = p.insert_posterior_edge_mm * mm;
  const double y_ant = p.insert_anterior_edge_mm * mm;
  const double t_insert = p.insert_min_thickness_mm * mm;
  const double xc = g.shape.xc;
  // Frontal rise of the dish from the dwell level; the sagittal dish is a circle of
  // radius Ris about an x axis through (0, 0, Ris) shrunk by that rise (a torus).
  const auto insert_top = [=](double x, double y) -> Vector3 {
    const double d = std::abs(std::abs(x) - xc);
    double h = emin;
    if (d < Rif) h = std::min(h, Rif - std::sqrt(Rif * Rif - d * d));
    const double rho = Ris - h;
    return Vector3(x, y, Ris - std::sqrt(rho * rho - y * y));
  };
  const SurfaceFn insert_bottom = [=](double x, double y) { return Vector3(x, y, -t_insert); };
  // u = x, v = y: dP/du x dP/dv = x x y = +z, upward.
  ImplantPart part;
  part.name = "tibial_insert";
  const Lattice fine = MakeLattice(insert_top, -Wi2, Wi2, y_post, y_ant, g.edge);
  part.contact_surface_G = EvaluateLattice(fine, insert_top, false);
  const Lattice coarse = MakeLattice(insert_top, -Wi2, Wi2, y_post, y_ant, g.body_edge);
  part.body_G = ClosedShell(coarse, insert_top, insert_bottom, false);
  return part;
}

// Where the patella sits: the dome's sphere centre S and the bone's planes (y).
struct PatellaPlacement {
  Vector3 S;
  double theta_max = 0.0;  ///< the dome's half angle at S, rad
  double apex_y = 0.0, base_y = 0.0, anterior_y = 0.0;  ///< m
  double half_length = 0.0, half_width = 0.0;           ///< m, the bone's outline
};

// The dome sphere centre S lies on the groove's axis (full congruency) at the chosen
// height, touching the groove bottom: S_y = groove bottom + Rs.
PatellaPlacement PlacePatella(const ParametricImplantParameters& p, const ParametricGeometry& g) {
  const double mm = kMillimetre;
  PatellaPlacement pp;
  const double groove_bottom_y = g.gamma.flange_y() - g.shape.Dg;
  pp.S = Vector3(g.shape.xg, groove_bottom_y + g.Rs, g.C.z() + p.patella_contact_height_mm * mm);
  if (!(pp.S.z() - g.gamma.flange_start_z() > 0)) {
    throw InputError("parametric implant", "patella_contact_height_mm",
                     "the dome must touch the straight anterior flange (raise it)");
  }
  pp.theta_max = std::asin(g.dome_a / g.Rs);
  pp.apex_y = pp.S.y() - g.Rs;
  pp.base_y = pp.S.y() - g.Rs * std::cos(pp.theta_max);
  pp.anterior_y = pp.apex_y + p.patella_thickness_mm * mm;
  pp.half_length = 0.5 * p.patella_length_mm * mm;
  pp.half_width = 0.5 * p.patella_width_mm * mm;
  return pp;
}

// The button: a spherical cap (apex toward -y) and its body, the cap closed by its
// flat base.
ImplantPart MakePatellarButton(const ParametricGeometry& g, const PatellaPlacement& pp) {
  const Vector3& S = pp.S;
  const double Rs = g.Rs, theta_max = pp.theta_max;
  // Cap: apex toward -y; e1 = x, e2 = z, e3 = -y (right-handed).
  const auto cap_rings = [&](double target, double safety) {
    std::vector<std::vector<Vector3>> rings;
    const int K = std::max(2, int(std::ceil(Rs * theta_max / (safety * target * std::sqrt(3.0) / 2))));
    for (int k = 0; k <= K; ++k) {
      const double th = theta_max * k / K;
      const double r = Rs * std::sin(th);
      const int n = k == 0 ? 1 : std::max(6, int(std::ceil(2 * kPi * r / (safety * target))));
      std::vector<Vector3> ring;
      for (int i = 0; i < n; ++i) {
        const double ph = 2 * kPi * i / n;
        ring.push_back(S + Rs * (std::sin(th) * (std::cos(ph) * Vector3::UnitX() + std::sin(ph) * Vector3::UnitZ()) -
                                 std::cos(th) * Vector3::UnitY()));
      }
      rings.push_back(ring);
    }
    return rings;
  };
  ImplantPart part;
  part.name = "patellar_button";
  // Shrink the spacing until the longest edge is within the resolution.
  double safety = 0.9;
  for (int attempt = 0; attempt < 6; ++attempt) {
    TriangleMesh cap = RingStack(cap_rings(g.edge, safety));
    const double longest = MaxEdgeLength(cap.vertices, cap.triangles);
    part.contact_surface_G = std::move(cap);
    if (longest <= g.edge) break;
    safety *= 0.98 * g.edge / longest;
  }
  // Body: cap, then the flat base disk from the rim in to its centre.
  std::vector<std::vector<Vector3>> rings = cap_rings(g.body_edge, 0.9);
  const Vector3 base_centre = S - Rs * std::cos(theta_max) * Vector3::UnitY();
  const int D = std::max(1, int(std::ceil(g.dome_a / g.body_edge)));
  for (int k = D - 1; k >= 0; --k) {
    const double f = double(k) / D;
    const int n = k == 0 ? 1 : std::max(6, int(std::ceil(2 * kPi * g.dome_a * f / (0.9 * g.body_edge))));
    std::vector<Vector3> ring;
    for (int i = 0; i < n; ++i) {
      const double ph = 2 * kPi * i / n;
      ring.push_back(base_centre + g.dome_a * f * (std::cos(ph) * Vector3::UnitX() + std::sin(ph) * Vector3::UnitZ()));
    }
    rings.push_back(ring);
  }
  part.body_G = RingStack(rings);
  return part;
}

// The patella bone (display only): an elliptic slab from the dome's base plane to the
// anterior surface.
ImplantPart MakePatellaBone(const ParametricGeometry& g, const PatellaPlacement& pp) {
  const auto ellipse = [&](double f, double y, double target) {
    const double perimeter =
        2 * kPi * std::sqrt(0.5 * (pp.half_length * pp.half_length + pp.half_width * pp.half_width)) * f;
    const int n = f == 0 ? 1 : std::max(8, int(std::ceil(perimeter / (0.9 * target))));
    std::vector<Vector3> ring;
    for (int i = 0; i < n; ++i) {
      const double ph = 2 * kPi * i / n;
      ring.push_back(
          Vector3(pp.S.x() + f * pp.half_width * std::cos(ph), y, pp.S.z() + f * pp.half_length * std::sin(ph)));
    }
    return ring;
  };
  std::vector<std::vector<Vector3>> rings;
  const int D = std::max(1, int(std::ceil(pp.half_width / g.body_edge)));
  for (int k = 0; k <= D; ++k) rings.push_back(ellipse(double(k) / D, pp.base_y, g.body_edge));
  for (int k = D; k >= 0; --k) rings.push_back(ellipse(double(k) / D, pp.anterior_y, g.body_edge));
  ImplantPart part;
  part.name = "patella_bone";
  part.body_G = RingStack(rings);
  // Display only: the bone's contact surface is its whole body.
  part.contact_surface_G = part.body_G;
  return part;
}

// The soft tissues' attachments, the dwell points, C and the patella's centre.
ImplantLandmarks PlaceLandmarks(const ParametricImplantParameters& p, const ParametricGeometry& g,
                                const PatellaPlacement& pp) {
  const double mm = kMillimetre;
  const double xc = g.shape.xc, W2 = g.shape.half_width;
  const double Wi2 = 0.5 * p.insert_width_mm * mm;
  const Vector3& S = pp.S;
  ImplantLandmarks l;
  l.p_GC = g.C;
  l.dwell_point_medial_G = Vector3(-xc, 0, 0);
  l.dwell_point_lateral_G = Vector3(xc, 0, 0);
  l.femoral_epicondyle_medial_G = g.C + Vector3(-(W2 + p.epicondyle_outset_mm * mm), 0, 0);
  l.femoral_epicondyle_lateral_G = g.C + Vector3(W2 + p.epicondyle_outset_mm * mm, -p.lateral_epicondyle_posterior_mm * mm,
                                                 p.lateral_epicondyle_proximal_mm * mm);
  // MCL on the medial tibial metaphysis at the insert's medial edge; LCL on the
  // fibular head just outside the insert's lateral edge, posterior.
  l.tibial_mcl_attachment_G = SolveBelow(l.femoral_epicondyle_medial_G, -Wi2 - l.femoral_epicondyle_medial_G.x(),
                                         p.mcl_tibial_anterior_mm * mm, p.mcl_length_mm * mm, "mcl_length_mm");
  l.tibial_lcl_attachment_G =
      SolveBelow(l.femoral_epicondyle_lateral_G, Wi2 + 2 * mm - l.femoral_epicondyle_lateral_G.x(),
                 -p.lcl_fibular_posterior_mm * mm - l.femoral_epicondyle_lateral_G.y(), p.lcl_length_mm * mm,
                 "lcl_length_mm");
  const double spread2 = 0.5 * p.tendon_attachment_spread_mm * mm;
  const double bone_mid_y = 0.5 * (pp.base_y + pp.anterior_y);
  const double pole_dz = pp.half_length * std::sqrt(std::max(0.0, 1 - std::pow(spread2 / pp.half_width, 2)));
  l.patella_centre_G = Vector3(S.x(), 0.5 * (pp.apex_y + pp.anterior_y), S.z());
  l.patella_distal_pole.medial_G = Vector3(S.x() - spread2, bone_mid_y, S.z() - pole_dz);
  l.patella_distal_pole.lateral_G = Vector3(S.x() + spread2, bone_mid_y, S.z() - pole_dz);
  l.patella_proximal_pole.medial_G = Vector3(S.x() - spread2, bone_mid_y, S.z() + pole_dz);
  l.patella_proximal_pole.lateral_G = Vector3(S.x() + spread2, bone_mid_y, S.z() + pole_dz);
  const double tendon_length = p.patellar_tendon_length_ratio * p.patella_length_mm * mm;
  for (int side = 0; side < 2; ++side) {
    const Vector3& pole = side == 0 ? l.patella_distal_pole.medial_G : l.patella_distal_pole.lateral_G;
    Vector3& tt = side == 0 ? l.tibial_tuberosity.medial_G : l.tibial_tuberosity.lateral_G;
    tt = SolveBelow(pole, p.tuberosity_lateral_offset_mm * mm, -p.tuberosity_posterior_offset_mm * mm, tendon_length,
                    "patellar_tendon_length_ratio");
  }
  const Vector3 quad_dir = Vector3(std::tan(p.quadriceps_lateral_angle_deg * kDegree),
                                   -std::tan(p.quadriceps_posterior_angle_deg * kDegree), 1.0)
                               .normalized();
  l.quadriceps_origin.medial_G = l.patella_proximal_pole.medial_G + p.quadriceps_origin_distance_mm * mm * quad_dir;
  l.quadriceps_origin.lateral_G = l.patella_proximal_pole.lateral_G + p.quadriceps_origin_distance_mm * mm * quad_dir;
  return l;
}

}  // namespace

ImplantDescription GenerateParametricImplant(const ParametricImplantParameters& p) {
  ValidateParameters(p);
  const ParametricGeometry g(p);
  ImplantDescription implant;
  implant.name = p.name;
  implant.source = "built-in";
  implant.femoral_component = MakeFemoralComponent(p, g);
  implant.tibial_insert = MakeTibialInsert(p, g);
  const PatellaPlacement patella = PlacePatella(p, g);
  implant.patellar_button = MakePatellarButton(g, patella);
  implant.patella_bone = MakePatellaBone(g, patella);
  implant.landmarks = PlaceLandmarks(p, g, patella);
  return implant;
}

}  // namespace kneesim
