// 8-node hexahedra: one-point + Flanagan–Belytschko hourglass, or selective-reduced 2x2x2.
#include "pedcert/hexa.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "pedcert/foam.hpp"
#include "pedcert/fu_chang.hpp"
#include "pedcert/kernel.hpp"
#include "pedcert/mass_scaling.hpp"

namespace pedcert {

namespace {
// Shear modulus that scales the hourglass stiffness; `tangent` is the foam's current modulus.
double hourglass_shear_modulus(const MaterialModel& mm, int64_t mat, double tangent) {
  if (mm.type[mat] == kMatFoam || mm.type[mat] == kMatFuChang) return 0.5 * tangent;
  const double full = constrained_modulus(mm, mat);  // lambda + 2 mu
  const double nu = mm.p(mat, kNu);
  return full * (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu));  // mu = (lambda + 2 mu)(1 - 2 nu)/(2 (1 - nu))
}
}  // namespace

namespace {

// Natural coordinates of the nodes (LS-DYNA order) and the faces, counter-clockwise seen from outside.
const double XI[8] = {-1, 1, 1, -1, -1, 1, 1, -1};
const double ETA[8] = {-1, -1, 1, 1, -1, -1, 1, 1};
const double ZETA[8] = {-1, -1, -1, -1, 1, 1, 1, 1};
const int FACE[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
const double INF = std::numeric_limits<double>::infinity();
// Hourglass base vectors h_alpha (Flanagan & Belytschko 1981): xi eta, eta zeta, zeta xi, xi eta zeta.
const double HV[4][8] = {{1, -1, 1, -1, 1, -1, 1, -1},
                         {1, 1, -1, -1, -1, -1, 1, 1},
                         {1, -1, -1, 1, -1, 1, 1, -1},
                         {-1, 1, -1, 1, 1, -1, 1, -1}};

inline void cross(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

// Exact dV/dx_a of the trilinear hexahedron by the divergence theorem, face by face:
// int_V grad N_a dV = sum over the faces at a of int N_a n dS; on a bilinear face
// n dS = (A0 + s A1 + t A2) ds dt, so corner (s_k, t_k) receives A0 + s_k A1 / 3 + t_k A2 / 3.
// Also V = (1/3) sum_a x_a . dV/dx_a (V is homogeneous of degree 3) and the largest face area.
void mean_gradient(const double x[8][3], double bv[8][3], double& vol, double& amax) {
  static const double S[4] = {-1, 1, 1, -1}, T[4] = {-1, -1, 1, 1};
  for (int a = 0; a < 8; ++a) bv[a][0] = bv[a][1] = bv[a][2] = 0.0;
  amax = 0.0;
  for (const auto& c : FACE) {
    double es[3], et[3], h[3], A0[3], A1[3], A2[3];
    for (int i = 0; i < 3; ++i) {
      const double p0 = x[c[0]][i], p1 = x[c[1]][i], p2 = x[c[2]][i], p3 = x[c[3]][i];
      es[i] = -p0 + p1 + p2 - p3;
      et[i] = -p0 - p1 + p2 + p3;
      h[i] = p0 - p1 + p2 - p3;
    }
    cross(es, et, A0);
    cross(es, h, A1);
    cross(h, et, A2);
    for (int i = 0; i < 3; ++i) {
      A0[i] /= 16.0;
      A1[i] /= 16.0;
      A2[i] /= 16.0;
    }
    amax = std::max(amax, 4.0 * std::sqrt(A0[0] * A0[0] + A0[1] * A0[1] + A0[2] * A0[2]));
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 3; ++i) bv[c[k]][i] += A0[i] + (S[k] * A1[i] + T[k] * A2[i]) / 3.0;
  }
  vol = 0.0;
  for (int a = 0; a < 8; ++a) vol += x[a][0] * bv[a][0] + x[a][1] * bv[a][1] + x[a][2] * bv[a][2];
  vol /= 3.0;
}

// Shape-function derivatives dN_a/dxi_k at a natural point.
void dshape(double xi, double eta, double zeta, double dn[8][3]) {
  for (int a = 0; a < 8; ++a) {
    dn[a][0] = XI[a] * (1 + eta * ETA[a]) * (1 + zeta * ZETA[a]) / 8.0;
    dn[a][1] = ETA[a] * (1 + xi * XI[a]) * (1 + zeta * ZETA[a]) / 8.0;
    dn[a][2] = ZETA[a] * (1 + xi * XI[a]) * (1 + eta * ETA[a]) / 8.0;
  }
}

// Gradients dN_a/dx_j at a natural point of the configuration x; returns det J.
double point_gradient(const double x[8][3], const double dn[8][3], double B[8][3]) {
  double J[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // J_ij = dx_i / dxi_j
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) J[i][j] += x[a][i] * dn[a][j];
  const double c00 = J[1][1] * J[2][2] - J[1][2] * J[2][1], c01 = J[1][2] * J[2][0] - J[1][0] * J[2][2],
               c02 = J[1][0] * J[2][1] - J[1][1] * J[2][0];
  const double det = J[0][0] * c00 + J[0][1] * c01 + J[0][2] * c02;
  if (!(det > 0.0)) return det;
  // inv(J)_kj = cof(J)_jk / det.
  double inv[3][3];
  inv[0][0] = c00 / det;
  inv[1][0] = c01 / det;
  inv[2][0] = c02 / det;
  inv[0][1] = (J[0][2] * J[2][1] - J[0][1] * J[2][2]) / det;
  inv[1][1] = (J[0][0] * J[2][2] - J[0][2] * J[2][0]) / det;
  inv[2][1] = (J[0][1] * J[2][0] - J[0][0] * J[2][1]) / det;
  inv[0][2] = (J[0][1] * J[1][2] - J[0][2] * J[1][1]) / det;
  inv[1][2] = (J[0][2] * J[1][0] - J[0][0] * J[1][2]) / det;
  inv[2][2] = (J[0][0] * J[1][1] - J[0][1] * J[1][0]) / det;
  for (int a = 0; a < 8; ++a)
    for (int j = 0; j < 3; ++j) B[a][j] = dn[a][0] * inv[0][j] + dn[a][1] * inv[1][j] + dn[a][2] * inv[2][j];
  return det;
}

const double G = 0.57735026918962576;  // 1/sqrt(3), 2-point Gauss abscissa

// Velocity gradient L_ij = sum_a v_ai B_aj.
void vel_grad(const double v[8][3], const double B[8][3], double L[3][3]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double acc = 0.0;
      for (int a = 0; a < 8; ++a) acc += v[a][i] * B[a][j];
      L[i][j] = acc;
    }
}

// Jaumann rotation of the stress by the spin W over dt: sigma += dt (W sigma - sigma W).
void jaumann(const double L[3][3], double dt, double s[6]) {
  const double w01 = 0.5 * (L[0][1] - L[1][0]), w12 = 0.5 * (L[1][2] - L[2][1]), w20 = 0.5 * (L[2][0] - L[0][2]);
  const double S[3][3] = {{s[0], s[3], s[5]}, {s[3], s[1], s[4]}, {s[5], s[4], s[2]}};
  const double W[3][3] = {{0, w01, -w20}, {-w01, 0, w12}, {w20, -w12, 0}};
  double R[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double acc = 0.0;
      for (int k = 0; k < 3; ++k) acc += W[i][k] * S[k][j] - S[i][k] * W[k][j];
      R[i][j] = acc;
    }
  s[0] += dt * R[0][0];
  s[1] += dt * R[1][1];
  s[2] += dt * R[2][2];
  s[3] += dt * R[0][1];
  s[4] += dt * R[1][2];
  s[5] += dt * R[2][0];
}

// Strain increment (tensor shear) from L over dt.
void strain_increment(const double L[3][3], double dt, double de[6]) {
  de[0] = dt * L[0][0];
  de[1] = dt * L[1][1];
  de[2] = dt * L[2][2];
  de[3] = dt * 0.5 * (L[0][1] + L[1][0]);
  de[4] = dt * 0.5 * (L[1][2] + L[2][1]);
  de[5] = dt * 0.5 * (L[2][0] + L[0][2]);
}

// sigma : de with tensor shear counted twice.
inline double contract(const double s[6], const double de[6]) {
  return s[0] * de[0] + s[1] * de[1] + s[2] * de[2] + 2.0 * (s[3] * de[3] + s[4] * de[4] + s[5] * de[5]);
}

// f_a -= dv * sigma B_a (the force the element exerts on its nodes).
inline void add_stress_force(const double s[6], const double B[8][3], double dv, double* f) {
  for (int a = 0; a < 8; ++a) {
    f[3 * a + 0] -= dv * (s[0] * B[a][0] + s[3] * B[a][1] + s[5] * B[a][2]);
    f[3 * a + 1] -= dv * (s[3] * B[a][0] + s[1] * B[a][1] + s[4] * B[a][2]);
    f[3 * a + 2] -= dv * (s[5] * B[a][0] + s[4] * B[a][1] + s[2] * B[a][2]);
  }
}

void deformation_gradient(const double x[8][3], const double* g0, double F[9]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double acc = 0.0;
      for (int a = 0; a < 8; ++a) acc += x[a][i] * g0[3 * a + j];
      F[3 * i + j] = acc;
    }
}

