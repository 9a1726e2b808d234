// Material table, part sections, elastic and elastic-plastic updates (the foams are in foam.cpp and
// fu_chang.cpp).
#include "pedcert/material.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "pedcert/state.hpp"

namespace pedcert {

static std::string mat_name(int64_t i) { return "material " + std::to_string(i); }

static void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw InputError("model field '" + field + "': " + what);
}

// One curve of the Fu Chang foam: points (strain, nominal stress) from (0, 0), strains increasing strictly
// and below 1 where a segment starts, stresses not falling, the first segment rising.
static void check_fc_curve(const MaterialModel& mm, int64_t a, int64_t n, const std::string& what) {
  require(n >= 2, "material_curve_x", what + " needs at least 2 points");
  require(mm.curve_x[a] == 0.0 && mm.curve_y[a] == 0.0, "material_curve_x", what + " must start at (0, 0)");
  require(mm.curve_y[a + 1] > 0.0, "material_curve_y", what + ": the first segment must rise");
  for (int64_t j = a + 1; j < a + n; ++j) {
    require(mm.curve_x[j] > mm.curve_x[j - 1], "material_curve_x", what + ": strains must increase strictly");
    require(mm.curve_y[j] >= mm.curve_y[j - 1], "material_curve_y", what + ": the stress must not fall");
  }
  require(mm.curve_x[a + n - 2] < 1.0, "material_curve_x", what + ": every segment must start below strain 1");
}

static void check_fu_chang(const MaterialModel& mm, int64_t i, const std::string& who) {
  const std::string w = who + " (Fu Chang)";
  require(mm.p(i, kE) > 0.0, "material_param", w + " needs a positive tension modulus E (column 1)");
  require(mm.p(i, kTC) > 0.0, "material_param", w + " needs a positive tension cut-off TC (column 5)");
  require(mm.p(i, kFcKcon) >= 0.0, "material_param", w + " needs KCON >= 0 (column 9)");
  const double nu = mm.p(i, kFcUnload);
  require(nu == 0.0 || (nu >= 2.0 && nu == std::floor(nu)), "material_param",
          w + ": column 3 (unloading-curve points) must be 0 or an integer >= 2");
  for (const auto& [k, name, top] : {std::tuple<int, const char*, double>{kFcLogLog, "interpolation (column 4)", 1.0},
                                     {kFcRflag, "RFLAG (column 6)", 2.0},
                                     {kFcSflag, "SFLAG (column 7)", 1.0},
                                     {kFcSraf, "SRAF (column 8)", 1.0}}) {
    const double v = mm.p(i, k);
    require(v >= 0.0 && v <= top && v == std::floor(v), "material_param",
            w + ": " + name + " must be an integer 0.." + std::to_string(static_cast<int>(top)));
  }
  const int64_t r0 = mm.table_ptr[i], nr = mm.table_ptr[i + 1] - r0;
  require(nr >= 1, "material_table_ptr", w + " has no loading curve");
  int64_t at = mm.curve_ptr[i];
  if (nu > 0.0) check_fc_curve(mm, at, static_cast<int64_t>(nu), w + ": the unloading curve");
  at += static_cast<int64_t>(nu);
  for (int64_t k = 0; k < nr; ++k) {
    const double r = mm.table_rate[r0 + k];
    require(r >= 0.0, "material_table_rate", w + ": strain rates must be >= 0");
    if (k > 0) require(r > mm.table_rate[r0 + k - 1], "material_table_rate", w + ": strain rates must increase");
    if (mm.p(i, kFcLogLog) == 1.0 && nr > 1)
      require(r > 0.0, "material_table_rate", w + ": log-log interpolation needs strain rates > 0");
    check_fc_curve(mm, at, mm.table_npt[r0 + k], w + ": loading curve " + std::to_string(k + 1));
    at += mm.table_npt[r0 + k];
  }
  require(at == mm.curve_ptr[i + 1], "material_table_npt",
          w + ": the unloading and table points must fill the material's curve exactly");
}

