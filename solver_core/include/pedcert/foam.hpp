// Low-density foam, *MAT_LOW_DENSITY_FOAM (MAT_057) as the kernel honours it (DESIGN.md §6, issue 21).
//
// Loading: in uniaxial compression the nominal stress is a piecewise-linear, non-decreasing function
// of the nominal strain e = 1 - lambda, any number of segments (MaterialModel::curve_x/y: the knots and
// the slope after each knot; the last slope continues). Each principal stretch carries its own
// uniaxial law (no Poisson coupling: LS-DYNA's "no coupling in transverse directions"), no rate
// dependence; tension is linear with the first slope up to the tension cut-off TC, where it stays.
// Table B-6's three slopes T1 to E1, T2 to E2, T3 beyond are the three-segment case.
//
// Unloading (hysteresis on a scalar, so the law stays objective): W = sum over compressed principal
// directions of the loading-curve energy density; Wmax its largest value so far. Below Wmax the stress
// is the loading stress times
//     f = HU + (1 - HU) (W / Wmax)^SHAPE,
// i.e. 1 - (1 - HU)(1 - (W / Wmax)^SHAPE), the damage form of LS-DYNA's hysteretic unloading factor HU
// and unloading shape factor SHAPE (HU = 1: none; as OpenRadioss's LAW90, to which its LS-DYNA reader
// maps this card, evaluates it with its exponent ALPHA = 1). A full unload from Wmax returns
// int_0^Wmax f dW = Wmax (HU + (1 - HU) / (SHAPE + 1)), so it dissipates the fraction
//     (1 - HU) SHAPE / (SHAPE + 1)
// of the loading energy. Reloading retraces the unloading curve up to Wmax, then follows the loading
// curve. The thesis-B-6 reading "a full unload dissipates AB" (pedcert before issue 21) is the case
// HU = 0, SHAPE = AB / (1 - AB): f = (W / Wmax)^SHAPE, evaluated bit for bit as before.
#pragma once
#include <cstdint>

#include "pedcert/material.hpp"

namespace pedcert {

// Loading curve at compressive nominal strain ec >= 0: nominal stress (GPa, compression
// positive); *slope the tangent, *energy the energy density int_0^ec sigma de (GPa).
double foam_curve(const MaterialModel& mm, int64_t mat, double ec, double* slope, double* energy);

// Cauchy stress (6: xx yy zz xy yz zx, GPa) from the deformation gradient F (3x3, row-major,
// F_ij = dx_i / dX_j). wmax: history (updated). Returns the current tangent modulus for the
// stable step (GPa, at least the first slope).
// `loading_slope` (optional): the loading curve's largest slope at the current principal strains (the first
// slope at least), the material's stiffness without the steep hysteresis of the unloading law.
double foam_stress(const MaterialModel& mm, int64_t mat, const double F[9], double sig[6], double& wmax,
                   double* loading_slope = nullptr);

}  // namespace pedcert
