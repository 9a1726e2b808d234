// Material table, part sections and the constitutive updates of the element stages:
// linear elastic, isotropic elastic-plastic with piecewise-linear hardening (like
// *MAT_PIECEWISE_LINEAR_PLASTICITY), low-density crushable foam (foam.hpp), the Fu Chang foam with
// loading curves by strain rate (fu_chang.hpp), null, rigid.
// Parts carry one material and the section data the element stages need.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "pedcert/fields.hpp"

namespace pedcert {

struct Model;
struct State;

// material_type codes. Rigid parts are skipped by the element stages (the rigid stage owns
// their mass); null parts carry mass but no stiffness.
enum MaterialType : int64_t {
  kMatNull = 0,
  kMatElastic = 1,
  kMatPlastic = 2,
  kMatFoam = 3,
  kMatRigid = 4,
  kMatFuChang = 5
};

// Columns of material_param (nm, kMatParams). Unused columns are ignored.
enum MaterialParam : int {
  kRho = 0,  // kg/mm^3, density (all but rigid)
  kE = 1,    // GPa, Young's modulus (elastic, plastic)
  kNu = 2,   // Poisson's ratio (elastic, plastic), 0 <= nu < 0.5
  // Foam (*MAT_LOW_DENSITY_FOAM, foam.hpp); its loading curve is the material's curve (see curve_x/y).
  kHU = 3,     // foam: hysteretic unloading factor HU, [0, 1] (1: no dissipation)
  kShape = 4,  // foam: unloading shape factor SHAPE, >= 0
  kTC = 5,     // GPa, foam and Fu Chang: tension cut-off stress TC, > 0 (LS-DYNA default 1e20)
  // Fu Chang foam (*MAT_FU_CHANG_FOAM, fu_chang.hpp); kE is its tension modulus, kTC its cut-off.
  kFcUnload = 3,  // Fu Chang: points of the unloading curve at the start of the material's curve (0: none)
  kFcLogLog = 4,  // Fu Chang: 1 = log-log interpolation between the table's rates, 0 = linear
  kFcRflag = 6,   // Fu Chang: strain rate measure RFLAG (0 first principal, 1 each principal, 2 volumetric)
  kFcSflag = 7,   // Fu Chang: SFLAG (0 true strain rate, 1 engineering strain rate)
  kFcSraf = 8,    // Fu Chang: SRAF (0 running average over about 12 steps, 1 mean of the last 12 values)
  kFcKcon = 9,    // GPa, Fu Chang: KCON, the modulus of the stable step and the hourglass (0: from the curves)
  kMatParams = 10
};

struct MaterialModel {
  int64_t n = 0;
  std::vector<int64_t> type;       // (nm,) MaterialType
  std::vector<double> param;       // (nm, kMatParams), see MaterialParam
  std::vector<int64_t> curve_ptr;  // (nm+1,) CSR offsets into curve_x/y
  // Plastic: curve_x effective plastic strain from 0, increasing; curve_y GPa, yield stress there.
  // Foam: curve_x nominal compressive strain of the loading curve's knots, from 0, increasing;
  // curve_y GPa, the slope of the nominal stress from knot j to knot j + 1 (the last one continues
  // beyond the last knot). Slopes, not stresses: the knot stresses are summed from them the one way
  // (foam.cpp), so a curve read from a deck gives the stresses the three-slope law gave (issue 21).
  // Fu Chang: the unloading curve's p(kFcUnload) points, then the loading table's curves row by row
  // (table_npt points each); curve_x nominal compressive strain from 0, curve_y GPa, nominal stress.
  std::vector<double> curve_x;     // (nc,)
  std::vector<double> curve_y;     // (nc,)
  // Loading tables (Fu Chang): rows table_ptr[m] .. table_ptr[m + 1] of material m, strain rate
  // ascending (1/ms) and the number of points of each row's curve. Other materials have no rows.
  std::vector<int64_t> table_ptr;   // (nm+1,)
  std::vector<double> table_rate;   // (nt,)
  std::vector<int64_t> table_npt;   // (nt,)
  // Parts.
  int64_t npart = 0;
  std::vector<int64_t> part_material;  // (np,) material row
  std::vector<double> part_hg_coef;    // (np,) hourglass coefficient (0.1 default, like QH)
  std::vector<int64_t> part_shell_nip; // (np,) through-thickness Gauss points of shells, 1..5 (2 default)
  std::vector<int64_t> part_hexa_form; // (np,) 1 = one-point + FB hourglass, 2 = selective-reduced 2x2x2
  std::vector<int64_t> part_erode;     // (np,) 1 = delete a solid of this part whose volume or Jacobian
                                       // turns non-positive (LS-DYNA *CONTROL_SOLID PSFAIL), 0 = abort