static void check_material(const MaterialModel& mm, int64_t i) {
  const int64_t t = mm.type[i];
  const std::string who = mat_name(i);
  require(t >= kMatNull && t <= kMatFuChang, "material_type",
          who + " has type " + std::to_string(t) +
              "; expected 0 null, 1 elastic, 2 plastic, 3 foam, 4 rigid, 5 Fu Chang foam");
  if (t == kMatRigid) return;
  require(mm.p(i, kRho) > 0.0, "material_param", who + " needs a positive density (column 0, kg/mm^3)");
  if (t == kMatElastic || t == kMatPlastic) {
    require(mm.p(i, kE) > 0.0, "material_param", who + " needs a positive Young's modulus (column 1, GPa)");
    require(mm.p(i, kNu) >= 0.0 && mm.p(i, kNu) < 0.5, "material_param",
            who + " needs 0 <= Poisson's ratio < 0.5 (column 2)");
  }
  if (t == kMatPlastic) {
    const int64_t a = mm.curve_ptr[i], b = mm.curve_ptr[i + 1];
    require(b > a, "material_curve_ptr", who + " (plastic) has no yield curve");
    require(mm.curve_x[a] == 0.0, "material_curve_x", who + ": the yield curve must start at plastic strain 0");
    for (int64_t j = a; j < b; ++j) {
      require(mm.curve_y[j] > 0.0, "material_curve_y", who + ": yield stresses must be positive");
      if (j > a)
        require(mm.curve_x[j] > mm.curve_x[j - 1], "material_curve_x",
                who + ": plastic strains must increase strictly");
    }
  }
  if (t == kMatFoam) {
    const int64_t a = mm.curve_ptr[i], b = mm.curve_ptr[i + 1];
    require(b > a, "material_curve_ptr", who + " (foam) has no loading curve");
    require(mm.curve_x[a] == 0.0, "material_curve_x", who + " (foam): the loading curve must start at strain 0");
    require(mm.curve_y[a] > 0.0, "material_curve_y", who + " (foam): the first slope must be positive");
    for (int64_t j = a; j < b; ++j) {
      require(mm.curve_y[j] >= 0.0, "material_curve_y",
              who + " (foam): the loading curve must not fall (slopes >= 0)");
      require(mm.curve_x[j] < 1.0, "material_curve_x", who + " (foam): knot strains must be below 1");
      if (j > a)
        require(mm.curve_x[j] >= mm.curve_x[j - 1] && mm.curve_x[j] > 0.0, "material_curve_x",
                who + " (foam): knot strains must increase from 0");
    }
    const double HU = mm.p(i, kHU), shape = mm.p(i, kShape), TC = mm.p(i, kTC);
    require(HU >= 0.0 && HU <= 1.0, "material_param", who + " (foam) needs 0 <= HU <= 1 (column 3)");
    require(shape >= 0.0, "material_param", who + " (foam) needs SHAPE >= 0 (column 4)");
    require(TC > 0.0, "material_param", who + " (foam) needs a positive tension cut-off TC (column 5)");
  }
  if (t == kMatFuChang) check_fu_chang(mm, i, who);
}

