// Contact resolution: penalty normal force with viscous damping, Coulomb stick/slip return
// map, work into the interface, and assembly to nodes in a fixed serial order.
#include <algorithm>
#include <cmath>
#include <limits>

#include "pedcert/contact.hpp"
#include "pedcert/elementary.hpp"
#include "pedcert/kernel.hpp"
#include "pedcert/state.hpp"

#ifdef PEDCERT_OPENMP
#include <omp.h>
#endif

namespace pedcert {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

inline double reduced_mass(double m1, double m2) {
  if (std::isinf(m1)) return m2;
  if (std::isinf(m2)) return m1;
  return m1 * m2 / (m1 + m2);
}
}  // namespace

void coulomb_return(double ft[3], const double n[3], double fn, const double vt[3], double kt, double dt,
                    double fs, double fd, double dc) {
  // Carry the old tangential force into the current tangent plane, keeping its magnitude.
  const double mag = std::sqrt(ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2]);
  const double fn_old = ft[0] * n[0] + ft[1] * n[1] + ft[2] * n[2];
  for (int k = 0; k < 3; ++k) ft[k] -= fn_old * n[k];
  const double mag_p = std::sqrt(ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2]);
  if (mag_p > 0.0)
    for (int k = 0; k < 3; ++k) ft[k] *= mag / mag_p;
  // Elastic trial (stick), then return to the Coulomb cone (slip).
  for (int k = 0; k < 3; ++k) ft[k] -= kt * dt * vt[k];
  const double speed = std::sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
  const double mu = fd + (fs - fd) * em::exp(-dc * speed);
  const double limit = mu * std::max(fn, 0.0);
  const double trial = std::sqrt(ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2]);
  if (trial > limit) {
    const double r = trial > 0.0 ? limit / trial : 0.0;
    for (int k = 0; k < 3; ++k) ft[k] *= r;
  }
}

// Contact masses of nodes and segments (contact.hpp). Computed at the first cycle, when the
// element stages and the rigid stage have filled node and body masses.
void contact_prepare_masses(const Model& m, const State& s, ContactState& cs) {
  const ContactModel& c = m.contact;
  const int64_t n = m.node.n;
  std::vector<double> seg_area(c.nseg), node_area(n, 0.0);
  for (int64_t e = 0; e < c.nseg; ++e) {
    seg_area[e] = cs.seg_size[e] * cs.seg_size[e];
    const bool tri = c.seg_node[4 * e + 3] == c.seg_node[4 * e + 2];
    for (int a = 0; a < (tri ? 3 : 4); ++a) node_area[c.seg_node[4 * e + a]] += seg_area[e] / (tri ? 3.0 : 4.0);
  }
  std::vector<double> body_area(s.rigid.body_mass.size(), 0.0);
  for (int64_t i = 0; i < n; ++i) {
    const int64_t b = s.node_body[i];
    if (b < 0) continue;
    if (b >= int64_t(body_area.size()))
      throw KernelError("contact: node " + std::to_string(i) + " belongs to rigid body " + std::to_string(b) +
                        " whose mass is not known");
    body_area[b] += node_area[i];
  }
  cs.node_cmass.assign(n, 0.0);
  for (int64_t i = 0; i < n; ++i) {
    const int64_t b = s.node_body[i];
    if (b >= 0) cs.node_cmass[i] = body_area[b] > 0.0 ? s.rigid.body_mass[b] * node_area[i] / body_area[b] : 0.0;
    else if (s.node_mass[i] > 0.0) cs.node_cmass[i] = s.node_mass[i];
    else cs.node_cmass[i] = kInf;  // massless nodes are fully fixed (make_state checked)
  }
  cs.node_area = node_area;
  cs.seg_slave_area.assign(c.nseg, 0.0);
  cs.node_flag.assign(n, 0);
  cs.seg_mass.assign(c.nseg, 0.0);
  for (int64_t e = 0; e < c.nseg; ++e) {
    const bool tri = c.seg_node[4 * e + 3] == c.seg_node[4 * e + 2];
    double ms = 0.0;
    for (int a = 0; a < (tri ? 3 : 4); ++a) {
      const int64_t i = c.seg_node[4 * e + a];
      ms += std::isinf(cs.node_cmass[i]) ? kInf : cs.node_cmass[i] * (seg_area[e] / (tri ? 3.0 : 4.0)) / node_area[i];
    }
    cs.seg_mass[e] = ms;
  }
  cs.masses_ready = true;
}

