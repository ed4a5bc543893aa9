#include "kneesim/mechanics/cable_wrap.h"

#include <cmath>

#include "kneesim/common/error.h"
#include "kneesim/mechanics/tension_spring.h"

namespace kneesim {
namespace {
constexpr double kPi = 3.14159265358979323846;

// A point in the cylinder's coordinates: angle from `side` about `axis`, distance
// from the axis, and position along it.
struct CylinderCoordinates {
  double angle = 0.0, distance = 0.0, axial = 0.0;
};

CylinderCoordinates ToCylinder(const WrapCylinder& c, const Vector3& x) {
  const Vector3 d = x - c.p_axis;
  const Vector3 v = c.axis.cross(c.side);
  CylinderCoordinates p;
  p.axial = d.dot(c.axis);
  p.angle = std::atan2(d.dot(v), d.dot(c.side));
  p.distance = std::hypot(d.dot(v), d.dot(c.side));
  return p;
}

Vector3 OnCylinder(const WrapCylinder& c, double angle, double axial) {
  const Vector3 v = c.axis.cross(c.side);
  return c.p_axis + c.radius * (std::cos(angle) * c.side + std::sin(angle) * v) + axial * c.axis;
}

// The cylinder's arc between the tangent points, as their angles and the swept angle.
struct Arc {
  double angle_B = 0.0, angle_A = 0.0, swept = 0.0;
  double direction = 1.0;  // +1: counter-clockwise about the axis from B to A
};

// The arc of a path over the wrapping side (angle 0) from B to A: the two points'
// angles in (-pi, pi] are joined through 0, never through pi, so the direction follows
// from their order. The arc is negative (no contact) when the straight segment clears.
Arc CalcArc(const CylinderCoordinates& B, const CylinderCoordinates& A, double r) {
  Arc arc;
  arc.direction = B.angle <= A.angle ? 1.0 : -1.0;
  const double beta_B = std::acos(r / B.distance), beta_A = std::acos(r / A.distance);
  arc.angle_B = B.angle + arc.direction * beta_B;
  arc.angle_A = A.angle - arc.direction * beta_A;
  arc.swept = arc.direction * (arc.angle_A - arc.angle_B);
  return arc;
}
}  // namespace

WrapCylinder WrapCylinder::Transformed(const RigidTransform& X) const {
  WrapCylinder c = *this;
  c.p_axis = X * p_axis;
  c.axis = X.linear() * axis;
  c.side = X.linear() * side;
  return c;
}

WrappedPath MakeStraightPath(const Vector3& x_A, const Vector3& x_B) {
  WrappedPath path;
  path.tangent_B = x_A;
  path.tangent_A = x_B;
  path.length = (x_A - x_B).norm();
  return path;
}

WrappedPath CalcWrappedPath(const WrapCylinder& cylinder, const Vector3& x_A, const Vector3& x_B) {
  KNEESIM_DEMAND(cylinder.radius > 0);
  WrappedPath path = MakeStraightPath(x_A, x_B);
  const double r = cylinder.radius;
  const CylinderCoordinates B = ToCylinder(cylinder, x_B), A = ToCylinder(cylinder, x_A);
  if (B.distance <= r || A.distance <= r) return path;
  const Arc arc = CalcArc(B, A, r);
  if (!(arc.swept > 0 && arc.swept < kPi)) return path;

  // Unrolled, the path is straight: the axial position grows in proportion to the
  // distance travelled across the axis.
  const double free_B = std::sqrt(B.distance * B.distance - r * r);
  const double free_A = std::sqrt(A.distance * A.distance - r * r);
  const double across = free_B + r * arc.swept + free_A;
  const double rise = A.axial - B.axial;
  path.wrapped = true;
  path.wrap_angle = arc.swept;
  path.tangent_B = OnCylinder(cylinder, arc.angle_B, B.axial + rise * free_B / across);
  path.tangent_A = OnCylinder(cylinder, arc.angle_A, B.axial + rise * (free_B + r * arc.swept) / across);
  path.length = std::hypot(across, rise);
  return path;
}

std::vector<Vector3> WrappedPath::CalcPolyline(const WrapCylinder& cylinder, const Vector3& x_A,
                                               const Vector3& x_B, int arc_points) const {
  std::vector<Vector3> points{x_B};
  if (wrapped) {
    const CylinderCoordinates tB = ToCylinder(cylinder, tangent_B), tA = ToCylinder(cylinder, tangent_A);
    double delta = tA.angle - tB.angle;  // the short way: the arc is below pi
    if (delta > kPi) delta -= 2 * kPi;
    if (delta < -kPi) delta += 2 * kPi;
    for (int i = 0; i <= arc_points + 1; ++i) {
      const double f = double(i) / (arc_points + 1);
      points.push_back(OnCylinder(cylinder, tB.angle + f * delta, tB.axial + f * (tA.axial - tB.axial)));
    }
  }
  points.push_back(x_A);
  return points;
}

Vector3 ApplyWrappedPullingForce(double tension, const WrapCylinder& cylinder, const Vector3& o_A,
                                 const Vector3& x_A, const Vector3& o_B, const Vector3& x_B,
                                 bool with_stiffness, PairWrench* pair, WrappedPath* path_out) {
  const WrappedPath path = CalcWrappedPath(cylinder, x_A, x_B);
  if (path_out) *path_out = path;
  if (!path.wrapped) return ApplyPullingForce(tension, o_A, x_A, o_B, x_B, pair);
  const Vector3 e = (x_B - path.tangent_B).normalized();
  Matrix3x12 D = Matrix3x12::Zero();
  if (!with_stiffness) {
    pair->AddPointForce(o_A, o_B, x_B, ReactionPoint::kMovesWithB, x_B, -tension * e, D);
    return -e;
  }

  // Direction of the pull on B at a displaced pair: [dtheta_A; do_A; dtheta_B; do_B].
  auto pull_direction = [&](const Vector12& d) {
    const RigidTransform X_A = CalcDisplacementMotion(o_A, d.segment<3>(0), d.segment<3>(3));
    const RigidTransform X_B = CalcDisplacementMotion(o_B, d.segment<3>(6), d.segment<3>(9));
    const Vector3 b = X_B * x_B;
    return Vector3((b - CalcWrappedPath(cylinder.Transformed(X_A), X_A * x_A, b).tangent_B).normalized());
  };
  // Steps: 1e-6 rad, 1e-7 m (SI lengths of about 0.1 m), central differences.
  for (int k = 0; k < 12; ++k) {
    const double h = (k % 6) < 3 ? 1e-6 : 1e-7;
    Vector12 d = Vector12::Zero();
    d(k) = h;
    const Vector3 plus = pull_direction(d);
    d(k) = -h;
    const Vector3 minus = pull_direction(d);
    D.col(k) = -tension * (plus - minus) / (2 * h);
  }
  // A's reaction acts on the line of the free segment, so at x_B as well as at the
  // tangent point; x_B moves with B, while the tangent point slides over the cylinder
  // across the line as well as along it when B moves, which would change A's moment.
  pair->AddPointForce(o_A, o_B, x_B, ReactionPoint::kMovesWithB, x_B, -tension * e, D);
  return -e;
}

}  // namespace kneesim