void material_load(const FieldMap& f, Model& m) {
  MaterialModel& mm = m.material;
  mm.n = field_rows(f, "material_type");
  mm.type = take_i64(f, "material_type", {-1}, false);
  if (mm.n > 0) {
    mm.param = take_f64(f, "material_param", {mm.n, kMatParams});
    mm.curve_ptr = take_i64(f, "material_curve_ptr", {mm.n + 1}, false);
    if (mm.curve_ptr.empty()) mm.curve_ptr.assign(mm.n + 1, 0);
    require(mm.curve_ptr.front() == 0, "material_curve_ptr", "must start at 0");
    for (int64_t i = 0; i < mm.n; ++i)
      require(mm.curve_ptr[i + 1] >= mm.curve_ptr[i], "material_curve_ptr", "must not decrease");
    const int64_t nc = mm.curve_ptr.back();
    mm.curve_x = take_f64(f, "material_curve_x", {nc}, nc > 0);
    mm.curve_y = take_f64(f, "material_curve_y", {nc}, nc > 0);
    mm.table_ptr = take_i64(f, "material_table_ptr", {mm.n + 1}, false);
    if (mm.table_ptr.empty()) mm.table_ptr.assign(mm.n + 1, 0);
    require(mm.table_ptr.front() == 0, "material_table_ptr", "must start at 0");
    for (int64_t i = 0; i < mm.n; ++i) {
      require(mm.table_ptr[i + 1] >= mm.table_ptr[i], "material_table_ptr", "must not decrease");
      require(mm.type[i] == kMatFuChang || mm.table_ptr[i + 1] == mm.table_ptr[i], "material_table_ptr",
              mat_name(i) + " is not a Fu Chang foam and takes no table rows");
    }
    const int64_t nt = mm.table_ptr.back();
    mm.table_rate = take_f64(f, "material_table_rate", {nt}, nt > 0);
    mm.table_npt = take_i64(f, "material_table_npt", {nt}, nt > 0);
    for (int64_t k = 0; k < nt; ++k)
      require(mm.table_npt[k] >= 2, "material_table_npt", "each table row needs a curve of at least 2 points");
    for (int64_t i = 0; i < mm.n; ++i) check_material(mm, i);
  } else {
    for (const char* name : {"material_param", "material_curve_ptr", "material_curve_x", "material_curve_y",
                             "material_table_ptr", "material_table_rate", "material_table_npt"})
      require(!has_field(f, name), name, "given without 'material_type'");
  }
  mm.npart = field_rows(f, "part_material");
  mm.part_material = take_i64(f, "part_material", {-1}, false);
  check_index(mm.part_material, mm.n, "part_material");
  const int64_t np = mm.npart;
  mm.part_hg_coef = take_f64(f, "part_hourglass_coef", {np}, false);
  if (mm.part_hg_coef.empty()) mm.part_hg_coef.assign(np, 0.1);
  mm.part_shell_nip = take_i64(f, "part_shell_nip", {np}, false);
  if (mm.part_shell_nip.empty()) mm.part_shell_nip.assign(np, 2);
  mm.part_hexa_form = take_i64(f, "part_hexa_form", {np}, false);
  if (mm.part_hexa_form.empty()) mm.part_hexa_form.assign(np, 1);
  mm.part_erode = take_i64(f, "part_erode", {np}, false);
  if (mm.part_erode.empty()) mm.part_erode.assign(np, 0);
  for (int64_t p = 0; p < np; ++p) {
    const std::string who = "part " + std::to_string(p);
    require(mm.part_hg_coef[p] >= 0.0 && mm.part_hg_coef[p] <= 1.0, "part_hourglass_coef",
            who + " needs a coefficient in [0, 1]");
    require(mm.part_shell_nip[p] >= 1 && mm.part_shell_nip[p] <= 5, "part_shell_nip", who + " needs 1..5 points");
    require(mm.part_hexa_form[p] == 1 || mm.part_hexa_form[p] == 2, "part_hexa_form",
            who + " needs 1 (one-point) or 2 (selective-reduced)");
    require(mm.part_erode[p] == 0 || mm.part_erode[p] == 1, "part_erode", who + " needs 0 or 1");
  }
}

void material_init(const Model& m, State& s) {
  const MaterialModel& mm = m.material;
  MaterialState& ms = s.material;
  ms.part_internal.assign(mm.npart, 0.0);
  ms.part_hourglass.assign(mm.npart, 0.0);
  ms.col_internal.assign(mm.npart, -1);
  ms.col_hourglass.assign(mm.npart, -1);
  for (int64_t p = 0; p < mm.npart; ++p) {
    if (mm.type_of_part(p) == kMatRigid) continue;
    ms.col_internal[p] = s.rec.add("part_" + std::to_string(p) + "_internal");
    ms.col_hourglass[p] = s.rec.add("part_" + std::to_string(p) + "_hourglass");
  }
}

void material_record(const Model& m, State& s) {
  const MaterialState& ms = s.material;
  for (int64_t p = 0; p < m.material.npart; ++p) {
    if (ms.col_internal[p] >= 0) s.rec.row[ms.col_internal[p]] = ms.part_internal[p];
    if (ms.col_hourglass[p] >= 0) s.rec.row[ms.col_hourglass[p]] = ms.part_hourglass[p];
  }
}

double yield_stress(const MaterialModel& mm, int64_t mat, double ep, double* slope) {
  const int64_t a = mm.curve_ptr[mat], b = mm.curve_ptr[mat + 1];
  const double* x = mm.curve_x.data();
  const double* y = mm.curve_y.data();
  if (b - a == 1) {  // perfectly plastic
    if (slope) *slope = 0.0;
    return y[a];
  }
  // Segment containing ep; beyond the last point the last slope continues.
  int64_t j = a;
  while (j + 2 < b && ep > x[j + 1]) ++j;
  const double h = (y[j + 1] - y[j]) / (x[j + 1] - x[j]);
  if (slope) *slope = h;
  return y[j] + h * (ep - x[j]);
}

static void lame(const MaterialModel& mm, int64_t mat, double& lam, double& mu) {
  const double E = mm.p(mat, kE), nu = mm.p(mat, kNu);
  mu = E / (2.0 * (1.0 + nu));
  lam = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
}

