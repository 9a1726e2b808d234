// Belytschko–Tsay shells: co-rotational frame, Mindlin rates, through-thickness integration,
// stiffness-form hourglass control.
#include "pedcert/shell.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "pedcert/kernel.hpp"
#include "pedcert/mass_scaling.hpp"
#include "pedcert/material.hpp"

namespace pedcert {

namespace {

const double INF = std::numeric_limits<double>::infinity();

// Gauss-Legendre points and weights on [-1, 1] for NIP = 1..5 (elastic bending is exact from 2).
const double GP[5][5] = {{0.0},
                         {-0.5773502691896258, 0.5773502691896258},
                         {-0.7745966692414834, 0.0, 0.7745966692414834},
                         {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526},
                         {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640}};
const double GW[5][5] = {{2.0},
                         {1.0, 1.0},
                         {0.5555555555555556, 0.8888888888888888, 0.5555555555555556},
                         {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538},
                         {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                          0.2369268850561891}};

inline bool is_triangle(const int64_t* nd) { return nd[2] == nd[3]; }

// Rotational inertia per unit nodal mass, mm^2. Physical (t^2/12) is far too small for the
// explicit step, so it is scaled (standard for BT shells). The uniform-rotation transverse-shear
// mode has w^2 = kappa G / (rho alpha); keeping it below the membrane limit 2c/L, c^2 =
// E / (rho (1 - nu^2)), needs alpha >= kappa (1 - nu^2) L^2 / (8 (1 + nu)), at most 0.104 L^2
// (nu = 0, kappa = 5/6). A/12 failed that for nu < 0.15 (review R1); A/8 holds for every nu >= 0
// with a 20 % margin. t^2/4 covers thick elements.
inline double rot_inertia_factor(double area, double t) { return area / 8.0 + t * t / 4.0; }

struct Frame {
  double e1[3], e2[3], e3[3];
  double xl[4], yl[4];  // local in-plane coordinates relative to the centre
  double zl[4];         // warping heights relative to the centre, mm (z_a = zbar * (1,-1,1,-1))
  double area;
  double lmax;          // longest side, mm
};

// Co-rotational frame: e3 normal to the diagonals, e1 along side 1-2 projected onto the plane.
bool make_frame(const double x[4][3], Frame& fr) {
  double d31[3], d42[3], s12[3];
  for (int i = 0; i < 3; ++i) {
    d31[i] = x[2][i] - x[0][i];
    d42[i] = x[3][i] - x[1][i];
    s12[i] = x[1][i] - x[0][i];
  }
  double n[3] = {d31[1] * d42[2] - d31[2] * d42[1], d31[2] * d42[0] - d31[0] * d42[2],
                 d31[0] * d42[1] - d31[1] * d42[0]};
  const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  const double dd = d31[0] * d31[0] + d31[1] * d31[1] + d31[2] * d31[2] + d42[0] * d42[0] + d42[1] * d42[1] +
                    d42[2] * d42[2];
  if (!(nn > 1e-12 * dd)) return false;
  for (int i = 0; i < 3; ++i) fr.e3[i] = n[i] / nn;
  const double s3 = s12[0] * fr.e3[0] + s12[1] * fr.e3[1] + s12[2] * fr.e3[2];
  double e1[3] = {s12[0] - s3 * fr.e3[0], s12[1] - s3 * fr.e3[1], s12[2] - s3 * fr.e3[2]};
  const double n1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
  if (!(n1 > 0.0)) return false;
  for (int i = 0; i < 3; ++i) fr.e1[i] = e1[i] / n1;
  const double* a = fr.e3;
  const double* b = fr.e1;
  fr.e2[0] = a[1] * b[2] - a[2] * b[1];
  fr.e2[1] = a[2] * b[0] - a[0] * b[2];
  fr.e2[2] = a[0] * b[1] - a[1] * b[0];
  double c[3] = {0, 0, 0};
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < 3; ++i) c[i] += 0.25 * x[k][i];
  fr.lmax = 0.0;
  for (int k = 0; k < 4; ++k) {
    double r[3], sd[3];
    for (int i = 0; i < 3; ++i) {
      r[i] = x[k][i] - c[i];
      sd[i] = x[(k + 1) % 4][i] - x[k][i];
    }
    fr.xl[k] = r[0] * fr.e1[0] + r[1] * fr.e1[1] + r[2] * fr.e1[2];
    fr.yl[k] = r[0] * fr.e2[0] + r[1] * fr.e2[1] + r[2] * fr.e2[2];
    fr.zl[k] = r[0] * fr.e3[0] + r[1] * fr.e3[1] + r[2] * fr.e3[2];
    fr.lmax = std::max(fr.lmax, std::sqrt(sd[0] * sd[0] + sd[1] * sd[1] + sd[2] * sd[2]));
  }
  fr.area = 0.5 * ((fr.xl[2] - fr.xl[0]) * (fr.yl[3] - fr.yl[1]) + (fr.xl[1] - fr.xl[3]) * (fr.yl[2] - fr.yl[0]));
  return fr.area > 0.0;
}

inline void to_local(const Frame& fr, const double g[3], double l[3]) {
  l[0] = g[0] * fr.e1[0] + g[1] * fr.e1[1] + g[2] * fr.e1[2];
  l[1] = g[0] * fr.e2[0] + g[1] * fr.e2[1] + g[2] * fr.e2[2];
  l[2] = g[0] * fr.e3[0] + g[1] * fr.e3[1] + g[2] * fr.e3[2];
}

inline void to_global(const Frame& fr, const double l[3], double* g) {
  for (int i = 0; i < 3; ++i) g[i] = l[0] * fr.e1[i] + l[1] * fr.e2[i] + l[2] * fr.e3[i];
}

// Characteristic length: area over the longest side (quads); smallest altitude (triangles).
inline double char_length(const Frame& fr, bool tri) { return (tri ? 2.0 : 1.0) * fr.area / fr.lmax; }

}  // namespace

