// Rotation helpers shared by the rigid, joint and discrete stages (header-only, Eigen).
// Quaternions are (w, x, y, z) with w >= 0 not enforced; rotation vectors are axis * angle (rad).
#pragma once
#include <cmath>

#include <Eigen/Dense>

#include "pedcert/elementary.hpp"

namespace pedcert {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// Exact exponential map: the unit quaternion of the rotation vector phi (rad).
inline Quat quat_exp(const Vec3& phi) {
  const double a = phi.norm();
  const double h = 0.5 * a;
  // sin(h)/a by its Taylor series near 0 (error < 1e-17 for a < 1e-4).
  const double s = a < 1e-4 ? 0.5 - a * a / 48.0 : em::sin(h) / a;
  return Quat(em::cos(h), s * phi.x(), s * phi.y(), s * phi.z());
}

// Rotation vector of a unit quaternion, angle in [0, pi].
inline Vec3 quat_log(const Quat& q) {
  const Vec3 v(q.x(), q.y(), q.z());
  const double sv = v.norm();
  const double w = q.w() < 0.0 ? -q.w() : q.w();
  const double sgn = q.w() < 0.0 ? -1.0 : 1.0;
  if (sv < 1e-12) return 2.0 * sgn * v;  // angle = 2 sv to first order
  return (2.0 * em::atan2(sv, w) / sv) * sgn * v;
}

// Cardan angles (a, b, c) of R = Rx(a) Ry(b) Rz(c) (intrinsic x-y'-z''), b in [-pi/2, pi/2].
inline Vec3 cardan_xyz(const Mat3& R) {
  const double a = em::atan2(-R(1, 2), R(2, 2));
  const double b = em::atan2(R(0, 2), std::sqrt(R(1, 2) * R(1, 2) + R(2, 2) * R(2, 2)));  // entries <= 1
  const double c = em::atan2(-R(0, 1), R(0, 0));
  return Vec3(a, b, c);
}

inline Mat3 rot_x(double a) {
  Mat3 R;
  double s, c;
  em::sincos(a, s, c);
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

// Wrap an angle increment into (-pi, pi]: used to unwrap angles measured with atan2.
inline double wrap_pi(double a) {
  const double two_pi = 6.283185307179586;
  while (a > 3.141592653589793) a -= two_pi;
  while (a <= -3.141592653589793) a += two_pi;
  return a;
}

}  // namespace pedcert
