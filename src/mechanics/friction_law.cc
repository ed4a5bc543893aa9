#include "kneesim/mechanics/friction_law.h"

#include <cmath>

namespace kneesim {

FrictionLaw::Result FrictionLaw::Calc(const Vector3& u, double N) const {
  Result r;
  if (!(coefficient > 0) || !(N > 0)) return r;
  const double s = std::sqrt(u.squaredNorm() + regularisation_slip * regularisation_slip);
  const Vector3 direction = u / s;  // |direction| < 1
  r.force = -coefficient * N * direction;
  r.d_force_d_normal = -coefficient * direction;
  // d(u/s)/du = (I - u u^T / s^2) / s
  r.d_force_d_slip = -coefficient * N / s * (Matrix3::Identity() - direction * direction.transpose());
  return r;
}

Vector3 FrictionLaw::RetainSlip(const Vector3& slip_t) const {
  const double limit = retained_slip_ratio * regularisation_slip;
  const double length = slip_t.norm();
  return length <= limit ? slip_t : Vector3(slip_t * (limit / length));
}

}  // namespace kneesim