  int64_t mat_of_part(int64_t p) const { return part_material[p]; }
  int64_t type_of_part(int64_t p) const { return type[part_material[p]]; }
  double p(int64_t mat, int k) const { return param[mat * kMatParams + k]; }
};

// Per-part energies (LS-DYNA matsum-like), accumulated serially by the element stages.
struct MaterialState {
  std::vector<double> part_internal;   // (np,) J
  std::vector<double> part_hourglass;  // (np,) J
  std::vector<int64_t> col_internal, col_hourglass;  // (np,) recorder columns, -1 if not recorded
};

// Adds element energies to the per-part sums in element order, keeping the running sum of the current
// part in a register (the same additions in the same order as `part_internal[p] += dw`, without the
// store-to-load chain through memory on every element). The sums are written back on a part change
// and by finish().
struct PartEnergySum {
  MaterialState& ms;
  int64_t part = -1;
  double internal = 0.0, hourglass = 0.0;
  void add(int64_t p, double dw_int, double dw_hg) {
    if (p != part) {
      finish();
      part = p;
      internal = ms.part_internal[p];
      hourglass = ms.part_hourglass[p];
    }
    internal += dw_int;
    hourglass += dw_hg;
  }
  void finish() {
    if (part < 0) return;
    ms.part_internal[part] = internal;
    ms.part_hourglass[part] = hourglass;
    part = -1;
  }
};

void material_load(const FieldMap& f, Model& m);
void material_init(const Model& m, State& s);
void material_record(const Model& m, State& s);

// Yield stress at effective plastic strain ep (GPa) and the hardening slope there.
double yield_stress(const MaterialModel& mm, int64_t mat, double ep, double* slope);

// Solid hypoelastic update in the co-rotated (Jaumann) frame. sig (6): xx yy zz xy yz zx (GPa);
// de (6): strain increment, tensor shear components; ep: effective plastic strain (updated).
void solid_update(const MaterialModel& mm, int64_t mat, const double de[6], double sig[6], double& ep);

// Shell plane-stress update in the element frame. sig (5): xx yy xy yz zx (GPa); de (5): increments
// xx yy xy (tensor) and yz zx (engineering shear). Transverse shear stays elastic with kappa = 5/6.
void shell_update(const MaterialModel& mm, int64_t mat, const double de[5], double sig[5], double& ep);

// The current uniaxial tangent of a shell point relative to E (1 elastic; E_t / E = H / (E + H) on the
// yield surface, H the yield curve's slope at ep): what the hourglass control of a plastic shell follows.
double shell_point_tangent_ratio(const MaterialModel& mm, int64_t mat, const double sig[5], double ep);

// Modulus for the CFL wave speed (GPa): solids 3K, shells E / (1 - nu); foam: its first slope; Fu Chang:
// KCON, or the larger of E and its lowest-rate loading curve's first slope (material.cpp).
double wave_modulus_solid(const MaterialModel& mm, int64_t mat);
double wave_modulus_shell(const MaterialModel& mm, int64_t mat);
// Moduli that scale the hourglass stiffness: lambda + 2 mu (solids), E / (1 - nu^2) (shells).
double constrained_modulus(const MaterialModel& mm, int64_t mat);
double plane_stress_modulus(const MaterialModel& mm, int64_t mat);

}  // namespace pedcert
