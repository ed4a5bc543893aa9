#pragma once
// The wrench and stiffness of many point forces between two bodies, summed once.

#include "kneesim/math/frames.h"
#include "kneesim/mechanics/pair_wrench.h"

namespace kneesim {

/// Sums point forces on body B, each acting at a material point of B with its reaction
/// on A at the same place (as a contact node's), in A's frame; AddTo then adds their
/// wrench and stiffness to the pair's 12 coordinates once. The result is that of
/// PairWrench::AddPointForce (ReactionPoint::kMovesWithB) for each force, whose
/// stiffness costs a 3 x 12 product per force; a knee contact evaluation sums hundreds.
class PointForceSum {
 public:
  /// The force f (N) on B at r (m, from A's origin), both in A's frame.
  void Add(const Vector3& r, const Vector3& f);
  /// The same, with K = df/dr (N/m, A's frame): how the force changes as the material
  /// point of B moves relative to A.
  void Add(const Vector3& r, const Vector3& f, const Matrix3& K);

  /// Adds the sums to `pair` (the stiffness only if `with_stiffness`, from forces added
  /// with their K): A's orientation R_WA and both bodies' origins o_A and o_B (m, W).
  void AddTo(const Matrix3& R_WA, const Vector3& o_A, const Vector3& o_B, bool with_stiffness,
             PairWrench* pair) const;

 private:
  Vector3 force_ = Vector3::Zero();   // sum f
  Vector3 moment_ = Vector3::Zero();  // sum r x f
  // For the stiffness, with S(r) the cross-product matrix:
  Matrix3 K_ = Matrix3::Zero();       // sum K
  Matrix3 K_S_ = Matrix3::Zero();     // sum K S(r)
  Matrix3 S_K_ = Matrix3::Zero();     // sum S(r) K
  Matrix3 S_K_S_ = Matrix3::Zero();   // sum S(r) K S(r)
  Matrix3 r_f_ = Matrix3::Zero();     // sum r f^T
  double r_dot_f_ = 0.0;              // sum r . f
};

}  // namespace kneesim