void shell_load(const FieldMap& f, Model& m) {
  ShellModel& sh = m.shell;
  sh.n = field_rows(f, "shell_elem_node");
  sh.elem_node = take_i64(f, "shell_elem_node", {-1, 4}, false);
  if (sh.n == 0) {
    for (const char* name : {"shell_elem_part", "shell_elem_thickness"})
      if (has_field(f, name)) throw InputError(std::string("model field '") + name + "' given without 'shell_elem_node'");
    return;
  }
  sh.elem_part = take_i64(f, "shell_elem_part", {sh.n});
  sh.elem_thickness = take_f64(f, "shell_elem_thickness", {sh.n});
  check_index(sh.elem_node, m.node.n, "shell_elem_node");
  check_index(sh.elem_part, m.material.npart, "shell_elem_part");
  for (int64_t e = 0; e < sh.n; ++e) {
    if (!(sh.elem_thickness[e] > 0.0))
      throw InputError("model field 'shell_elem_thickness': element " + std::to_string(e) + " needs a positive thickness");
    const int64_t* nd = &sh.elem_node[4 * e];
    if (nd[0] == nd[1] || nd[1] == nd[2] || nd[0] == nd[2] || nd[0] == nd[3] || nd[1] == nd[3])
      throw InputError("model field 'shell_elem_node': element " + std::to_string(e) +
                       " repeats a node (only a triangle's node 4 = node 3 is allowed)");
    if (m.material.type_of_part(sh.elem_part[e]) == kMatFoam)
      throw InputError("model field 'shell_elem_part': element " + std::to_string(e) +
                       " uses a foam material, which is for hexahedra only");
  }
}

