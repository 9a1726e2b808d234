// Rigid bodies: the scheme is documented in rigid.hpp.
#include "pedcert/rigid.hpp"

#include <cmath>
#include <limits>

#include "pedcert/elementary.hpp"
#include "pedcert/state.hpp"

namespace pedcert {

static Vec3 v3(const std::vector<double>& a, int64_t i) { return Vec3(a[3 * i], a[3 * i + 1], a[3 * i + 2]); }
static void put3(std::vector<double>& a, int64_t i, const Vec3& v) {
  for (int k = 0; k < 3; ++k) a[3 * i + k] = v[k];
}
static Quat q4(const std::vector<double>& a, int64_t i) { return Quat(a[4 * i], a[4 * i + 1], a[4 * i + 2], a[4 * i + 3]); }
static void put4(std::vector<double>& a, int64_t i, const Quat& q) {
  a[4 * i] = q.w(), a[4 * i + 1] = q.x(), a[4 * i + 2] = q.y(), a[4 * i + 3] = q.z();
}
static Mat3 m33(const std::vector<double>& a, int64_t i) {
  Mat3 M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = a[9 * i + 3 * r + c];
  return M;
}

void rigid_load(const FieldMap& f, Model& m) {
  RigidModel& r = m.rigid;
  r.n = field_rows(f, "rigid_body_mass");
  if (r.n == 0) {
    for (const auto& kv : f)
      if (kv.first.rfind("rigid_", 0) == 0)
        throw InputError("model field '" + kv.first + "' given without 'rigid_body_mass'");
    return;
  }
  const int64_t nb = r.n;
  r.mass = take_f64(f, "rigid_body_mass", {nb});
  r.cog0 = take_f64(f, "rigid_body_cog", {nb, 3});
  r.inertia0 = take_f64(f, "rigid_body_inertia", {nb, 3, 3});
  r.v0 = take_f64(f, "rigid_body_v0", {nb, 3}, false);
  if (r.v0.empty()) r.v0.assign(3 * nb, 0.0);
  r.w0 = take_f64(f, "rigid_body_w0", {nb, 3}, false);
  if (r.w0.empty()) r.w0.assign(3 * nb, 0.0);
  r.fixed = take_i64(f, "rigid_body_fixed", {nb, 6}, false);
  if (r.fixed.empty()) r.fixed.assign(6 * nb, 0);
  r.output = take_i64(f, "rigid_body_output", {nb}, false);
  if (r.output.empty()) r.output.assign(nb, 0);
  r.node_ptr = take_i64(f, "rigid_node_ptr", {nb + 1});
  const int64_t nnz = r.node_ptr.back();
  r.node = take_i64(f, "rigid_node", {nnz});
  check_index(r.node, m.node.n, "rigid_node");
  if (r.node_ptr.front() != 0) throw InputError("model field 'rigid_node_ptr' must start at 0");
  std::vector<int64_t> owner(m.node.n, -1);
  r.principal.assign(3 * nb, 0.0);
  r.axes0.assign(9 * nb, 0.0);
  r.i_min.assign(nb, 0.0);
  r.node_d.assign(3 * nnz, 0.0);
  for (int64_t b = 0; b < nb; ++b) {
    const std::string who = "rigid body " + std::to_string(b);
    if (!(r.mass[b] > 0.0) || !std::isfinite(r.mass[b]))
      throw InputError("model field 'rigid_body_mass': " + who + " needs a positive mass");
    for (int k = 0; k < 6; ++k)
      if (r.fixed[6 * b + k] != 0 && r.fixed[6 * b + k] != 1)
        throw InputError("model field 'rigid_body_fixed': " + who + " flags must be 0 or 1");
    if (r.node_ptr[b + 1] < r.node_ptr[b])
      throw InputError("model field 'rigid_node_ptr' must not decrease (" + who + ")");
    const Mat3 J = m33(r.inertia0, b);
    if (!((J - J.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * J.cwiseAbs().maxCoeff()))
      throw InputError("model field 'rigid_body_inertia': " + who + " tensor is not symmetric");
    Eigen::SelfAdjointEigenSolver<Mat3> es(0.5 * (J + J.transpose()));
    Vec3 I = es.eigenvalues();
    Mat3 A = es.eigenvectors();
    if (A.determinant() < 0.0) A.col(2) *= -1.0;
    // Triangle inequality of principal moments: any real mass distribution satisfies it.
    if (!(I[0] > 0.0) || I[0] + I[1] < I[2] * (1.0 - 1e-9))
      throw InputError("model field 'rigid_body_inertia': " + who +
                       " is not positive definite or violates I1 + I2 >= I3 (not a physical mass distribution)");
    for (int k = 0; k < 3; ++k) r.principal[3 * b + k] = I[k];
    for (int rr = 0; rr < 3; ++rr)
      for (int c = 0; c < 3; ++c) r.axes0[9 * b + 3 * rr + c] = A(rr, c);
    r.i_min[b] = I[0];
    for (int64_t j = r.node_ptr[b]; j < r.node_ptr[b + 1]; ++j) {
      const int64_t i = r.node[j];
      if (owner[i] >= 0)
        throw InputError("model field 'rigid_node': node " + std::to_string(i) + " belongs to rigid bodies " +
                         std::to_string(owner[i]) + " and " + std::to_string(b));
      owner[i] = b;
      if (m.node.fixed[3 * i] || m.node.fixed[3 * i + 1] || m.node.fixed[3 * i + 2])
        throw InputError("model field 'node_fixed': node " + std::to_string(i) + " of " + who +
                         " has fixed DOFs; constrain the body with 'rigid_body_fixed' instead");
      if (m.node.point_mass[i] != 0.0)
        throw InputError("node " + std::to_string(i) + " of " + who +
                         " has a point mass: include it in the body's mass and inertia instead");
      for (int k = 0; k < 3; ++k) r.node_d[3 * j + k] = m.node.x0[3 * i + k] - r.cog0[3 * b + k];
    }
  }
}

// Velocities of body nodes from the body state: vn = v^n + w^n x r.
static void set_node_vn(const Model& m, State& s, int64_t b, const Mat3& R) {
  const RigidModel& r = m.rigid;
  const Vec3 vn = v3(s.rigid.vn, b), wn = v3(s.rigid.wn, b);
  for (int64_t j = r.node_ptr[b]; j < r.node_ptr[b + 1]; ++j) {
    const int64_t i = r.node[j];
    put3(s.node_vn, i, vn + wn.cross(R * v3(r.node_d, j)));
  }
}

// Refresh the t^n caches of body b (rotation matrix, inverse inertia) from its quaternion.
static void refresh_cache(const Model& m, State& s, int64_t b) {
  const Mat3 Rrel = q4(s.rigid.q, b).toRotationMatrix();
  const Mat3 R = Rrel * m33(m.rigid.axes0, b);
  const Mat3 Ji = R * v3(m.rigid.principal, b).cwiseInverse().asDiagonal() * R.transpose();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      s.rigid.rot[9 * b + 3 * r + c] = Rrel(r, c);
      s.rigid.inv_inertia[9 * b + 3 * r + c] = Ji(r, c);
    }
}

void rigid_init(const Model& m, State& s) {
  const RigidModel& r = m.rigid;
  RigidState& st = s.rigid;
  const int64_t nb = r.n;
  st.body_mass = r.mass;
  st.x = r.cog0;
  st.v = r.v0;
  st.vn = r.v0;
  st.q.assign(4 * nb, 0.0);
  for (int64_t b = 0; b < nb; ++b) st.q[4 * b] = 1.0;
  st.q_next = st.q;
  st.w = r.w0;
  st.wn = r.w0;
  st.L.assign(3 * nb, 0.0);
  st.load_f.assign(3 * nb, 0.0);
  st.load_t.assign(3 * nb, 0.0);
  st.col.assign(nb, -1);
  st.rot.assign(9 * nb, 0.0);
  st.inv_inertia.assign(9 * nb, 0.0);
  for (int64_t b = 0; b < nb; ++b) {
    refresh_cache(m, s, b);
    for (int k = 0; k < 3; ++k) {
      if (r.fixed[6 * b + k]) st.v[3 * b + k] = st.vn[3 * b + k] = 0.0;
      if (r.fixed[6 * b + 3 + k]) st.w[3 * b + k] = st.wn[3 * b + k] = 0.0;
    }
    put3(st.L, b, m33(r.inertia0, b) * v3(st.w, b));
    for (int64_t j = r.node_ptr[b]; j < r.node_ptr[b + 1]; ++j) s.node_body[r.node[j]] = b;
    set_node_vn(m, s, b, Mat3::Identity());
    for (int64_t j = r.node_ptr[b]; j < r.node_ptr[b + 1]; ++j) {
      put3(s.node_v, r.node[j], v3(s.node_vn, r.node[j]));
      put3(s.node_omega, r.node[j], v3(st.w, b));
    }
    if (r.output[b]) {
      const std::string p = "rigid_" + std::to_string(b) + "_";
      st.col[b] = s.rec.add(p + "x");
      for (const char* c : {"y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "qw", "qx", "qy", "qz"}) s.rec.add(p + c);
    }
  }
}

void rigid_forces(const Model&, State&) {}
double rigid_stable_dt(const Model&, const State&) { return std::numeric_limits<double>::infinity(); }

void rigid_record(const Model& m, State& s) {
  for (int64_t b = 0; b < m.rigid.n; ++b) {
    const int64_t c = s.rigid.col[b];
    if (c < 0) continue;
    for (int k = 0; k < 3; ++k) {
      s.rec.row[c + k] = s.rigid.x[3 * b + k];
      s.rec.row[c + 3 + k] = s.rigid.vn[3 * b + k];
      s.rec.row[c + 6 + k] = s.rigid.wn[3 * b + k];
    }
    for (int k = 0; k < 4; ++k) s.rec.row[c + 9 + k] = s.rigid.q[4 * b + k];
  }
}

// Torque-free rotation over h with spatial momentum L held (DLM splitting, see header).
static Quat free_rotation(const Quat& q, const Mat3& A0, const Vec3& I, const Vec3& L, double h) {
  const Mat3 R = q.toRotationMatrix() * A0;  // body (principal) frame -> global
  Vec3 pi = R.transpose() * L;              // body-frame angular momentum
  Quat qr = q;
  static const int order[5] = {0, 1, 2, 1, 0};
  static const double frac[5] = {0.5, 0.5, 1.0, 0.5, 0.5};
  for (int s = 0; s < 5; ++s) {
    const int k = order[s];
    const double ang = frac[s] * h * pi[k] / I[k];
    // pi rotates by -ang about body axis k; the body rotates by +ang about it. One sin/cos
    // pair of the half angle serves both (the quaternion needs the half angle).
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    double ch, sh;
    em::sincos(0.5 * ang, sh, ch);
    const double c = ch * ch - sh * sh, sn = 2.0 * sh * ch;
    const double pi_i = c * pi[i] + sn * pi[j];
    const double pi_j = -sn * pi[i] + c * pi[j];
    pi[i] = pi_i, pi[j] = pi_j;
    const Vec3 ax = A0.col(k);  // body axis k is A0 e_k in the t0 frame
    qr = qr * Quat(ch, sh * ax.x(), sh * ax.y(), sh * ax.z());
  }
  return qr.normalized();
}

void rigid_velocity(const Model& m, State& s) {
  const RigidModel& r = m.rigid;
  RigidState& st = s.rigid;
  if (r.n == 0) return;
  const double dt = s.dt, dt_avg = 0.5 * (s.dt_prev + s.dt);
  const Vec3 g(m.control.gravity[0], m.control.gravity[1], m.control.gravity[2]);
  double kinetic = 0.0;
  for (int64_t b = 0; b < r.n; ++b) {
    const Quat q = q4(st.q, b);
    const Mat3 Rrel = m33(st.rot, b);
    const Mat3 A0 = m33(r.axes0, b);
    const Vec3 I = v3(r.principal, b);
    const Vec3 c = v3(st.x, b);
    // Gather node forces into force and torque about the CoG, in the fixed CSR order.
    Vec3 F = r.mass[b] * g + v3(st.load_f, b);
    Vec3 T = v3(st.load_t, b);
    for (int64_t j = r.node_ptr[b]; j < r.node_ptr[b + 1]; ++j) {
      const int64_t i = r.node[j];
      const Vec3 fi = v3(s.node_f, i);
      F += fi;
      T += (Rrel * v3(r.node_d, j)).cross(fi) + v3(s.node_moment, i);  // moments from shells on the node
    }
    // Translation.
    const Vec3 v_old = v3(st.v, b), w_old = v3(st.w, b);
    Vec3 v_new = v_old + (dt_avg / r.mass[b]) * F;
    for (int k = 0; k < 3; ++k)
      if (r.fixed[6 * b + k]) v_new[k] = 0.0;
    const Vec3 vn = s.step == 0 ? v_old : Vec3(0.5 * (v_old + v_new));
    // Rotation.
    const int nfix = int(r.fixed[6 * b + 3] + r.fixed[6 * b + 4] + r.fixed[6 * b + 5]);
    const Mat3 R = Rrel * A0;
    Vec3 wn, w_new;
    Quat q_next = q;
    if (nfix == 0) {
      const Vec3 L_old = v3(st.L, b);
      const Vec3 L_new = L_old + dt_avg * T;
      const Vec3 Ln = s.step == 0 ? L_old : Vec3(0.5 * (L_old + L_new));
      wn = R * (R.transpose() * Ln).cwiseQuotient(I);
      q_next = free_rotation(q, A0, I, L_new, dt);
      w_new = quat_log(q_next * q.conjugate()) / dt;
      put3(st.L, b, L_new);
      kinetic += 0.5 * Ln.dot(wn);
    } else {
      const Mat3 J = R * I.asDiagonal() * R.transpose();  // inertia at t^n, global axes
      w_new = Vec3::Zero();
      if (nfix < 3) {
        // Explicit Euler equation on the free global axes (P: their unit vectors).
        Eigen::Matrix<double, 3, Eigen::Dynamic> P(3, 3 - nfix);
        for (int k = 0, col = 0; k < 3; ++k)
          if (!r.fixed[6 * b + 3 + k]) P.col(col++) = Mat3::Identity().col(k);
        const Eigen::MatrixXd Jr = P.transpose() * J * P;
        const Eigen::VectorXd rhs = P.transpose() * (T - w_old.cross(J * w_old));
        const Eigen::VectorXd acc = Jr.ldlt().solve(rhs);
        w_new = w_old + dt_avg * (P * acc);
        for (int k = 0; k < 3; ++k)
          if (r.fixed[6 * b + 3 + k]) w_new[k] = 0.0;
        q_next = (quat_exp(dt * w_new) * q).normalized();
      }
      wn = s.step == 0 ? w_old : Vec3(0.5 * (w_old + w_new));
      kinetic += 0.5 * wn.dot(J * wn);
    }
    kinetic += 0.5 * r.mass[b] * vn.squaredNorm();
    put3(st.v, b, v_new);
    put3(st.vn, b, vn);
    put3(st.w, b, w_new);
    put3(st.wn, b, wn);
    put4(st.q_next, b, q_next);
    // Nodes: chord velocity to x^{n+1}, velocity and acceleration at t^n.
    const Mat3 Rnext = q_next.toRotationMatrix();
    const Vec3 a_c = (v_new - v_old) / dt_avg, alpha = (w_new - w_old) / dt_avg;
    for (int64_t j = r.node_ptr[b]; j < r.node_ptr[b + 1]; ++j) {
      const int64_t i = r.node[j];
      const Vec3 d = v3(r.node_d, j);
      const Vec3 ri = Rrel * d;
      put3(s.node_v, i, v_new + (Rnext * d - ri) / dt);
      put3(s.node_omega, i, w_new);  // shells attached to the body rotate with it
      put3(s.node_vn, i, vn + wn.cross(ri));
      put3(s.node_a, i, a_c + alpha.cross(ri) + wn.cross(wn.cross(ri)));
    }
    (void)c;
    put3(st.load_f, b, Vec3::Zero());
    put3(st.load_t, b, Vec3::Zero());
  }
  s.energy.kinetic += kinetic;
}

void rigid_position(const Model& m, State& s) {
  const RigidModel& r = m.rigid;
  RigidState& st = s.rigid;
  double work = 0.0;
  for (int64_t b = 0; b < r.n; ++b) {
    for (int k = 0; k < 3; ++k) {
      const double dx = s.dt * st.v[3 * b + k];
      st.x[3 * b + k] += dx;
      work += r.mass[b] * m.control.gravity[k] * dx;
    }
    for (int k = 0; k < 4; ++k) st.q[4 * b + k] = st.q_next[4 * b + k];
    const Quat q = q4(st.q, b);
    const bool turned = !(q.w() == 1.0 && q.x() == 0.0 && q.y() == 0.0 && q.z() == 0.0);
    refresh_cache(m, s, b);
    const Mat3 Rrel = m33(st.rot, b);
    for (int64_t j = r.node_ptr[b]; j < r.node_ptr[b + 1]; ++j) {
      const int64_t i = r.node[j];
      const Vec3 d = v3(r.node_d, j);
      for (int k = 0; k < 3; ++k) {
        const double shift = st.x[3 * b + k] - r.cog0[3 * b + k];
        const double rot = turned ? (Rrel * d)[k] - d[k] : 0.0;
        s.node_x[3 * i + k] = m.node.x0[3 * i + k] + shift + rot;
      }
    }
  }
  s.energy.external_work += work;
}

Mat3 rigid_rotation(const State& s, int64_t b) { return m33(s.rigid.rot, b); }
Vec3 rigid_cog(const State& s, int64_t b) { return v3(s.rigid.x, b); }
Vec3 rigid_angular_velocity(const State& s, int64_t b) { return v3(s.rigid.w, b); }
Vec3 rigid_point_velocity(const State& s, int64_t b, const Vec3& p) {
  return v3(s.rigid.v, b) + v3(s.rigid.w, b).cross(p - v3(s.rigid.x, b));
}
void rigid_add_force(State& s, int64_t b, const Vec3& p, const Vec3& f) {
  const Vec3 t = (p - v3(s.rigid.x, b)).cross(f);
  for (int k = 0; k < 3; ++k) {
    s.rigid.load_f[3 * b + k] += f[k];
    s.rigid.load_t[3 * b + k] += t[k];
  }
}
void rigid_add_torque(State& s, int64_t b, const Vec3& t) {
  for (int k = 0; k < 3; ++k) s.rigid.load_t[3 * b + k] += t[k];
}
Mat3 rigid_inv_inertia(const Model&, const State& s, int64_t b) { return m33(s.rigid.inv_inertia, b); }
Mat3 rigid_point_mobility(const Model& m, const State& s, int64_t b, const Vec3& p) {
  const Vec3 r = p - v3(s.rigid.x, b);
  Mat3 X;
  X << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return Mat3::Identity() / m.rigid.mass[b] + X.transpose() * rigid_inv_inertia(m, s, b) * X;
}
double rigid_point_mass(const Model& m, const State& s, int64_t b, const Vec3& p) {
  const double r2 = (p - v3(s.rigid.x, b)).squaredNorm();
  return 1.0 / (1.0 / m.rigid.mass[b] + r2 / m.rigid.i_min[b]);
}

}  // namespace pedcert
