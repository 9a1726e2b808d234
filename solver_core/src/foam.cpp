#include "pedcert/foam.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace pedcert {

double foam_curve(const MaterialModel& mm, int64_t mat, double ec, double* slope, double* energy) {
  const double T1 = mm.p(mat, kT1), T2 = mm.p(mat, kT2), T3 = mm.p(mat, kT3);
  const double E1 = mm.p(mat, kE1), E2 = mm.p(mat, kE2);
  const double s1 = T1 * E1, s2 = s1 + T2 * (E2 - E1);
  const double w1 = 0.5 * T1 * E1 * E1, w2 = w1 + 0.5 * (s1 + s2) * (E2 - E1);
  if (ec <= E1) {
    *slope = T1;
    *energy = 0.5 * T1 * ec * ec;
    return T1 * ec;
  }
  if (ec <= E2) {
    const double d = ec - E1;
    *slope = T2;
    *energy = w1 + s1 * d + 0.5 * T2 * d * d;
    return s1 + T2 * d;
  }
  const double d = ec - E2;
  *slope = T3;
  *energy = w2 + s2 * d + 0.5 * T3 * d * d;
  return s2 + T3 * d;
}

double foam_stress(const MaterialModel& mm, int64_t mat, const double F[9], double sig[6], double& wmax,
                   double* loading_slope) {
  using Eigen::Matrix3d;
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Fm(F);
  const double J = Fm.determinant();
  // Left stretch: b = F F^T = V^2 has the current principal directions n_i and lambda_i^2.
  const Matrix3d b = Fm * Fm.transpose();
  // Closed-form 3x3 eigen-decomposition (about 10x cheaper than the iterative solver); for equal
  // principal stretches any orthonormal basis of the shared eigenspace gives the same stress.
  Eigen::SelfAdjointEigenSolver<Matrix3d> eig;
  eig.computeDirect(b);
  const Eigen::Vector3d lam2 = eig.eigenvalues();
  const Matrix3d& n = eig.eigenvectors();
  const double T1 = mm.p(mat, kT1), AB = mm.p(mat, kAB);
  double lam[3], Tn[3], slope[3];
  double W = 0.0;
  for (int i = 0; i < 3; ++i) {
    lam[i] = std::sqrt(std::max(lam2[i], 0.0));
    const double e = lam[i] - 1.0;  // nominal strain
    if (e < 0.0) {
      double w = 0.0;
      Tn[i] = -foam_curve(mm, mat, -e, &slope[i], &w);
      W += w;
    } else {
      Tn[i] = T1 * e;
      slope[i] = T1;
    }
  }
  double h = 1.0, dh_scale = 0.0;
  if (W >= wmax) {
    wmax = W;  // on the loading curve
  } else if (wmax > 0.0) {
    const double pexp = AB / (1.0 - AB);
    const double r = W / wmax;
    h = std::pow(r, pexp);
    dh_scale = r > 0.0 ? pexp * h / W : 0.0;  // dh/dW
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
  Matrix3d s = Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) s += (lam[i] * Tn[i] / J) * n.col(i) * n.col(i).transpose();
  sig[0] = s(0, 0);
  sig[1] = s(1, 1);
  sig[2] = s(2, 2);
  sig[3] = s(0, 1);
  sig[4] = s(1, 2);
  sig[5] = s(2, 0);
  if (loading_slope) *loading_slope = loading;
  return tangent;
}

}  // namespace pedcert
