// Fu Chang foam, *MAT_FU_CHANG_FOAM (MAT_083) in its tabulated form, as the kernel honours it (issue 21).
//
// Principal-stress form like the low-density foam (foam.hpp): each principal stretch lambda_i of
// V = sqrt(F F^T) carries its own uniaxial law in the nominal compressive strain e_i = 1 - lambda_i (no
// Poisson coupling); Cauchy sigma = (1/J) sum lambda_i T_i n_i n_i^T with T_i the nominal stress.
//
// Loading (e_i at least the largest e_i reached so far): the table's curves sigma_k(e) at strain
// rates r_1 < ... < r_n, interpolated at the current rate r,
//   linear (LS-DYNA's default):        sigma = (1 - t) sigma_k + t sigma_k+1, t = (r - r_k) / (r_k+1 - r_k)
//   _LOG_LOG_INTERPOLATION:            ln sigma linear in ln r, sigma = sigma_k^(1 - t) sigma_k+1^t,
//                                      t = ln(r / r_k) / ln(r_k+1 / r_k)
// and the lowest or highest curve outside [r_1, r_n]. Each curve is piecewise linear; beyond its last
// point its last slope continues.
//
// Unloading and reloading (e_i below its largest value e_max,i, where the loading stress was s_max,i):
//   with an unloading curve u (TBID < 0: the table's lowest-rate curve, as the thesis's GVs had it,
//   "one unloading curve and two equivalent loading curves"), the unloading curve scaled to meet the
//   loading curve at the point of unloading, sigma = u(e) s_max / u(e_max), so a cycle 0 -> e_max -> 0
//   dissipates int_0^emax sigma_load de - (s_max / u(e_max)) int_0^emax u de;
//   without one (TBID > 0, HU = 0), the lowest-rate loading curve (LS-DYNA's default unloading).
// The history is kept per principal direction in the order of the stretches (smallest first).
//
// Strain rate (the rate the table is read at): the compressive principal rates -n_i.D.n_i (SFLAG 0,
// true strain rate) or -lambda_i n_i.D.n_i (SFLAG 1, engineering), D = sym(L); RFLAG 0 uses the most
// compressed direction's rate for all three, RFLAG 1 each direction its own, RFLAG 2 the volumetric
// rate (-tr D, or -J tr D). Its magnitude is filtered: SRAF 0 a running average r += (|rate| - r) / 12
// per step, SRAF 1 the mean of the last 12 values.
//
// Tension (e_i < 0): linear with E up to the tension cut-off TC, where it stays (FAIL = 0).
#pragma once
#include <cstdint>

#include "pedcert/material.hpp"

namespace pedcert {

// History doubles per integration point a Fu Chang material needs (0 for any other material).
int64_t fu_chang_history_size(const MaterialModel& mm, int64_t mat);

// Loading nominal stress (GPa, compression positive) at compressive nominal strain e >= 0 and strain
// rate r >= 0 (1/ms); *slope its derivative in e.
double fu_chang_loading(const MaterialModel& mm, int64_t mat, double e, double r, double* slope);

// Cauchy stress (6: xx yy zz xy yz zx, GPa) from F (3x3 row-major, F_ij = dx_i / dX_j) and the velocity
// gradient L (1/ms) at the point; hist: fu_chang_history_size doubles (updated). Returns the current
// tangent modulus for the stable step (GPa, at least E and KCON); *loading_slope (optional): the
// loading curves' largest slope at the current strains (at least E, or KCON when given), which scales
// the hourglass stiffness.
double fu_chang_stress(const MaterialModel& mm, int64_t mat, const double F[9], const double L[3][3],
                       double sig[6], double* hist, double* loading_slope = nullptr);

}  // namespace pedcert
