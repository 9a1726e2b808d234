// One explicit central-difference step, as a list of engine stages:
//   forces at t^n  ->  a^n  ->  v^{n+1/2}, v^n  ->  sample (and stop at the end)  ->  x^{n+1}
//   ->  next dt.
#include <algorithm>
#include <cmath>

#include "pedcert/kernel.hpp"

namespace pedcert {

static void compute_forces(const Model& m, State& s) {
  std::fill(s.node_f.begin(), s.node_f.end(), 0.0);
  std::fill(s.node_moment.begin(), s.node_moment.end(), 0.0);  // shell rotational DOFs
  gravity_forces(m, s);
  shell_forces(m, s);
  hexa_forces(m, s);
  discrete_forces(m, s);
  joint_forces(m, s);
  contact_forces(m, s);
  rigidwall_forces(m, s);
}

// Deformable nodes: a = f/m, fixed DOFs held, v^{n+1/2} = v^{n-1/2} + dt_avg a^n. The nodes are updated
// in parallel; each node's kinetic energy (translational, rotational) is kept in node_terms and summed
// serially in node order, the order of the sequential loop, so the total is the same bit for bit.
static void update_node_velocities(const Model& m, State& s) {
  const double dt_avg = 0.5 * (s.dt_prev + s.dt);
  const int64_t n = m.node.n;
#ifdef PEDCERT_OPENMP
#pragma omp parallel for schedule(static) if (n > 4096)
#endif
  for (int64_t i = 0; i < n; ++i) {
    if (s.node_body[i] >= 0) continue;
    const double mass = s.node_mass[i];
    double vn2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const int64_t j = 3 * i + k;
      if (m.node.fixed[j] || !(mass > 0.0)) {
        s.node_a[j] = 0.0;
        s.node_v[j] = 0.0;
        s.node_vn[j] = 0.0;
        continue;
      }
      s.node_a[j] = s.node_f[j] / mass;
      const double v_half_old = s.node_v[j];
      s.node_v[j] = v_half_old + dt_avg * s.node_a[j];
      s.node_vn[j] = s.step == 0 ? v_half_old : 0.5 * (v_half_old + s.node_v[j]);
      vn2 += s.node_vn[j] * s.node_vn[j];
    }
    // Total mass, as the integrator uses it, so the energy balance closes under mass scaling;
    // the added share is reported separately (added_mass channel).
    s.node_terms[3 * i] = 0.5 * mass * vn2;
    s.node_terms[3 * i + 1] = 0.0;
    // Rotational DOFs of shell nodes: omega^{n+1/2} = omega^{n-1/2} + dt_avg M / I (isotropic
    // nodal inertia, so no gyroscopic term). Their kinetic energy counts, so the balance closes.
    const double inertia = s.node_rot_inertia[i];
    if (inertia > 0.0) {
      double wn2 = 0.0;
      for (int k = 0; k < 3; ++k) {
        const int64_t j = 3 * i + k;
        if (m.node.fixed_rot[j]) {
          s.node_omega[j] = 0.0;
          continue;
        }
        const double w_old = s.node_omega[j];
        s.node_omega[j] = w_old + dt_avg * s.node_moment[j] / inertia;
        const double wn = s.step == 0 ? w_old : 0.5 * (w_old + s.node_omega[j]);
        wn2 += wn * wn;
      }
      s.node_terms[3 * i + 1] = 0.5 * inertia * wn2;
    }
  }
  double kinetic = 0.0;
  for (int64_t i = 0; i < n; ++i) {
    if (s.node_body[i] >= 0) continue;
    kinetic += s.node_terms[3 * i];
    if (s.node_rot_inertia[i] > 0.0) kinetic += s.node_terms[3 * i + 1];
  }
  s.energy.kinetic = kinetic;
}

// x^{n+1} = x^n + dt v^{n+1/2}; the weight of deformable nodes does external work (per-node terms summed
// serially in node order, as above).
static void update_node_positions(const Model& m, State& s) {
  const double* g = m.control.gravity;
  const int64_t n = m.node.n;
#ifdef PEDCERT_OPENMP
#pragma omp parallel for schedule(static) if (n > 4096)
#endif
  for (int64_t i = 0; i < n; ++i) {
    if (s.node_body[i] >= 0) continue;
    const double mass = s.node_mass[i];  // the weight acts on the total mass (gravity_forces)
    for (int k = 0; k < 3; ++k) {
      const double dx = s.dt * s.node_v[3 * i + k];
      s.node_x[3 * i + k] += dx;
      s.node_terms[3 * i + k] = mass * g[k] * dx;
    }
  }
  double work = 0.0;
  for (int64_t i = 0; i < n; ++i) {
    if (s.node_body[i] >= 0) continue;
    for (int k = 0; k < 3; ++k) work += s.node_terms[3 * i + k];
  }
  s.energy.external_work += work;
}

static bool end_reached(const Model& m, const State& s) {
  return s.time >= m.control.t_end * (1.0 - 1e-12) || (s.stop_at >= 0.0 && s.time >= s.stop_at);
}

// Sample when due, and always at the final state so the history ends where the run ends.
static void sample_if_due(const Model& m, State& s, bool last) {
  if (!last && s.time + 1e-12 * m.control.dt_out < s.next_sample) return;
  record_core_channels(s, s.rec);
  material_record(m, s);  // per-part internal and hourglass energies
  shell_record(m, s);
  hexa_record(m, s);
  rigid_record(m, s);
  joint_record(m, s);
  discrete_record(m, s);
  contact_record(m, s);
  rigidwall_record(m, s);
  record_sample(m, s);
  s.next_sample += m.control.dt_out;
  while (s.next_sample <= s.time) s.next_sample += m.control.dt_out;
  if (s.stop_channel >= 0 && s.stop_at < 0.0 && s.rec.row[s.stop_channel] > m.control.stop_threshold)
    s.stop_at = s.time + m.control.stop_margin;
}

void step(const Model& m, State& s) {
  compute_forces(m, s);
  update_node_velocities(m, s);
  rigid_velocity(m, s);
  const bool last = end_reached(m, s);
  sample_if_due(m, s, last);
  if (last) {  // the state at t^n is the final one; positions stay at x^n
    s.status = Status::finished;
    return;
  }
  update_node_positions(m, s);
  rigid_position(m, s);
  s.time += s.dt;
  s.step += 1;
  s.dt_prev = s.dt;
  s.dt = std::min(m.control.dt_max, m.control.tssfac * stable_dt(m, s));
}

}  // namespace pedcert
