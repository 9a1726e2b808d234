#include "pedcert/foam.hpp"

#include <algorithm>
#include <cmath>

#include "pedcert/elementary.hpp"
#include "pedcert/sym3.hpp"

namespace pedcert {

double foam_curve(const MaterialModel& mm, int64_t mat, double ec, double* slope, double* energy) {
  const int64_t a = mm.curve_ptr[mat], n = mm.curve_ptr[mat + 1] - a;
  const double* x = &mm.curve_x[a];
  const double* t = &mm.curve_y[a];
  // Knot stress s and energy w summed segment by segment, in the order (and so with the rounding)
  // of the three-slope formula this generalises: s1 = T1 E1, w1 = T1 E1^2 / 2, ...
  double s = 0.0, w = 0.0;
  int64_t j = 0;
  for (; j + 1 < n && ec > x[j + 1]; ++j) {
    const double s_next = s + t[j] * (x[j + 1] - x[j]);
    w = w + 0.5 * (s + s_next) * (x[j + 1] - x[j]);
    s = s_next;
  }
  const double d = ec - x[j];
  *slope = t[j];
  *energy = w + s * d + 0.5 * t[j] * d * d;
  return s + t[j] * d;
}

double foam_stress(const MaterialModel& mm, int64_t mat, const double F[9], double sig[6], double& wmax,
                   double* loading_slope) {
  // Left stretch: b = F F^T = V^2 has the current principal directions n_i and lambda_i^2.
  double b[6];
  const double J = left_cauchy_green(F, b);
  // Closed-form 3x3 eigen-decomposition from the kernel's own elementary functions (pedcert/sym3.hpp);
  // for equal principal stretches any orthonormal basis of the shared eigenspace gives the same stress.
  double lam2[3], n[3][3];
  sym3_eigen(b, lam2, n);
  const double T1 = mm.curve_y[mm.curve_ptr[mat]], TC = mm.p(mat, kTC);
  const double HU = mm.p(mat, kHU), shape = mm.p(mat, kShape);
  double lam[3], Tn[3], slope[3];
  double W = 0.0;
  for (int i = 0; i < 3; ++i) {
    lam[i] = std::sqrt(std::max(lam2[i], 0.0));
    const double e = lam[i] - 1.0;  // nominal strain
    if (e < 0.0) {
      double w = 0.0;
      Tn[i] = -foam_curve(mm, mat, -e, &slope[i], &w);
      W += w;
    } else if (T1 * e < TC) {
      Tn[i] = T1 * e;
      slope[i] = T1;
    } else {  // tension cut-off (FAIL = 0: the stress stays at TC)
      Tn[i] = TC;
      slope[i] = 0.0;
    }
  }
  double h = 1.0, dh_scale = 0.0;
  if (W >= wmax) {
    wmax = W;  // on the loading curve
  } else if (wmax > 0.0) {
    // h = HU + (1 - HU) g with g = r^SHAPE: for HU = 0 exactly g (0 + 1 g), the AB law's value.
    const double r = W / wmax, g = em::pow(r, shape);
    h = HU + (1.0 - HU) * g;
    dh_scale = r > 0.0 ? (1.0 - HU) * shape * g / W : 0.0;  // dh/dW
  }
  double tangent = T1, loading = T1;
  for (int i = 0; i < 3; ++i) {
    if (lam[i] < 1.0) {
      loading = std::max(loading, slope[i]);
      // d(h f)/de = h f' + f dh/dW dW/de with dW/de = f.
      tangent = std::max(tangent, h * slope[i] + dh_scale * Tn[i] * Tn[i]);
      Tn[i] *= h;
    }
  }
  // Biot principal stresses Tn -> Cauchy: sigma = (1/J) sum lambda_i Tn_i n_i n_i^T.
  double sp[3];
  for (int i = 0; i < 3; ++i) sp[i] = lam[i] * Tn[i] / J;
  from_principal(sp, n, sig);
  if (loading_slope) *loading_slope = loading;
  return tangent;
}

}  // namespace pedcert
