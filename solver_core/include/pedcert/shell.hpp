// Belytschko–Tsay 4-node shells (Belytschko, Lin & Tsay 1984): one in-plane point, a
// co-rotational frame per element (e3 normal to the diagonals, e1 along side 1-2), Mindlin
// kinematics with nodal rotations (6 DOF per node), NIP Gauss points through the thickness,
// stiffness-form hourglass control of the in-plane, transverse (w) and bending hourglass modes.
// Triangles: node 4 repeats node 3. This degenerate BT element is a constant-strain membrane
// with constant curvature; its hourglass modes vanish identically (every field on three nodes
// is linear), so no spurious stiffness appears. Chosen over a separate C0 triangle to keep one
// element kernel; a dedicated C0 triangle would bend better and can be added as a formulation.
// Thickness stays constant (no thinning update). Rigid-material parts are skipped.
#pragma once
#include <cstdint>
#include <vector>

#include "pedcert/assemble.hpp"
#include "pedcert/fields.hpp"

namespace pedcert {

struct Model;
struct State;

struct ShellModel {
  int64_t n = 0;
  std::vector<int64_t> elem_node;       // (ne, 4) node rows; triangle: node 4 = node 3
  std::vector<int64_t> elem_part;       // (ne,) part rows
  std::vector<double> elem_thickness;   // (ne,) mm (read by contact for its shell offsets)
};

struct ShellState {
  std::vector<char> skip;          // (ne,) 1 = rigid part
  std::vector<int64_t> ip_ptr;     // (ne+1,) offsets of the through-thickness points
  std::vector<double> sig;         // (nip, 5) GPa, local xx yy xy yz zx
  std::vector<double> hist;        // (nip,) effective plastic strain
  std::vector<double> mass;        // (ne,) kg, physical
  std::vector<double> mass_added;  // (ne,) kg
  std::vector<double> hgq;         // (ne, 5) hourglass generalised forces: x, y, z (kN), rx, ry (kN mm)
  std::vector<double> hg_ratio;    // (ne, 2) last membrane / bending tangent ratio of the hourglass stiffness
  std::vector<double> elem_dt;     // (ne,) ms
  std::vector<double> fbuf;        // (ne, 4, 3) kN, nodal forces
  std::vector<double> mbuf;        // (ne, 4, 3) kN mm, nodal moments
  std::vector<double> dw_int, dw_hg;  // (ne,) J, energy increments of the last step
  std::vector<char> bad;           // (ne,) 1 = non-positive area
  Gather gather;
  double dt_min = 0.0;
  int64_t dt_min_elem = -1;  // element that sets dt_min, for diagnostics
};

void shell_load(const FieldMap& f, Model& m);
void shell_init(const Model& m, State& s);
void shell_forces(const Model& m, State& s);
double shell_stable_dt(const Model& m, const State& s);  // +inf when the stage sets no limit
void shell_record(const Model& m, State& s);

}  // namespace pedcert