void shell_init(const Model& m, State& s) {
  const ShellModel& sm = m.shell;
  const MaterialModel& mm = m.material;
  ShellState& h = s.shell;
  const int64_t ne = sm.n;
  h.skip.assign(ne, 0);
  h.ip_ptr.assign(ne + 1, 0);
  for (int64_t e = 0; e < ne; ++e) {
    const int64_t p = sm.elem_part[e];
    h.skip[e] = mm.type_of_part(p) == kMatRigid;
    h.ip_ptr[e + 1] = h.ip_ptr[e] + (h.skip[e] ? 0 : mm.part_shell_nip[p]);
  }
  h.sig.assign(5 * h.ip_ptr[ne], 0.0);
  h.hist.assign(h.ip_ptr[ne], 0.0);
  h.mass.assign(ne, 0.0);
  h.mass_added.assign(ne, 0.0);
  h.hgq.assign(5 * ne, 0.0);
  h.hg_ratio.assign(2 * ne, 1.0);
  h.elem_dt.assign(ne, INF);
  h.fbuf.assign(12 * ne, 0.0);
  h.mbuf.assign(12 * ne, 0.0);
  h.dw_int.assign(ne, 0.0);
  h.dw_hg.assign(ne, 0.0);
  h.bad.assign(ne, 0);
  h.dt_min = INF;
  for (int64_t e = 0; e < ne; ++e) {
    if (h.skip[e]) continue;
    const int64_t p = sm.elem_part[e], mat = mm.mat_of_part(p);
    const int64_t* nd = &sm.elem_node[4 * e];
    double x[4][3];
    for (int a = 0; a < 4; ++a)
      for (int i = 0; i < 3; ++i) x[a][i] = s.node_x[3 * nd[a] + i];
    Frame fr;
    if (!make_frame(x, fr))
      throw InputError("model field 'shell_elem_node': element " + std::to_string(e) + " of part " + std::to_string(p) +
                       " has no area (collinear or coincident nodes)");
    const bool tri = is_triangle(nd);
    const int nn = tri ? 3 : 4;
    const double t = sm.elem_thickness[e];
    h.mass[e] = mm.p(mat, kRho) * t * fr.area;
    const double c2 = wave_modulus_shell(mm, mat) / mm.p(mat, kRho);
    const double dt_phys = c2 > 0.0 ? char_length(fr, tri) / std::sqrt(c2) : INF;
    h.elem_dt[e] = dt_phys;
    for (int a = 0; a < nn; ++a)
      if (s.node_body[nd[a]] < 0) s.node_mass[nd[a]] += h.mass[e] / nn;
    double dt_e = INF;
    if (std::isfinite(dt_phys))
      dt_e = scale_element_mass(dt_phys, h.mass[e], h.mass_added[e], m.control.tssfac, m.control.dt_mass_scale, nd,
                                nn, s);
    h.dt_min = std::min(h.dt_min, dt_e);
    const double alpha = rot_inertia_factor(fr.area, t);
    for (int a = 0; a < nn; ++a)
      if (s.node_body[nd[a]] < 0) s.node_rot_inertia[nd[a]] += alpha * (h.mass[e] + h.mass_added[e]) / nn;
  }
  h.gather = make_gather(sm.elem_node, 4, h.skip);
}

