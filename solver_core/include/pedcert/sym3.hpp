// Eigen-decomposition of a symmetric 3x3 matrix (the foam's left stretch b = F F^T) from arithmetic,
// sqrt and the kernel's own atan2 and sincos (pedcert/elementary.hpp): the same bits on every CPU,
// where Eigen's closed form calls libm's CPU-dispatched atan2, cos and sin (issue 20 item 15).
// 1. Eigenvalues by the trigonometric solution of the characteristic cubic (O. K. Smith, "Eigenvalues
//    of a symmetric 3 x 3 matrix", Comm. ACM 4 (1961) 168): A = q I + p C, det(C) / 2 = cos(3 phi).
// 2. The eigenvector of the eigenvalue farthest from the other two as the largest cross product of two
//    rows of A - lambda I (J. Kopp, "Efficient numerical diagonalization of hermitian 3x3 matrices",
//    Int. J. Mod. Phys. C 19 (2008) 523, section 3).
// 3. The other two from one Jacobi rotation of A restricted to the plane normal to it: exact for equal
//    or nearly equal eigenvalues, where cross products lose their precision.
#pragma once
#include <cmath>

#include "pedcert/elementary.hpp"

namespace pedcert {

namespace sym3_detail {

inline void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

inline double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Unit u perpendicular to the unit n, built on the axis least aligned with n; w = n x u.
inline void plane_basis(const double n[3], double u[3], double w[3]) {
  const double x = std::fabs(n[0]), y = std::fabs(n[1]), z = std::fabs(n[2]);
  if (x <= y && x <= z) {
    u[0] = 0.0, u[1] = n[2], u[2] = -n[1];
  } else if (y <= z) {
    u[0] = -n[2], u[1] = 0.0, u[2] = n[0];
  } else {
    u[0] = n[1], u[1] = -n[0], u[2] = 0.0;
  }
  const double s = 1.0 / std::sqrt(dot(u, u));
  for (int i = 0; i < 3; ++i) u[i] *= s;
  cross(n, u, w);
}

inline void mat_vec(const double m[3][3], const double x[3], double y[3]) {
  for (int i = 0; i < 3; ++i) y[i] = m[i][0] * x[0] + m[i][1] * x[1] + m[i][2] * x[2];
}

}  // namespace sym3_detail

// a = {a00, a11, a22, a01, a12, a20}; returns the eigenvalues lam[k] and the orthonormal
// eigenvectors as columns v[.][k] (right-handed), in no particular order.
inline void sym3_eigen(const double a[6], double lam[3], double v[3][3]) {
  using namespace sym3_detail;
  const double m[3][3] = {{a[0], a[3], a[5]}, {a[3], a[1], a[4]}, {a[5], a[4], a[2]}};
  const double q = (a[0] + a[1] + a[2]) / 3.0;
  const double b0 = a[0] - q, b1 = a[1] - q, b2 = a[2] - q;
  const double off = a[3] * a[3] + a[4] * a[4] + a[5] * a[5];
  const double p = std::sqrt((b0 * b0 + b1 * b1 + b2 * b2 + 2.0 * off) / 6.0);
  if (!(p > 0.0)) {  // a multiple of the identity
    for (int i = 0; i < 3; ++i) {
      lam[i] = a[i];
      for (int j = 0; j < 3; ++j) v[i][j] = i == j ? 1.0 : 0.0;
    }
    return;
  }
  // C = (A - q I) / p; det(C) / 2 = cos(3 phi) in [-1, 1] up to round-off
  const double ip = 1.0 / p;
  const double c0 = b0 * ip, c1 = b1 * ip, c2 = b2 * ip, c01 = a[3] * ip, c12 = a[4] * ip, c20 = a[5] * ip;
  double r = 0.5 * (c0 * (c1 * c2 - c12 * c12) - c01 * (c01 * c2 - c12 * c20) + c20 * (c01 * c12 - c1 * c20));
  r = r < -1.0 ? -1.0 : (r > 1.0 ? 1.0 : r);
  const double phi = em::atan2(std::sqrt((1.0 - r) * (1.0 + r)), r) / 3.0;  // acos(r) / 3 in [0, pi/3]
  double sp, cp;
  em::sincos(phi, sp, cp);
  const double half_sqrt3 = 0.86602540378443864676;
  const double l_max = q + 2.0 * p * cp;                        // phi
  const double l_min = q + 2.0 * p * (-0.5 * cp - half_sqrt3 * sp);  // phi + 2 pi / 3
  const double l_mid = q + 2.0 * p * (-0.5 * cp + half_sqrt3 * sp);  // phi - 2 pi / 3
  // The eigenvalue farthest from the other two has a well-conditioned eigenvector.
  const double la = (l_max - l_mid) >= (l_mid - l_min) ? l_max : l_min;
  double rows[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rows[i][j] = m[i][j] - (i == j ? la : 0.0);
  double n[3], best = -1.0;
  for (int k = 0; k < 3; ++k) {
    double c[3];
    cross(rows[k], rows[(k + 1) % 3], c);
    const double cc = dot(c, c);
    if (cc > best) {
      best = cc;
      n[0] = c[0], n[1] = c[1], n[2] = c[2];
    }
  }
  if (!(best > 0.0)) {  // rank <= 1 by round-off: any unit vector normal to the largest row
    int kmax = 0;
    for (int k = 1; k < 3; ++k)
      if (dot(rows[k], rows[k]) > dot(rows[kmax], rows[kmax])) kmax = k;
    double u[3], w[3], rr[3];
    const double s = 1.0 / std::sqrt(dot(rows[kmax], rows[kmax]));
    for (int i = 0; i < 3; ++i) rr[i] = rows[kmax][i] * s;
    plane_basis(rr, u, w);
    n[0] = u[0], n[1] = u[1], n[2] = u[2];
  } else {
    const double s = 1.0 / std::sqrt(best);
    for (int i = 0; i < 3; ++i) n[i] *= s;
  }
  // A restricted to the plane normal to n: [[al, be], [be, ga]] in the basis (u, w).
  double u[3], w[3], au[3], aw[3];
  plane_basis(n, u, w);
  mat_vec(m, u, au);
  mat_vec(m, w, aw);
  const double al = dot(u, au), be = dot(u, aw), ga = dot(w, aw);
  double c = 1.0, s = 0.0, t = 0.0;
  if (be != 0.0) {
    const double theta = (ga - al) / (2.0 * be);
    t = 1.0 / (std::fabs(theta) + std::sqrt(1.0 + theta * theta));
    if (theta < 0.0) t = -t;
    c = 1.0 / std::sqrt(1.0 + t * t);
    s = t * c;
  }
  // The Jacobi rotation zeroes be: (c u - s w) and (s u + c w) are eigenvectors with al - t be, ga + t be.
  lam[0] = dot(n, m[0]) * n[0] + dot(n, m[1]) * n[1] + dot(n, m[2]) * n[2];  // Rayleigh quotient of n
  lam[1] = al - t * be;
  lam[2] = ga + t * be;
  for (int i = 0; i < 3; ++i) {
    v[i][0] = n[i];
    v[i][1] = c * u[i] - s * w[i];
    v[i][2] = s * u[i] + c * w[i];
  }
}

// Symmetric tensors in Voigt order 00, 11, 22, 01, 12, 20 (the row and column of entry k).
constexpr int kVoigtRow[6] = {0, 1, 2, 0, 1, 2}, kVoigtCol[6] = {0, 1, 2, 1, 2, 0};

// J = det F and the left Cauchy-Green tensor b = F F^T (Voigt order) of a row-major F.
inline double left_cauchy_green(const double F[9], double b[6]) {
  for (int k = 0; k < 6; ++k) {
    const int i = kVoigtRow[k], j = kVoigtCol[k];
    b[k] = F[3 * i] * F[3 * j] + F[3 * i + 1] * F[3 * j + 1] + F[3 * i + 2] * F[3 * j + 2];
  }
  return F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) +
         F[2] * (F[3] * F[7] - F[4] * F[6]);
}

// sigma = sum_i s_i n_i n_i^T (Voigt order) from principal values and eigenvector columns n[.][i].
inline void from_principal(const double s[3], const double n[3][3], double sig[6]) {
  for (int k = 0; k < 6; ++k) {
    const int i = kVoigtRow[k], j = kVoigtCol[k];
    sig[k] = s[0] * n[i][0] * n[j][0] + s[1] * n[i][1] * n[j][1] + s[2] * n[i][2] * n[j][2];
  }
}

// sym3_eigen with the eigenvalues ascending (columns swapped with them): a three-element sorting
// network, so equal inputs give equal orders.
inline void sym3_eigen_ascending(const double a[6], double lam[3], double v[3][3]) {
  sym3_eigen(a, lam, v);
  auto swap_cols = [&](int i, int j) {
    if (!(lam[j] < lam[i])) return;
    const double t = lam[i];
    lam[i] = lam[j], lam[j] = t;
    for (int r = 0; r < 3; ++r) {
      const double x = v[r][i];
      v[r][i] = v[r][j], v[r][j] = x;
    }
  };
  swap_cols(0, 1);
  swap_cols(1, 2);
  swap_cols(0, 1);
}

}  // namespace pedcert
