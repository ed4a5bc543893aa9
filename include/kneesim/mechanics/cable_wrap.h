#pragma once
// A tendon line of fixed tension that wraps over a frictionless cylinder fixed to the
// body it originates from: the quadriceps tendon over the femoral trochlea.
//
// The path from the insertion x_B (on body B) to the origin x_A (on body A) is the
// shortest one that stays outside the cylinder on its wrapping side: the straight
// segment when that clears the cylinder, else tangent segment - arc - tangent segment,
// a geodesic (straight on the unrolled cylinder, a helix on the cylinder itself).
// A frictionless cylinder passes the tension on unchanged, so B is pulled along its
// free segment toward the tangent point, and A takes the equal and opposite force on
// that same line: the origin's pull and the wrap's contact pressure together.

#include <vector>

#include "kneesim/math/frames.h"
#include "kneesim/mechanics/pair_wrench.h"

namespace kneesim {

struct WrapCylinder {
  Vector3 p_axis = Vector3::Zero();  ///< a point on the axis, m
  Vector3 axis = Vector3::UnitX();   ///< unit axis direction
  Vector3 side = Vector3::UnitY();   ///< unit, normal to axis: the cable wraps over this side
  double radius = 0.0;               ///< m, > 0

  /// The cylinder moved by X (from its body's frame into W).
  WrapCylinder Transformed(const RigidTransform& X) const;
};

struct WrappedPath {
  bool wrapped = false;      ///< false: the straight segment clears the cylinder
  Vector3 tangent_B = Vector3::Zero();  ///< end of B's free segment: x_A if straight, W
  Vector3 tangent_A = Vector3::Zero();  ///< end of A's free segment: x_B if straight, W
  double length = 0.0;       ///< m
  double wrap_angle = 0.0;   ///< arc swept on the cylinder, rad

  /// Points along the path from x_B to x_A, with `arc_points` interior points on the
  /// arc (drawing only).
  std::vector<Vector3> CalcPolyline(const WrapCylinder& cylinder, const Vector3& x_A,
                                    const Vector3& x_B, int arc_points) const;
};

/// The straight segment from x_B to x_A (no cylinder, or one it clears).
WrappedPath MakeStraightPath(const Vector3& x_A, const Vector3& x_B);

/// The path between origin x_A and insertion x_B (W) around `cylinder` (W). An end
/// inside the cylinder gives the straight path: there is no tangent from inside.
WrappedPath CalcWrappedPath(const WrapCylinder& cylinder, const Vector3& x_A, const Vector3& x_B);

/// A force of tension T along the wrapped path: it pulls material point x_B of B
/// (origin o_B) toward its tangent point; the reaction acts on A (origin o_A), which
/// carries the cylinder (given in W at A's current pose) and the origin x_A. Adds the
/// wrench to `pair`, and if `with_stiffness` its stiffness: by central differences of
/// the path where it wraps (the wrapped direction depends on the whole path, not only
/// on the free segment), analytic where it is straight (ApplyPullingForce).
/// Returns df_B/dT, and the path in `path` if not null.
Vector3 ApplyWrappedPullingForce(double tension, const WrapCylinder& cylinder, const Vector3& o_A,
                                 const Vector3& x_A, const Vector3& o_B, const Vector3& x_B,
                                 bool with_stiffness, PairWrench* pair, WrappedPath* path = nullptr);

}  // namespace kneesim
