// Low-density crushable foam for the generic-vehicle foam of thesis table B-6 (DESIGN.md §6).
//
// Reading of table B-6 (Fig. B-2, which defines it, is missing from the thesis text; this is
// an interpretation): in uniaxial compression the nominal stress is piecewise linear in the
// nominal strain e = 1 - lambda, slope T1 up to E1, T2 up to E2, T3 beyond. Each principal
// stretch carries its own uniaxial law (no Poisson coupling: negligible lateral expansion),
// no rate dependence; tension is linear elastic with slope T1.
//
// Unloading (hysteresis on a scalar, so the law stays objective): W = sum over compressed
// principal directions of the loading-curve energy density; Wmax its largest value so far.
// Below Wmax the stress is the loading stress times (W / Wmax)^p with p = AB / (1 - AB). A full
// unload from Wmax then returns Wmax * int_0^1 r^p dr = Wmax / (p + 1) = (1 - AB) Wmax, i.e. it
// dissipates exactly the fraction AB of the loading energy; reloading retraces the unloading
// curve up to Wmax and then follows the loading curve (like *MAT_LOW_DENSITY_FOAM's HU/SHAPE).
#pragma once
#include <cstdint>

#include "pedcert/material.hpp"

namespace pedcert {

// Loading curve at compressive nominal strain ec >= 0: nominal stress (GPa, compression
// positive); *slope the tangent, *energy the energy density int_0^ec sigma de (GPa).
double foam_curve(const MaterialModel& mm, int64_t mat, double ec, double* slope, double* energy);

// Cauchy stress (6: xx yy zz xy yz zx, GPa) from the deformation gradient F (3x3, row-major,
// F_ij = dx_i / dX_j). wmax: history (updated). Returns the current tangent modulus for the
// stable step (GPa, at least T1).
// `loading_slope` (optional): the loading curve's largest slope at the current principal strains (T1 at
// least), the material's stiffness without the steep hysteresis of the unloading law.
double foam_stress(const MaterialModel& mm, int64_t mat, const double F[9], double sig[6], double& wmax,
                   double* loading_slope = nullptr);

}  // namespace pedcert
