// Fu Chang foam (fu_chang.hpp): table of loading curves by strain rate, one optional unloading curve.
#include "pedcert/fu_chang.hpp"

#include <algorithm>
#include <cmath>

#include "pedcert/elementary.hpp"
#include "pedcert/sym3.hpp"

namespace pedcert {

namespace {

constexpr int kRing = 12;  // SRAF: the filters' memory, in steps

// History layout: e_max[3], s_max[3], filtered rate[3], then (SRAF 1) the ring count and 3 x 12 values.
constexpr int kEmax = 0, kSmax = 3, kRate = 6, kCount = 9, kRingAt = 10;

// Piecewise-linear curve of n points at (x, y), x[0] = 0; beyond the last point the last slope continues.
double curve_at(const double* x, const double* y, int64_t n, double e, double* slope) {
  int64_t j = 0;
  while (j + 2 < n && e > x[j + 1]) ++j;
  const double k = (y[j + 1] - y[j]) / (x[j + 1] - x[j]);
  *slope = k;
  return y[j] + k * (e - x[j]);
}

// Filtered magnitude of one rate channel c (0..2).
double filter_rate(double* hist, int sraf, int c, double rate) {
  const double a = std::abs(rate);
  if (sraf == 0) {
    hist[kRate + c] += (a - hist[kRate + c]) / kRing;
    return hist[kRate + c];
  }
  const int64_t k = static_cast<int64_t>(hist[kCount]);  // values seen so far (updated by the caller)
  double* ring = hist + kRingAt + kRing * c;
  ring[k % kRing] = a;
  const int64_t m = std::min<int64_t>(k + 1, kRing);
  double s = 0.0;
  for (int64_t i = 0; i < m; ++i) s += ring[i];
  return s / static_cast<double>(m);
}

}  // namespace

int64_t fu_chang_history_size(const MaterialModel& mm, int64_t mat) {
  if (mm.type[mat] != kMatFuChang) return 0;
  return mm.p(mat, kFcSraf) == 1.0 ? kRingAt + 3 * kRing : kCount;
}

double fu_chang_loading(const MaterialModel& mm, int64_t mat, double e, double r, double* slope) {
  const int64_t r0 = mm.table_ptr[mat], nr = mm.table_ptr[mat + 1] - r0;
  const double* rate = &mm.table_rate[r0];
  // Start of each row's curve: after the unloading curve, rows in order.
  int64_t at = mm.curve_ptr[mat] + static_cast<int64_t>(mm.p(mat, kFcUnload));
  auto row = [&](int64_t k, double* dk) {
    int64_t a = at;
    for (int64_t i = 0; i < k; ++i) a += mm.table_npt[r0 + i];
    return curve_at(&mm.curve_x[a], &mm.curve_y[a], mm.table_npt[r0 + k], e, dk);
  };
  if (nr == 1 || r <= rate[0]) return row(0, slope);
  if (r >= rate[nr - 1]) return row(nr - 1, slope);
  int64_t k = 0;
  while (r > rate[k + 1]) ++k;
  double d0, d1;
  const double s0 = row(k, &d0), s1 = row(k + 1, &d1);
  if (mm.p(mat, kFcLogLog) == 1.0 && s0 > 0.0 && s1 > 0.0) {
    const double t = em::log(r / rate[k]) / em::log(rate[k + 1] / rate[k]);
    const double s = em::pow(s0, 1.0 - t) * em::pow(s1, t);
    *slope = s * ((1.0 - t) * d0 / s0 + t * d1 / s1);
    return s;
  }
  if (mm.p(mat, kFcLogLog) == 1.0) {  // a zero stress (the origin): the log-log value is 0 too
    *slope = 0.0;
    return 0.0;
  }
  const double t = (r - rate[k]) / (rate[k + 1] - rate[k]);
  *slope = (1.0 - t) * d0 + t * d1;
  return (1.0 - t) * s0 + t * s1;
}

double fu_chang_stress(const MaterialModel& mm, int64_t mat, const double F[9], const double L[3][3],
                       double sig[6], double* hist, double* loading_slope) {
  double b[6];  // b = F F^T
  const double J = left_cauchy_green(F, b);
  // ascending: column 0 is the most compressed direction (the kernel's own closed form, sym3.hpp)
  double lam2[3], n[3][3];
  sym3_eigen_ascending(b, lam2, n);
  double D[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) D[i][j] = 0.5 * (L[i][j] + L[j][i]);
  const double E = mm.p(mat, kE), TC = mm.p(mat, kTC), kcon = mm.p(mat, kFcKcon);
  const int rflag = static_cast<int>(mm.p(mat, kFcRflag)), sflag = static_cast<int>(mm.p(mat, kFcSflag));
  const int sraf = static_cast<int>(mm.p(mat, kFcSraf));
  const int64_t nu = static_cast<int64_t>(mm.p(mat, kFcUnload));
  const double* ux = &mm.curve_x[mm.curve_ptr[mat]];
  const double* uy = &mm.curve_y[mm.curve_ptr[mat]];
  double lam[3], rate[3];
  for (int i = 0; i < 3; ++i) {
    lam[i] = std::sqrt(std::max(lam2[i], 0.0));
    double d = 0.0;  // n_i . D n_i = dlambda_i/dt / lambda_i
    for (int r = 0; r < 3; ++r) d += n[r][i] * (D[r][0] * n[0][i] + D[r][1] * n[1][i] + D[r][2] * n[2][i]);
    rate[i] = sflag == 1 ? -lam[i] * d : -d;
  }
  // The rate the table is read at, per direction.
  double r[3];
  if (rflag == 1) {
    for (int i = 0; i < 3; ++i) r[i] = filter_rate(hist, sraf, i, rate[i]);
  } else {
    const double tr = D[0][0] + D[1][1] + D[2][2];
    const double v = rflag == 2 ? (sflag == 1 ? -J * tr : -tr) : rate[0];
    r[0] = r[1] = r[2] = filter_rate(hist, sraf, 0, v);
  }
  if (sraf == 1) hist[kCount] += 1.0;
  const double floor_mod = std::max(E, kcon);
  double tangent = floor_mod, loading = kcon > 0.0 ? kcon : E;
  double Tn[3];
  for (int i = 0; i < 3; ++i) {
    const double e = 1.0 - lam[i];  // nominal compressive strain
    if (e <= 0.0) {                 // tension: linear with E up to TC (FAIL = 0: it stays there)
      Tn[i] = std::min(-E * e, TC);
      continue;
    }
    double& emax = hist[kEmax + i];
    double& smax = hist[kSmax + i];
    double kl;
    double s;
    if (e >= emax) {
      s = fu_chang_loading(mm, mat, e, r[i], &kl);
      emax = e;
      smax = s;
      tangent = std::max(tangent, kl);
    } else if (nu > 0) {
      double ku, km;
      const double um = curve_at(ux, uy, nu, emax, &km);
      const double scale = um > 0.0 ? smax / um : 0.0;
      s = scale * curve_at(ux, uy, nu, e, &ku);
      tangent = std::max(tangent, scale * ku);
      fu_chang_loading(mm, mat, e, r[i], &kl);
    } else {
      s = fu_chang_loading(mm, mat, e, 0.0, &kl);  // the lowest-rate loading curve
      tangent = std::max(tangent, kl);
    }
    if (kcon <= 0.0) loading = std::max(loading, kl);
    Tn[i] = -s;
  }
  double sp[3];
  for (int i = 0; i < 3; ++i) sp[i] = lam[i] * Tn[i] / J;
  from_principal(sp, n, sig);
  if (loading_slope) *loading_slope = loading;
  return tangent;
}

}  // namespace pedcert