void shell_forces(const Model& m, State& s) {
  const ShellModel& sm = m.shell;
  const MaterialModel& mm = m.material;
  ShellState& h = s.shell;
  const int64_t ne = sm.n;
  if (ne == 0) return;
  const double dt = s.dt_prev;
#ifdef PEDCERT_OPENMP
#pragma omp parallel for schedule(static)
#endif
  for (int64_t e = 0; e < ne; ++e) {
    if (h.skip[e]) continue;
    double* fo = &h.fbuf[12 * e];
    double* mo = &h.mbuf[12 * e];
    for (int k = 0; k < 12; ++k) fo[k] = mo[k] = 0.0;
    h.dw_int[e] = h.dw_hg[e] = 0.0;
    h.bad[e] = 0;
    const int64_t p = sm.elem_part[e], mat = mm.mat_of_part(p);
    if (mm.type[mat] == kMatNull) {
      h.elem_dt[e] = INF;
      continue;
    }
    const int64_t* nd = &sm.elem_node[4 * e];
    double x[4][3], vl[4][3], wl[4][3];
    Frame fr;
    for (int a = 0; a < 4; ++a)
      for (int i = 0; i < 3; ++i) x[a][i] = s.node_x[3 * nd[a] + i];
    if (!make_frame(x, fr)) {
      h.bad[e] = 1;
      continue;
    }
    for (int a = 0; a < 4; ++a) {
      to_local(fr, &s.node_v[3 * nd[a]], vl[a]);
      to_local(fr, &s.node_omega[3 * nd[a]], wl[a]);
    }
    const double A = fr.area, t = sm.elem_thickness[e];
    const double* X = fr.xl;
    const double* Y = fr.yl;
    const double B1[4] = {(Y[1] - Y[3]) / (2 * A), (Y[2] - Y[0]) / (2 * A), (Y[3] - Y[1]) / (2 * A),
                          (Y[0] - Y[2]) / (2 * A)};
    const double B2[4] = {(X[3] - X[1]) / (2 * A), (X[0] - X[2]) / (2 * A), (X[1] - X[3]) / (2 * A),
                          (X[2] - X[0]) / (2 * A)};
    // Mindlin rates at the centre: membrane d, curvature k (engineering shear), transverse shear g.
    double dxx = 0, dyy = 0, gxy = 0, kxx = 0, kyy = 0, kxy = 0, gxz = 0, gyz = 0;
    for (int a = 0; a < 4; ++a) {
      dxx += B1[a] * vl[a][0];
      dyy += B2[a] * vl[a][1];
      gxy += B2[a] * vl[a][0] + B1[a] * vl[a][1];
      kxx += B1[a] * wl[a][1];
      kyy -= B2[a] * wl[a][0];
      kxy += B2[a] * wl[a][1] - B1[a] * wl[a][0];
      gxz += B1[a] * vl[a][2] + 0.25 * wl[a][1];
      gyz += B2[a] * vl[a][2] - 0.25 * wl[a][0];
    }
    // The BT frame follows side 1-2, not the material: rotate the stored stresses by the
    // in-plane material spin relative to the frame (Jaumann in the element frame), so that a
    // homogeneous motion with spin leaves every element with the same stress whatever its shape.
    const double spin_mat = 0.5 * (B1[0] * vl[0][1] + B1[1] * vl[1][1] + B1[2] * vl[2][1] + B1[3] * vl[3][1] -
                                   B2[0] * vl[0][0] - B2[1] * vl[1][0] - B2[2] * vl[2][0] - B2[3] * vl[3][0]);
    const double spin_frame = (vl[1][1] - vl[0][1]) / (X[1] - X[0]);
    const double wdt = (spin_mat - spin_frame) * dt;
    const int nip = int(mm.part_shell_nip[p]);
    const int64_t ip0 = h.ip_ptr[e];
    for (int k = 0; k < nip; ++k) {
      double* sg = &h.sig[5 * (ip0 + k)];
      const double sxx = sg[0], syy = sg[1], sxy = sg[2], syz = sg[3], szx = sg[4];
      sg[0] = sxx - 2.0 * wdt * sxy;
      sg[1] = syy + 2.0 * wdt * sxy;
      sg[2] = sxy + wdt * (sxx - syy);
      sg[3] = syz + wdt * szx;
      sg[4] = szx - wdt * syz;
    }
    double Nxx = 0, Nyy = 0, Nxy = 0, Mxx = 0, Myy = 0, Mxy = 0, Qxz = 0, Qyz = 0, dw = 0;
    // Section tangent of a plastic shell relative to E: membrane sum w E_t/E / sum w, bending with z^2.
    const bool plastic = mm.type[mat] == kMatPlastic;
    double rm_num = 0.0, rm_den = 0.0, rb_num = 0.0, rb_den = 0.0;
    for (int k = 0; k < nip; ++k) {
      const double z = GP[nip - 1][k] * 0.5 * t, wz = GW[nip - 1][k] * 0.5 * t;
      double* sg = &h.sig[5 * (ip0 + k)];
      const double so[5] = {sg[0], sg[1], sg[2], sg[3], sg[4]};
      const double de[5] = {dt * (dxx + z * kxx), dt * (dyy + z * kyy), 0.5 * dt * (gxy + z * kxy), dt * gyz, dt * gxz};
      shell_update(mm, mat, de, sg, h.hist[ip0 + k]);
      dw += wz * (0.5 * (so[0] + sg[0]) * de[0] + 0.5 * (so[1] + sg[1]) * de[1] + (so[2] + sg[2]) * de[2] +
                  0.5 * (so[3] + sg[3]) * de[3] + 0.5 * (so[4] + sg[4]) * de[4]);
      Nxx += wz * sg[0];
      Nyy += wz * sg[1];
      Nxy += wz * sg[2];
      Mxx += wz * z * sg[0];
      Myy += wz * z * sg[1];
      Mxy += wz * z * sg[2];
      Qyz += wz * sg[3];
      Qxz += wz * sg[4];
      if (plastic) {
        const double r = shell_point_tangent_ratio(mm, mat, sg, h.hist[ip0 + k]);
        rm_num += wz * r;
        rm_den += wz;
        rb_num += wz * z * z * r;
        rb_den += wz * z * z;
      }
    }
    h.dw_int[e] = A * dw;
    double fl[4][3], ml[4][3];
    for (int a = 0; a < 4; ++a) {
      fl[a][0] = A * (B1[a] * Nxx + B2[a] * Nxy);
      fl[a][1] = A * (B2[a] * Nyy + B1[a] * Nxy);
      fl[a][2] = A * (B1[a] * Qxz + B2[a] * Qyz);
      ml[a][0] = A * (-B2[a] * Myy - B1[a] * Mxy - 0.25 * Qyz);
      ml[a][1] = A * (B1[a] * Mxx + B2[a] * Mxy + 0.25 * Qxz);
      ml[a][2] = 0.0;  // no drilling stiffness
    }
    // Hourglass control (stiffness form) on the in-plane, w and bending modes. gamma is orthogonal
    // to every linear field, so constant strain states and triangles see no hourglass force.
    const double hgc = mm.part_hg_coef[p];
    const double Em = plane_stress_modulus(mm, mat);
    if (hgc > 0.0) {
      const double hv[4] = {1, -1, 1, -1};
      double hx = 0, hy = 0, bb = 0;
      for (int a = 0; a < 4; ++a) {
        hx += hv[a] * X[a];
        hy += hv[a] * Y[a];
        bb += B1[a] * B1[a] + B2[a] * B2[a];
      }
      double gam[4], qd[5] = {0, 0, 0, 0, 0};
      double gz = 0.0, rot_x = 0.0, rot_y = 0.0;
      for (int a = 0; a < 4; ++a) {
        gam[a] = hv[a] - hx * B1[a] - hy * B2[a];
        qd[0] += gam[a] * vl[a][0];
        qd[1] += gam[a] * vl[a][1];
        qd[2] += gam[a] * vl[a][2];
        qd[3] += gam[a] * wl[a][0];
        qd[4] += gam[a] * wl[a][1];
        gz += gam[a] * fr.zl[a];
        rot_x += B2[a] * vl[a][2];
        rot_y -= B1[a] * vl[a][2];
      }
      // Warped element: a rigid rotation (rot_x, rot_y) about the in-plane axes moves the nodes
      // in-plane by rot x z_a, which is the membrane hourglass pattern (z_a = zbar h_a). Remove it
      // from the membrane hourglass rates (the rigid-body projection of Belytschko, Wong and Chiang
      // 1992 / Belytschko and Leviathan 1994, restricted to the two rotations the warping couples);
      // the conjugate normal forces below keep the power Q . qd and the equilibrium exact.
      qd[0] -= gz * rot_y;
      qd[1] += gz * rot_x;
      const double km = hgc * Em * t * A * bb / 8.0;
      const double kw = hgc * Em * t * t * t * bb / 12.0;
      const double kr = hgc * Em * t * t * t * A * bb / 192.0;
      double* Q = &h.hgq[5 * e];
      // A plastic shell's hourglass stiffness follows its section's current tangent (issue 21: with
      // the elastic modulus the modes of a yielding steel bonnet stayed 0.1 x 210 GPa stiff against a
      // 0.355 GPa tangent and took 22 % of the impactor energy). When the tangent falls the stored
      // forces fall with it (Q <- Q r / r_old, the foam's rule in hexa.cpp): that share of the stored
      // energy is dissipated, never returned, so the hourglass work stays >= 0. Elastic shells and
      // elastic states keep r = 1 exactly (the stiffness of before, bit for bit).
      double rm = 1.0, rb = 1.0;
      if (plastic) {
        rm = rm_den > 0.0 ? rm_num / rm_den : 1.0;
        rb = rb_den > 0.0 ? rb_num / rb_den : rm;
        double* ro = &h.hg_ratio[2 * e];
        if (rm < ro[0])
          for (int i : {0, 1}) Q[i] *= rm / ro[0];
        if (rb < ro[1])
          for (int i : {2, 3, 4}) Q[i] *= rb / ro[1];
        ro[0] = rm;
        ro[1] = rb;
      }
      const double kk[5] = {km * rm, km * rm, kw * rb, kr * rb, kr * rb};
      double dwh = 0.0;
      for (int i = 0; i < 5; ++i) {
        const double qn = Q[i] + kk[i] * dt * qd[i];
        dwh += dt * 0.5 * (Q[i] + qn) * qd[i];
        Q[i] = qn;
      }
      h.dw_hg[e] = dwh;
      for (int a = 0; a < 4; ++a) {
        fl[a][0] += gam[a] * Q[0];
        fl[a][1] += gam[a] * Q[1];
        fl[a][2] += gam[a] * Q[2] + gz * (B1[a] * Q[0] + B2[a] * Q[1]);
        ml[a][0] += gam[a] * Q[3];
        ml[a][1] += gam[a] * Q[4];
      }
    }
    for (int a = 0; a < 4; ++a) {
      double g[3];
      to_global(fr, fl[a], g);
      for (int i = 0; i < 3; ++i) fo[3 * a + i] = -g[i];
      to_global(fr, ml[a], g);
      for (int i = 0; i < 3; ++i) mo[3 * a + i] = -g[i];
    }
    h.elem_dt[e] = char_length(fr, is_triangle(nd)) / std::sqrt(wave_modulus_shell(mm, mat) / mm.p(mat, kRho));
  }
  for (int64_t e = 0; e < ne; ++e)
    if (h.bad[e]) {
      std::ostringstream o;
      o << "shell element " << e << " of part " << sm.elem_part[e] << " has collapsed (no area)";
      throw KernelError(o.str());
    }
  double wi = 0.0, wh = 0.0, dtmin = INF;
  PartEnergySum part_sum{s.material};
  for (int64_t e = 0; e < ne; ++e) {
    if (h.skip[e]) continue;
    const int64_t p = sm.elem_part[e];
    wi += h.dw_int[e];
    wh += h.dw_hg[e];
    part_sum.add(p, h.dw_int[e], h.dw_hg[e]);
    if (!std::isfinite(h.elem_dt[e])) continue;
    const int64_t* nd = &sm.elem_node[4 * e];
    const int nn = is_triangle(nd) ? 3 : 4;
    const double before = h.mass_added[e];
    const double dt_e = scale_element_mass(h.elem_dt[e], h.mass[e], h.mass_added[e], m.control.tssfac,
                                           m.control.dt_mass_scale, nd, nn, s);
    if (dt_e < dtmin) {
      dtmin = dt_e;
      h.dt_min_elem = e;
    }
    if (h.mass_added[e] > before) {  // keep the rotary inertia in step with the added mass
      const double t = sm.elem_thickness[e];
      const double area = h.mass[e] / (mm.p(mm.mat_of_part(p), kRho) * t);
      for (int a = 0; a < nn; ++a)
        if (s.node_body[nd[a]] < 0)
          s.node_rot_inertia[nd[a]] += rot_inertia_factor(area, t) * (h.mass_added[e] - before) / nn;
    }
  }
  part_sum.finish();
  s.energy.internal += wi;
  s.energy.hourglass += wh;
  h.dt_min = dtmin;
  gather_add(h.gather, h.fbuf, s.node_f);
  gather_add(h.gather, h.mbuf, s.node_moment);
}

double shell_stable_dt(const Model& m, const State& s) { return m.shell.n ? s.shell.dt_min : INF; }

void shell_record(const Model&, State&) {}

}  // namespace pedcert