// Radial return for J2 plasticity with piecewise-linear hardening. sig holds the elastic trial.
static void radial_return(const MaterialModel& mm, int64_t mat, double mu, double sig[6], double& ep) {
  const double p = (sig[0] + sig[1] + sig[2]) / 3.0;
  double s[6] = {sig[0] - p, sig[1] - p, sig[2] - p, sig[3], sig[4], sig[5]};
  const double q = std::sqrt(1.5 * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2] +
                                    2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])));
  double h = 0.0;
  const double sy = yield_stress(mm, mat, ep, &h);
  if (q <= sy) return;
  // Solve q - 3 mu dg = sigma_y(ep + dg); Newton over the piecewise-linear curve ends in a few
  // iterations because the residual is piecewise linear and monotone in dg.
  double dg = (q - sy) / (3.0 * mu + std::max(h, 0.0));
  for (int it = 0; it < 50; ++it) {
    const double r = q - 3.0 * mu * dg - yield_stress(mm, mat, ep + dg, &h);
    const double drdg = -3.0 * mu - h;
    const double step = -r / drdg;
    dg = std::max(0.0, dg + step);
    if (std::abs(step) <= 1e-14 * (1.0 + dg)) break;
  }
  ep += dg;
  const double scale = 1.0 - 3.0 * mu * dg / q;
  for (int k = 0; k < 6; ++k) s[k] *= scale;
  for (int k = 0; k < 3; ++k) sig[k] = s[k] + p;
  for (int k = 3; k < 6; ++k) sig[k] = s[k];
}

void solid_update(const MaterialModel& mm, int64_t mat, const double de[6], double sig[6], double& ep) {
  const int64_t t = mm.type[mat];
  if (t == kMatNull) return;
  double lam, mu;
  lame(mm, mat, lam, mu);
  const double tr = de[0] + de[1] + de[2];
  for (int k = 0; k < 3; ++k) sig[k] += lam * tr + 2.0 * mu * de[k];
  for (int k = 3; k < 6; ++k) sig[k] += 2.0 * mu * de[k];
  if (t == kMatPlastic) radial_return(mm, mat, mu, sig, ep);
}

double shell_point_tangent_ratio(const MaterialModel& mm, int64_t mat, const double sig[5], double ep) {
  if (mm.type[mat] != kMatPlastic || !(ep > 0.0)) return 1.0;
  double hslope = 0.0;
  const double sy = yield_stress(mm, mat, ep, &hslope);
  const double q2 = sig[0] * sig[0] + sig[1] * sig[1] - sig[0] * sig[1] + 3.0 * sig[2] * sig[2];
  // On the yield surface (the radial return leaves q = sy to its plane-stress iteration's tolerance):
  // the elastic-plastic tangent; inside it (unloading) the point is elastic.
  if (q2 < 0.998 * sy * sy) return 1.0;
  const double E = mm.p(mat, kE);
  return std::max(hslope, 0.0) / (E + std::max(hslope, 0.0));
}