double det3(const double F[9]) {
  return F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) + F[2] * (F[3] * F[7] - F[4] * F[6]);
}

void gather_element(const Model& m, const State& s, int64_t e, double x[8][3], double v[8][3]) {
  for (int a = 0; a < 8; ++a) {
    const int64_t nd = m.hexa.elem_node[8 * e + a];
    for (int i = 0; i < 3; ++i) {
      x[a][i] = s.node_x[3 * nd + i];
      v[a][i] = s.node_v[3 * nd + i];
    }
  }
}

}  // namespace

void hexa_load(const FieldMap& f, Model& m) {
  HexaModel& h = m.hexa;
  h.n = field_rows(f, "hexa_elem_node");
  h.elem_node = take_i64(f, "hexa_elem_node", {-1, 8}, false);
  if (h.n == 0) {
    if (has_field(f, "hexa_elem_part")) throw InputError("model field 'hexa_elem_part' given without 'hexa_elem_node'");
    return;
  }
  h.elem_part = take_i64(f, "hexa_elem_part", {h.n});
  check_index(h.elem_node, m.node.n, "hexa_elem_node");
  check_index(h.elem_part, m.material.npart, "hexa_elem_part");
}

void hexa_init(const Model& m, State& s) {
  const HexaModel& hm = m.hexa;
  const MaterialModel& mm = m.material;
  HexaState& h = s.hexa;
  const int64_t ne = hm.n;
  h.skip.assign(ne, 0);
  h.n_eroded = 0;
  h.mass_eroded = 0.0;
  h.col_eroded = -1;
  h.part_mass_eroded.assign(mm.npart, 0.0);
  h.col_part_eroded.assign(mm.npart, -1);
  for (int64_t p = 0; p < mm.npart; ++p)
    if (mm.part_erode[p]) {
      if (h.col_eroded < 0) {
        h.col_eroded = s.rec.add("hexa_eroded");
        s.rec.add("hexa_eroded_mass");
      }
      h.col_part_eroded[p] = s.rec.add("part_" + std::to_string(p) + "_eroded_mass");
    }
  h.ip_ptr.assign(ne + 1, 0);
  for (int64_t e = 0; e < ne; ++e) {
    const int64_t p = hm.elem_part[e];
    h.skip[e] = mm.type_of_part(p) == kMatRigid;
    h.ip_ptr[e + 1] = h.ip_ptr[e] + (h.skip[e] ? 0 : (mm.part_hexa_form[p] == 2 ? 8 : 1));
  }
  const int64_t nip = h.ip_ptr[ne];
  h.sig.assign(6 * nip, 0.0);
  h.hist.assign(nip, 0.0);
  h.grad0.assign(24 * nip, 0.0);
  h.fc_stride = 0;
  for (int64_t k = 0; k < mm.n; ++k) h.fc_stride = std::max(h.fc_stride, fu_chang_history_size(mm, k));
  h.fc_hist.assign(h.fc_stride * nip, 0.0);
  h.vol0.assign(ne, 0.0);
  h.mass.assign(ne, 0.0);
  h.mass_added.assign(ne, 0.0);
  h.hgq.assign(12 * ne, 0.0);
  h.hgk.assign(ne, 0.0);
  h.modulus.assign(ne, 0.0);
  h.elem_dt.assign(ne, INF);
  h.fbuf.assign(24 * ne, 0.0);
  h.dw_int.assign(ne, 0.0);
  h.dw_hg.assign(ne, 0.0);
  h.bad.assign(ne, 0);
  h.dt_min = INF;
  for (int64_t e = 0; e < ne; ++e) {
    if (h.skip[e]) continue;
    const int64_t p = hm.elem_part[e], mat = mm.mat_of_part(p);
    double x[8][3], v[8][3], bv[8][3], vol, amax;
    gather_element(m, s, e, x, v);
    mean_gradient(x, bv, vol, amax);
    if (!(vol > 0.0))
      throw InputError("model field 'hexa_elem_node': element " + std::to_string(e) + " of part " + std::to_string(p) +
                       " has a non-positive volume (check the node order: 1-4 bottom counter-clockwise, 5-8 top)");
    h.vol0[e] = vol;
    h.mass[e] = mm.p(mat, kRho) * vol;
    for (int a = 0; a < 8; ++a) {
      const int64_t nd = hm.elem_node[8 * e + a];
      if (s.node_body[nd] < 0) s.node_mass[nd] += h.mass[e] / 8.0;
    }
    h.modulus[e] = wave_modulus_solid(mm, mat);
    if (mm.type[mat] == kMatFoam || mm.type[mat] == kMatFuChang) {
      double* g0 = &h.grad0[24 * h.ip_ptr[e]];
      if (mm.part_hexa_form[p] == 1) {
        for (int a = 0; a < 8; ++a)
          for (int j = 0; j < 3; ++j) g0[3 * a + j] = bv[a][j] / vol;
      } else {
        for (int g = 0; g < 8; ++g) {
          double dn[8][3], B[8][3];
          dshape(G * XI[g], G * ETA[g], G * ZETA[g], dn);
          if (!(point_gradient(x, dn, B) > 0.0))
            throw InputError("model field 'hexa_elem_node': element " + std::to_string(e) + " of part " +
                             std::to_string(p) + " has a non-positive Jacobian at a Gauss point");
          for (int a = 0; a < 8; ++a)
            for (int j = 0; j < 3; ++j) g0[24 * g + 3 * a + j] = B[a][j];
        }
      }
    }
    const double c2 = h.modulus[e] / mm.p(mat, kRho);
    const double dt_phys = c2 > 0.0 ? (vol / amax) / std::sqrt(c2) : INF;
    h.elem_dt[e] = dt_phys;
    const int64_t* nodes = &hm.elem_node[8 * e];
    const double dt_e = std::isfinite(dt_phys)
                            ? scale_element_mass(dt_phys, h.mass[e], h.mass_added[e], m.control.tssfac,
                                                 m.control.dt_mass_scale, nodes, 8, s)
                            : INF;
    h.dt_min = std::min(h.dt_min, dt_e);
  }
  h.gather = make_gather(hm.elem_node, 8, h.skip);
}

