// Everything that changes during a run. Owned by the caller, advanced by step().
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "pedcert/model.hpp"

namespace pedcert {

enum class Status : int { ok = 0, finished = 1, unstable = 2, error = 3 };

struct Energy {
  double kinetic = 0, internal = 0, hourglass = 0, contact = 0, external_work = 0, damping = 0;
  double total() const { return kinetic + internal + hourglass + contact + damping; }
};

struct State {
  double time = 0.0;     // ms, t^n
  double dt = 0.0;       // ms, step from t^n to t^{n+1}
  double dt_prev = 0.0;  // ms, step from t^{n-1} to t^n (0 before the first step)
  double dt_first = 0.0; // ms, first step, for the collapse check
  int64_t step = 0;

  std::vector<double> node_x;      // (n, 3) mm, x^n
  std::vector<double> node_v;      // (n, 3) mm/ms, v^{n-1/2} before the update, v^{n+1/2} after
  std::vector<double> node_vn;     // (n, 3) mm/ms, v^n (mean of the half steps), for output and energy
  std::vector<double> node_f;      // (n, 3) kN, total force at t^n
  std::vector<double> node_a;      // (n, 3) mm/ms^2
  std::vector<double> node_mass;   // (n,) kg, lumped mass used by the integrator (incl. added)
  std::vector<double> node_mass_added;  // (n,) kg, mass added by mass scaling
  std::vector<int64_t> node_body;  // (n,) rigid body that owns the node, -1 if deformable
  // Rotational DOFs (6-DOF shell nodes; zero inertia elsewhere, those nodes do not rotate).
  std::vector<double> node_omega;        // (n, 3) rad/ms, angular velocity at the half step
  std::vector<double> node_moment;       // (n, 3) kN mm, total moment at t^n
  std::vector<double> node_rot_inertia;  // (n,) kg mm^2, isotropic nodal rotary inertia
  // (n, 3) scratch of the node updates: per-node terms of the kinetic energy and the weight's work,
  // computed in parallel and summed serially in node order (bit-identical for any thread count).
  std::vector<double> node_terms;

  Energy energy;
  MaterialState material;  // per-part energies
  ShellState shell;
  HexaState hexa;
  RigidState rigid;
  JointState joint;
  DiscreteState discrete;
  ContactState contact;
  RigidwallState rigidwall;

  Recorder rec;
  double next_sample = 0.0;  // ms
  int64_t stop_channel = -1;  // recorder column of control.stop_channel_name
  double stop_at = -1.0;     // ms, set when the termination channel fired
  Status status = Status::ok;
  std::string message;
};

// Allocate and initialise the state at t = 0 (masses, initial velocities, stage states).
State make_state(const Model& m);

// Fill the core columns (energies, time step, added mass) of the current sample row.
void record_core_channels(const State& s, Recorder& r);

}  // namespace pedcert