void shell_update(const MaterialModel& mm, int64_t mat, const double de[5], double sig[5], double& ep) {
  const int64_t t = mm.type[mat];
  if (t == kMatNull) return;
  double lam, mu;
  lame(mm, mat, lam, mu);
  const double E = mm.p(mat, kE), nu = mm.p(mat, kNu);
  const double kappa = 5.0 / 6.0;  // transverse shear correction (Reissner-Mindlin)
  sig[3] += kappa * mu * de[3];
  sig[4] += kappa * mu * de[4];
  const double c = E / (1.0 - nu * nu);
  double trial[3] = {sig[0] + c * (de[0] + nu * de[1]), sig[1] + c * (de[1] + nu * de[0]), sig[2] + 2.0 * mu * de[2]};
  if (t == kMatPlastic) {
    const double q2 = trial[0] * trial[0] + trial[1] * trial[1] - trial[0] * trial[1] + 3.0 * trial[2] * trial[2];
    const double sy = yield_stress(mm, mat, ep, nullptr);
    if (q2 > sy * sy) {
      // Plane stress by iteration on the thickness strain: the 3D radial return from the
      // current state with increment (dxx, dyy, dzz, dxy) must leave sigma_zz = 0. sigma_zz is
      // monotone in dzz, so a secant iteration from the elastic and the isochoric guesses converges.
      auto szz = [&](double dzz, double out[6], double& ep_out) {
        out[0] = sig[0]; out[1] = sig[1]; out[2] = 0.0; out[3] = sig[2]; out[4] = 0.0; out[5] = 0.0;
        const double d[6] = {de[0], de[1], dzz, de[2], 0.0, 0.0};
        const double tr = d[0] + d[1] + d[2];
        for (int k = 0; k < 3; ++k) out[k] += lam * tr + 2.0 * mu * d[k];
        out[3] += 2.0 * mu * d[3];
        ep_out = ep;
        radial_return(mm, mat, mu, out, ep_out);
        return out[2];
      };
      double s3[6], ep_a, ep_b;
      double za = -nu / (1.0 - nu) * (de[0] + de[1]), zb = -(de[0] + de[1]);
      if (za == zb) zb = za + 1e-12;
      double fa = szz(za, s3, ep_a), fb = szz(zb, s3, ep_b);
      for (int it = 0; it < 40 && std::abs(fb) > 1e-12 * sy; ++it) {
        if (fb == fa) break;
        const double zc = zb - fb * (zb - za) / (fb - fa);
        za = zb;
        fa = fb;
        zb = zc;
        fb = szz(zb, s3, ep_b);
      }
      sig[0] = s3[0];
      sig[1] = s3[1];
      sig[2] = s3[3];
      ep = ep_b;
      return;
    }
  }
  sig[0] = trial[0];
  sig[1] = trial[1];
  sig[2] = trial[2];
}

// CFL moduli. With lumped mass and one-point (mean-strain) integration the highest mode is the
// uniform-dilatation checkerboard, omega = 2 sqrt(3K / rho) / L, so solids use 3K = E / (1 - 2 nu)
// rather than lambda + 2 mu (equal for nu = 0); shells likewise use the biaxial membrane modulus
// E / (1 - nu) rather than E / (1 - nu^2). Both keep tssfac = 0.9 stable for nu > 0.
// The foam's first slope (its tension and initial compression modulus).
static double foam_first_slope(const MaterialModel& mm, int64_t mat) { return mm.curve_y[mm.curve_ptr[mat]]; }
// The Fu Chang foam's: KCON when given, else the larger of E and the lowest-rate loading curve's first slope.
static double fu_chang_modulus(const MaterialModel& mm, int64_t mat) {
  if (mm.p(mat, kFcKcon) > 0.0) return std::max(mm.p(mat, kFcKcon), mm.p(mat, kE));
  const int64_t a = mm.curve_ptr[mat] + static_cast<int64_t>(mm.p(mat, kFcUnload));
  const double k = (mm.curve_y[a + 1] - mm.curve_y[a]) / (mm.curve_x[a + 1] - mm.curve_x[a]);
  return std::max(mm.p(mat, kE), k);
}

double wave_modulus_solid(const MaterialModel& mm, int64_t mat) {
  if (mm.type[mat] == kMatFoam) return foam_first_slope(mm, mat);
  if (mm.type[mat] == kMatFuChang) return fu_chang_modulus(mm, mat);
  if (mm.type[mat] == kMatNull) return 0.0;
  return mm.p(mat, kE) / (1.0 - 2.0 * mm.p(mat, kNu));
}

double wave_modulus_shell(const MaterialModel& mm, int64_t mat) {
  if (mm.type[mat] == kMatFoam) return foam_first_slope(mm, mat);
  if (mm.type[mat] == kMatFuChang) return fu_chang_modulus(mm, mat);
  if (mm.type[mat] == kMatNull) return 0.0;
  return mm.p(mat, kE) / (1.0 - mm.p(mat, kNu));
}

double constrained_modulus(const MaterialModel& mm, int64_t mat) {
  if (mm.type[mat] == kMatFoam) return foam_first_slope(mm, mat);
  if (mm.type[mat] == kMatFuChang) return fu_chang_modulus(mm, mat);
  if (mm.type[mat] == kMatNull) return 0.0;
  double lam, mu;
  lame(mm, mat, lam, mu);
  return lam + 2.0 * mu;
}

double plane_stress_modulus(const MaterialModel& mm, int64_t mat) {
  if (mm.type[mat] == kMatNull || mm.type[mat] == kMatFoam || mm.type[mat] == kMatFuChang) return 0.0;
  const double E = mm.p(mat, kE), nu = mm.p(mat, kNu);
  return E / (1.0 - nu * nu);
}

}  // namespace pedcert