void contact_resolve_pass(const Model& m, State& s, ContactState& cs, ContactPass& p, const ContactPass& opp) {
  const ContactModel& c = m.contact;
  const int64_t i = p.iface, ns = int64_t(p.slave.size()), nc = kSlots * ns;
  const double fs = c.param(i, kFs), fd = c.param(i, kFd), dc = c.param(i, kDc), zeta = c.param(i, kZeta);
  const bool soft = c.param(i, kSoft) != 0.0;
  const double sfs = c.param(i, kSfs), pen_scale = c.param(i, kPenScale);
  const double dt_c = cs.dt_c, dt_prev = s.dt_prev;
  p.work.resize(nc);  // every row is written below (no clearing)
  p.stored.resize(nc);
  double* work = p.work.data();
  double* stored = p.stored.data();
  // Mass shares and half weights of eq. 6 (contact.hpp), from this cycle's contacts, serially.
  if (soft) {
    for (int64_t q = 0; q < nc; ++q)
      if (p.seg[q] >= 0) cs.seg_slave_area[p.seg[q]] += cs.node_area[p.slave[q % ns]];
    const int64_t no = int64_t(opp.slave.size());
    for (int64_t q = 0; q < kSlots * no; ++q)
      if (opp.seg[q] >= 0) cs.node_flag[opp.slave[q % no]] = 1;
  }
  // One iteration per contact (row q of slot q / ns).
#ifdef PEDCERT_OPENMP
#pragma omp parallel for schedule(static) if (nc > 1024)  // small passes: threads cost more than they save
#endif
  for (int64_t q = 0; q < nc; ++q) {
    const int64_t node = p.slave[q % ns], e = p.seg[q];
    double* F = &p.f[3 * q];
    if (e < 0 && p.seg_prev[q] < 0) {  // no pair this cycle or the last: no force, no work (as below)
      work[q] = 0.0;
      stored[q] = 0.0;
      p.kmin_over_m[q] = 0.0;
      p.fel[q] = 0.0;
      for (int kk = 0; kk < 3; ++kk) p.ft[3 * q + kk] = p.f_prev[3 * q + kk] = F[kk] = 0.0;
      continue;
    }
    // Relative velocities v^{n-1/2} of the slave against its segment point of this cycle
    // (vrel) and of last cycle (vrel_prev): each force is paired with the motion of its own
    // pair in the work integral, so a change of segment or of projection point neither
    // creates nor hides energy (the sum over steps is then exactly the work that enters the
    // kinetic energy of the central-difference update).
    auto rel_velocity = [&](int64_t seg, const double* Nw, double out[3]) {
      for (int k = 0; k < 3; ++k) out[k] = 0.0;
      if (seg < 0) return;
      for (int k = 0; k < 3; ++k) {
        out[k] = s.node_v[3 * node + k];
        for (int a = 0; a < 4; ++a) out[k] -= Nw[a] * s.node_v[3 * c.seg_node[4 * seg + a] + k];
      }
    };
    double vrel[3], vrel_prev[3];
    rel_velocity(e, &p.N[4 * q], vrel);
    rel_velocity(p.seg_prev[q], &p.N_prev[4 * q], vrel_prev);
    double fnew[3] = {0.0, 0.0, 0.0};
    stored[q] = 0.0;
    p.kmin_over_m[q] = 0.0;
    double m2 = 0.0, wp = 1.0;  // segment mass share, pass weight
    if (e >= 0) {
      m2 = cs.seg_mass[e];
      if (soft) {
        const double sum = cs.seg_slave_area[e];
        if (sum > cs.node_area[node] && std::isfinite(m2)) m2 *= cs.node_area[node] / sum;
        const int64_t* sn = &c.seg_node[4 * e];
        if (cs.node_flag[sn[0]] || cs.node_flag[sn[1]] || cs.node_flag[sn[2]] || cs.node_flag[sn[3]]) wp = 0.5;
      }
    }
    const double mstar = e >= 0 ? reduced_mass(cs.node_cmass[node], m2) : 0.0;
    if (e >= 0 && std::isfinite(mstar) && mstar > 0.0) {
      const double* n = &p.nrm[3 * q];
      const double k = soft ? wp * 0.5 * sfs * mstar / (dt_c * dt_c) : pen_scale * c.seg_k[e];
      const double cdamp = 2.0 * zeta * std::sqrt(k * mstar * wp);  // wp (2 zeta sqrt(k0 m*)), k = wp k0
      const double vn = vrel[0] * n[0] + vrel[1] * n[1] + vrel[2] * n[2];
      // No adhesion (as LS-DYNA): while separating the damping term may exceed the spring term;
      // the total normal force is clamped at zero instead of pulling the surfaces together.
      // Elastic part incremental on a kept segment (stiffness changes never add spring energy).
      const double fel = e == p.seg_prev[q] ? std::max(0.0, p.fel[q] + k * (p.gap_last[q] - p.gap[q]))
                                            : std::max(0.0, -k * p.gap[q]);
      p.fel[q] = fel;
      p.gap_last[q] = p.gap[q];
      const double fn = std::max(0.0, fel - cdamp * vn);
      const double vt[3] = {vrel[0] - vn * n[0], vrel[1] - vn * n[1], vrel[2] - vn * n[2]};
      double* ft = &p.ft[3 * q];
      coulomb_return(ft, n, fn, vt, k, dt_prev, fs, fd, dc);
      for (int kk = 0; kk < 3; ++kk) fnew[kk] = fn * n[kk] + ft[kk];
      p.kmin_over_m[q] = k / mstar;
      stored[q] = 0.5 * fel * fel / k + 0.5 * (ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2]) / k;
    } else {
      for (int kk = 0; kk < 3; ++kk) p.ft[3 * q + kk] = 0.0;
      p.fel[q] = 0.0;
    }
    // Work into the interface over the last step (trapezoid, x^n - x^{n-1} = v^{n-1/2} dt).
    double w = 0.0;
    for (int kk = 0; kk < 3; ++kk) w -= 0.5 * (p.f_prev[3 * q + kk] * vrel_prev[kk] + fnew[kk] * vrel[kk]) * dt_prev;
    work[q] = w;
    for (int kk = 0; kk < 3; ++kk) p.f_prev[3 * q + kk] = F[kk] = fnew[kk];
  }
  // Serial assembly in contact order: bit-identical for any thread count.
  const int64_t a0 = c.a_nodes_ptr[i];
  double* Fi = &cs.if_force[3 * i];
  double energy = 0.0, elastic = 0.0;
  for (int64_t q = 0; q < nc; ++q) {
    energy += work[q];
    elastic += stored[q];
    const int64_t e = p.seg[q];
    if (e < 0) continue;
    const double* F = &p.f[3 * q];
    const double* N = &p.N[4 * q];
    const int64_t node = p.slave[q % ns];
    cs.if_pen[i] = std::max(cs.if_pen[i], -p.gap[q]);
    for (int k = 0; k < 3; ++k) s.node_f[3 * node + k] += F[k];
    for (int a = 0; a < 4; ++a)
      for (int k = 0; k < 3; ++k) s.node_f[3 * c.seg_node[4 * e + a] + k] -= N[a] * F[k];
    if (p.side == 0) {  // slave on side A: its list is the interface's A-node list, in order
      for (int k = 0; k < 3; ++k) Fi[k] += F[k], cs.a_force[3 * (a0 + q % ns) + k] += F[k];
    } else {
      for (int k = 0; k < 3; ++k) Fi[k] -= F[k];
      const int64_t* loc = &c.a_seg_local[4 * (c.a_ptr[i] + p.seg_pos[q])];
      for (int a = 0; a < 4; ++a)
        for (int k = 0; k < 3; ++k) cs.a_force[3 * loc[a] + k] -= N[a] * F[k];
    }
  }
  cs.if_energy[i] += energy;
  cs.if_elastic[i] += elastic;
  if (soft) {  // leave the scratch arrays zero for the next pass
    for (int64_t q = 0; q < nc; ++q)
      if (p.seg[q] >= 0) cs.seg_slave_area[p.seg[q]] = 0.0;
    const int64_t no = int64_t(opp.slave.size());
    for (int64_t q = 0; q < kSlots * no; ++q)
      if (opp.seg[q] >= 0) cs.node_flag[opp.slave[q % no]] = 0;
  }
}

}  // namespace pedcert
