#include "pedcert/nodes.hpp"

#include <cmath>

#include "pedcert/state.hpp"

namespace pedcert {

void nodes_load(const FieldMap& f, Model& m) {
  NodeModel& nd = m.node;
  nd.n = field_rows(f, "node_x0");
  nd.x0 = take_f64(f, "node_x0", {-1, 3});
  nd.v0 = take_f64(f, "node_v0", {nd.n, 3}, false);
  if (nd.v0.empty()) nd.v0.assign(nd.n * 3, 0.0);
  nd.point_mass = take_f64(f, "node_point_mass", {nd.n}, false);
  if (nd.point_mass.empty()) nd.point_mass.assign(nd.n, 0.0);
  nd.fixed = take_i64(f, "node_fixed", {nd.n, 3}, false);
  if (nd.fixed.empty()) nd.fixed.assign(nd.n * 3, 0);
  nd.fixed_rot = take_i64(f, "node_fixed_rot", {nd.n, 3}, false);
  if (nd.fixed_rot.empty()) nd.fixed_rot.assign(nd.n * 3, 0);
  for (int64_t i = 0; i < nd.n * 3; ++i)
    if (!std::isfinite(nd.x0[i]) || !std::isfinite(nd.v0[i]))
      throw InputError("model field 'node_x0'/'node_v0': node " + std::to_string(i / 3) + " has a non-finite value");
  for (int64_t i = 0; i < nd.n; ++i)
    if (!(nd.point_mass[i] >= 0.0))
      throw InputError("model field 'node_point_mass': node " + std::to_string(i) + " has a negative mass");
}

void nodes_init(const Model& m, State& s) {
  const int64_t n = m.node.n;
  s.node_x = m.node.x0;
  s.node_v = m.node.v0;
  s.node_vn = m.node.v0;
  s.node_f.assign(n * 3, 0.0);
  s.node_a.assign(n * 3, 0.0);
  s.node_terms.assign(n * 3, 0.0);
  s.node_mass = m.node.point_mass;
  s.node_mass_added.assign(n, 0.0);
  s.node_body.assign(n, -1);
  s.node_omega.assign(n * 3, 0.0);
  s.node_moment.assign(n * 3, 0.0);
  s.node_rot_inertia.assign(n, 0.0);  // the shell stage adds its nodes' rotary inertia
}

void gravity_forces(const Model& m, State& s) {
  const double* g = m.control.gravity;
  if (g[0] == 0.0 && g[1] == 0.0 && g[2] == 0.0) return;
  // Total mass, added mass included: inertia and weight must agree, or a mass-scaled part
  // falls at g m / (m + dm) (LS-DYNA's body loads act on the scaled mass too).
  for (int64_t i = 0; i < m.node.n; ++i) {
    if (s.node_body[i] >= 0) continue;  // rigid bodies apply their own weight at the CoG
    const double mi = s.node_mass[i];
    for (int k = 0; k < 3; ++k) s.node_f[3 * i + k] += mi * g[k];
  }
}

}  // namespace pedcert