void hexa_forces(const Model& m, State& s) {
  const HexaModel& hm = m.hexa;
  const MaterialModel& mm = m.material;
  HexaState& h = s.hexa;
  const int64_t ne = hm.n;
  if (ne == 0) return;
  const double dt = s.dt_prev;  // v^{n-1/2} spans t^{n-1} .. t^n
#ifdef PEDCERT_OPENMP
#pragma omp parallel for schedule(static)
#endif
  for (int64_t e = 0; e < ne; ++e) {
    if (h.skip[e]) continue;
    double* f = &h.fbuf[24 * e];
    for (int k = 0; k < 24; ++k) f[k] = 0.0;
    h.dw_int[e] = h.dw_hg[e] = 0.0;
    h.bad[e] = 0;
    const int64_t p = hm.elem_part[e], mat = mm.mat_of_part(p), type = mm.type[mat];
    double x[8][3], v[8][3], bv[8][3], vol, amax;
    gather_element(m, s, e, x, v);
    mean_gradient(x, bv, vol, amax);
    if (!(vol > 0.0)) {
      h.bad[e] = 1;
      continue;
    }
    if (type == kMatNull) {
      h.elem_dt[e] = INF;
      continue;
    }
    double B[8][3];
    for (int a = 0; a < 8; ++a)
      for (int j = 0; j < 3; ++j) B[a][j] = bv[a][j] / vol;
    double Lc[3][3];
    vel_grad(v, B, Lc);
    double modulus = wave_modulus_solid(mm, mat);
    double hg_modulus = modulus;  // GPa, the modulus that scales the hourglass stiffness
    const int64_t ip0 = h.ip_ptr[e];
    if (mm.part_hexa_form[p] == 1) {
      double* sg = &h.sig[6 * ip0];
      const double s_old[6] = {sg[0], sg[1], sg[2], sg[3], sg[4], sg[5]};
      double de[6];
      strain_increment(Lc, dt, de);
      if (type == kMatFoam) {
        double F[9];
        deformation_gradient(x, &h.grad0[24 * ip0], F);
        modulus = foam_stress(mm, mat, F, sg, h.hist[ip0], &hg_modulus);
      } else if (type == kMatFuChang) {
        double F[9];
        deformation_gradient(x, &h.grad0[24 * ip0], F);
        modulus = fu_chang_stress(mm, mat, F, Lc, sg, &h.fc_hist[h.fc_stride * ip0], &hg_modulus);
      } else {
        jaumann(Lc, dt, sg);
        solid_update(mm, mat, de, sg, h.hist[ip0]);
      }
      const double sm[6] = {0.5 * (s_old[0] + sg[0]), 0.5 * (s_old[1] + sg[1]), 0.5 * (s_old[2] + sg[2]),
                            0.5 * (s_old[3] + sg[3]), 0.5 * (s_old[4] + sg[4]), 0.5 * (s_old[5] + sg[5])};
      h.dw_int[e] = vol * contract(sm, de);
      add_stress_force(sg, B, vol, f);
      // Flanagan–Belytschko hourglass control, stiffness form: gamma_a = h_a - (h . x_i) B_ai is
      // orthogonal to every linear velocity field, so it resists only the hourglass modes.
      const double hgc = mm.part_hg_coef[p];
      if (hgc > 0.0) {
        double bb = 0.0;
        for (int a = 0; a < 8; ++a) bb += B[a][0] * B[a][0] + B[a][1] * B[a][1] + B[a][2] * B[a][2];
        // Flanagan & Belytschko (1981) scale: QH G V (B.B)/3 with the 1/8 of their gamma
        // normalisation (|gamma|^2 = 8 here). Scaled with the shear modulus (foam: no Poisson
        // coupling, G = E/2 of its tangent), QH = 0.1 gives about 0.15 of the fully integrated
        // element's hourglass-mode stiffness for every nu; with lambda + 2 mu and no 1/8 it was
        // 2.4-13x stiffer than the fully integrated element (review R1).
        //
        // For the foam the modulus is the loading curve's slope at the current strain (T1 at least),
        // not the tangent of the step: the unloading law's tangent (h = (W/Wmax)^(AB/(1-AB)), 19th
        // power for AB = 0.95) spikes and collapses within a few steps, and a hourglass stiffness
        // that followed it chattered (FCR impactor case 2 broke its energy balance at 12.6 ms).
        // The stiffness moves with the strain and the element's size, down as well as up. In the
        // rate form dQ = k du the work Q du equals d(Q^2 / 2k) + Q^2 dk / 2k^2: while k rises the work
        // is at least the stored Q^2 / 2k. A k that falls with Q kept (a mode loaded stiff, unloaded
        // soft) released energy the mode never received: part hourglass energies of -110 J in the GV
        // impactor runs (issue 5). So when k falls the stored forces fall with it, Q <- Q k / k_old,
        // as in a total form Q = k u: that share of the stored energy is dissipated, never returned,
        // and the work stays >= 0. (A stiffness that may only rise locked the modes of the bonnet-lead
        // foam: FCR impactor case 5 reached 42 % hourglass energy.)
        const double k = hgc * hourglass_shear_modulus(mm, mat, hg_modulus) * vol * bb / (3.0 * 8.0);
        const double k_old = h.hgk[e];
        h.hgk[e] = k;
        if (k < k_old) {
          const double r = k / k_old;
          for (int i = 0; i < 12; ++i) h.hgq[12 * e + i] *= r;
        }
        const double w01 = 0.5 * (Lc[0][1] - Lc[1][0]), w12 = 0.5 * (Lc[1][2] - Lc[2][1]),
                     w20 = 0.5 * (Lc[2][0] - Lc[0][2]);
        double* q = &h.hgq[12 * e];
        double dwh = 0.0;
        for (int al = 0; al < 4; ++al) {
          const double* hv = HV[al];
          double hx[3] = {0, 0, 0}, gam[8], qd[3] = {0, 0, 0};
          for (int a = 0; a < 8; ++a)
            for (int i = 0; i < 3; ++i) hx[i] += hv[a] * x[a][i];
          for (int a = 0; a < 8; ++a) {
            gam[a] = hv[a] - (hx[0] * B[a][0] + hx[1] * B[a][1] + hx[2] * B[a][2]);
            for (int i = 0; i < 3; ++i) qd[i] += gam[a] * v[a][i];
          }
          double* Q = q + 3 * al;
          // Co-rotate the stored force with the element spin, then add the stiffness increment.
          const double Qr[3] = {Q[0] + dt * (w01 * Q[1] - w20 * Q[2]), Q[1] + dt * (-w01 * Q[0] + w12 * Q[2]),
                                Q[2] + dt * (w20 * Q[0] - w12 * Q[1])};
          for (int i = 0; i < 3; ++i) {
            const double qn = Qr[i] + k * dt * qd[i];
            dwh += dt * 0.5 * (Q[i] + qn) * qd[i];
            Q[i] = qn;
          }
          for (int a = 0; a < 8; ++a)
            for (int i = 0; i < 3; ++i) f[3 * a + i] -= gam[a] * Q[i];
        }
        h.dw_hg[e] = dwh;
      }
    } else {
      // Selective-reduced: deviatoric part at the 2x2x2 Gauss points, volumetric part from the
      // element mean (B-bar) for the elastic and plastic materials. The foam has no Poisson
      // coupling, hence no volumetric locking to relieve: its whole law is integrated at the
      // 2x2x2 points, which keeps the nodal forces the exact gradient of its loading potential.
      // (An F-bar variant with the plain B^T sigma forces is not conservative and went unstable
      // in a 3x3x3 block crushed beyond 70 %.)
      const double trc = Lc[0][0] + Lc[1][1] + Lc[2][2];
      double dw = 0.0, tangent = 0.0;
      for (int g = 0; g < 8; ++g) {
        double dn[8][3], Bg[8][3];
        dshape(G * XI[g], G * ETA[g], G * ZETA[g], dn);
        const double detj = point_gradient(x, dn, Bg);
        if (!(detj > 0.0)) {
          h.bad[e] = 1;
          break;
        }
        double L[3][3];
        vel_grad(v, Bg, L);
        double* sg = &h.sig[6 * (ip0 + g)];
        const double s_old[6] = {sg[0], sg[1], sg[2], sg[3], sg[4], sg[5]};
        double de[6];
        strain_increment(L, dt, de);
        if (type == kMatFoam) {
          double F[9];
          deformation_gradient(x, &h.grad0[24 * (ip0 + g)], F);
          tangent = std::max(tangent, foam_stress(mm, mat, F, sg, h.hist[ip0 + g]));
        } else if (type == kMatFuChang) {
          double F[9];
          deformation_gradient(x, &h.grad0[24 * (ip0 + g)], F);
          tangent = std::max(tangent, fu_chang_stress(mm, mat, F, L, sg, &h.fc_hist[h.fc_stride * (ip0 + g)]));
        } else {
          double Lb[3][3];
          const double corr = (trc - (L[0][0] + L[1][1] + L[2][2])) / 3.0;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) Lb[i][j] = L[i][j] + (i == j ? corr : 0.0);
          double deb[6];
          strain_increment(Lb, dt, deb);
          jaumann(L, dt, sg);
          solid_update(mm, mat, deb, sg, h.hist[ip0 + g]);
        }
        const double sm[6] = {0.5 * (s_old[0] + sg[0]), 0.5 * (s_old[1] + sg[1]), 0.5 * (s_old[2] + sg[2]),
                              0.5 * (s_old[3] + sg[3]), 0.5 * (s_old[4] + sg[4]), 0.5 * (s_old[5] + sg[5])};
        dw += detj * contract(sm, de);
        add_stress_force(sg, Bg, detj, f);
      }
      if (type == kMatFoam || type == kMatFuChang) modulus = tangent;
      h.dw_int[e] = dw;
    }
    // Bulk viscosity (LS-DYNA's artificial viscosity, theory manual "bulk viscosity"): a pressure
    // q = rho l (Q1 l trD^2 - Q2 c trD) under compression, on the element mean; its work is
    // dissipated and counted as internal energy, as LS-DYNA does for TYPE = 1.
    const double rho0 = mm.p(mat, kRho), len = vol / amax, c = std::sqrt(modulus / rho0);
    const double trd = Lc[0][0] + Lc[1][1] + Lc[2][2];
    double qv = 0.0;  // Q of the step formula, 1/ms * mm
    // A compression rate below 1e-12 of c / l is round-off of a rigid motion (a free fall): no
    // viscosity, so that it cannot flicker the step.
    if (-trd * len > 1e-12 * c && (m.control.bulk_q1 > 0.0 || m.control.bulk_q2 > 0.0)) {
      const double rho = rho0 * h.vol0[e] / vol;
      qv = m.control.bulk_q2 * c - m.control.bulk_q1 * len * trd;
      const double q = rho * len * qv * (-trd);  // GPa
      for (int a = 0; a < 8; ++a)
        for (int i = 0; i < 3; ++i) f[3 * a + i] += vol * q * B[a][i];
      h.dw_int[e] -= vol * q * trd * dt;
    }
    h.modulus[e] = modulus;
    // Stable step with the viscosity: l / (Q + sqrt(Q^2 + c^2)) (= l / c without it).
    h.elem_dt[e] = len / (qv + std::sqrt(qv * qv + c * c));
  }
  // Serial: failure check (delete or abort), energies and mass scaling in element order; then the
  // node gather. A deleted element stays in the gather with a zero force buffer; its nodal mass is
  // kept, so momentum is conserved (LS-DYNA removes it; the difference is reported as mass).
  for (int64_t e = 0; e < ne; ++e)
    if (h.bad[e]) {
      if (mm.part_erode[hm.elem_part[e]]) {
        h.skip[e] = 1;
        h.bad[e] = 0;  // skipped from now on: never re-checked
        for (int k = 0; k < 24; ++k) h.fbuf[24 * e + k] = 0.0;
        h.dw_int[e] = h.dw_hg[e] = 0.0;
        ++h.n_eroded;
        h.mass_eroded += h.mass[e];
        h.part_mass_eroded[hm.elem_part[e]] += h.mass[e];
        continue;
      }
      std::ostringstream o;
      o << "hexa element " << e << " of part " << hm.elem_part[e] << " has a non-positive volume or Jacobian";
      throw KernelError(o.str());
    }
  double wi = 0.0, wh = 0.0, dtmin = INF;
  PartEnergySum part_sum{s.material};
  for (int64_t e = 0; e < ne; ++e) {
    if (h.skip[e]) continue;
    const int64_t p = hm.elem_part[e];
    wi += h.dw_int[e];
    wh += h.dw_hg[e];
    part_sum.add(p, h.dw_int[e], h.dw_hg[e]);
    if (!std::isfinite(h.elem_dt[e])) continue;
    const double dt_e = scale_element_mass(h.elem_dt[e], h.mass[e], h.mass_added[e], m.control.tssfac,
                                           m.control.dt_mass_scale, &hm.elem_node[8 * e], 8, s);
    if (dt_e < dtmin) {
      dtmin = dt_e;
      h.dt_min_elem = e;
    }
  }
  part_sum.finish();
  s.energy.internal += wi;
  s.energy.hourglass += wh;
  h.dt_min = dtmin;
  gather_add(h.gather, h.fbuf, s.node_f);
}

double hexa_stable_dt(const Model& m, const State& s) { return m.hexa.n ? s.hexa.dt_min : INF; }

void hexa_record(const Model&, State& s) {
  const HexaState& h = s.hexa;
  if (h.col_eroded < 0) return;
  s.rec.row[h.col_eroded] = double(h.n_eroded);
  s.rec.row[h.col_eroded + 1] = h.mass_eroded;
  for (size_t p = 0; p < h.col_part_eroded.size(); ++p)
    if (h.col_part_eroded[p] >= 0) s.rec.row[h.col_part_eroded[p]] = h.part_mass_eroded[p];
}

}  // namespace pedcert
