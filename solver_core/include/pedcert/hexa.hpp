// 8-node hexahedra (LS-DYNA node order: 1-4 bottom, 5-8 top).
//  form 1: one-point integration with the exact mean gradient (Flanagan & Belytschko 1981,
//          B_a = (1/V) dV/dx_a) and FB stiffness-form hourglass control;
//  form 2: selective-reduced 2x2x2 (deviatoric at the Gauss points, volumetric from the
//          element mean: B-bar) for the hypoelastic materials; the foam, which has no Poisson
//          coupling and so nothing to lock, is integrated fully at the 2x2x2 points. No hourglass.
// Elastic and plastic stresses are updated hypoelastically with the Jaumann rate; the foam is
// total-Lagrangian (stress from F, foam.hpp), and so is the Fu Chang foam (fu_chang.hpp). Rigid-material parts are skipped; null parts carry mass.
#pragma once
#include <cstdint>
#include <vector>

#include "pedcert/assemble.hpp"
#include "pedcert/fields.hpp"

namespace pedcert {

struct Model;
struct State;

struct HexaModel {
  int64_t n = 0;
  std::vector<int64_t> elem_node;  // (ne, 8) node rows
  std::vector<int64_t> elem_part;  // (ne,) part rows
};

struct HexaState {
  std::vector<char> skip;          // (ne,) 1 = rigid part, not processed here
  std::vector<int64_t> ip_ptr;     // (ne+1,) offsets of the element's integration points
  std::vector<double> sig;         // (nip, 6) GPa, Cauchy stress per integration point
  std::vector<double> hist;        // (nip,) effective plastic strain, or the foam's Wmax (GPa)
  std::vector<double> grad0;       // (nip, 8, 3) 1/mm, reference shape-function gradients (the foams only)
  int64_t fc_stride = 0;           // history doubles per integration point of the Fu Chang foam (0: none)
  std::vector<double> fc_hist;     // (nip, fc_stride) Fu Chang history (fu_chang.hpp)
  std::vector<double> vol0;        // (ne,) mm^3
  std::vector<double> mass;        // (ne,) kg, physical
  std::vector<double> mass_added;  // (ne,) kg, added by mass scaling
  std::vector<double> hgq;         // (ne, 4, 3) kN, hourglass generalised forces (stiffness form)
  std::vector<double> hgk;         // (ne,) kN/mm, hourglass stiffness of the last step
  std::vector<double> modulus;     // (ne,) GPa, current wave modulus (foam: its tangent)
  std::vector<double> elem_dt;     // (ne,) ms, stable step at the last force evaluation
  std::vector<double> fbuf;        // (ne, 8, 3) kN, internal + hourglass nodal forces
  std::vector<double> dw_int, dw_hg;  // (ne,) J, energy increments of the last step
  std::vector<char> bad;           // (ne,) 1 = non-positive volume / Jacobian this step
  int64_t n_eroded = 0;            // elements deleted so far (part_erode; skip = 1 from then on)
  double mass_eroded = 0.0;        // kg, their physical mass (kept at the nodes: momentum conserved)
  int64_t col_eroded = -1;         // recorder columns: hexa_eroded, hexa_eroded_mass (-1: none)
  std::vector<double> part_mass_eroded;  // (np,) kg, deleted mass by part
  std::vector<int64_t> col_part_eroded;  // (np,) recorder column part_<p>_eroded_mass (-1: not erodible)
  Gather gather;
  double dt_min = 0.0;             // ms, smallest element step (with added mass)
  int64_t dt_min_elem = -1;        // element that sets dt_min, for diagnostics
};

void hexa_load(const FieldMap& f, Model& m);
void hexa_init(const Model& m, State& s);
void hexa_forces(const Model& m, State& s);
double hexa_stable_dt(const Model& m, const State& s);  // +inf when the stage sets no limit
void hexa_record(const Model& m, State& s);

}  // namespace pedcert
