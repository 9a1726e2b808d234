// Elementary functions of the kernel built from +, -, *, / and sqrt only. Those operations are
// correctly rounded by IEEE 754, so these functions give the same bits on every x86-64 CPU. glibc's
// libm selects FMA or SSE2 code for sin, cos, atan2, exp, log and pow by the CPU at load time, and
// the two differ in the last bit: a short FCR40 history changed by 1.1e-16 when the FMA paths were
// switched off (GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA; issue 20 item 15). Argument reduction by
// Cody and Waite (pi/2 and ln 2 split into parts whose products with the multiple are exact), then
// Taylor series truncated below 1e-19 relative on the reduced range: a few ulp, checked against
// long-double libm in tests/unit/test_elementary.py. Compiled with -ffp-contract=off (CMakeLists).
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

namespace pedcert::em {

constexpr double kPi = 3.141592653589793116;
constexpr double kPiOver2 = 1.570796326794896558;
constexpr double kPiOver4 = 0.785398163397448279;
// pi/2 = kPio2Hi + kPio2Mid + kPio2Lo: the first two with 33 significant bits, so k * part is exact
// for |k| < 2^20 (|x| < 1.6e6 rad; the kernel's angles are a few rad).
constexpr double kPio2Hi = 1.57079632673412561417e+00;
constexpr double kPio2Mid = 6.07710050630396597660e-11;
constexpr double kPio2Lo = 2.02226624879595063154e-21;
constexpr double kTwoOverPi = 6.36619772367581382433e-01;
// ln 2 = kLn2Hi + kLn2Lo, kLn2Hi with 32 significant bits (k * kLn2Hi exact for |k| < 2^21).
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kInvLn2 = 1.44269504088896338700e+00;
constexpr double kSqrtHalf = 0.70710678118654752440;

// sin r and cos r on |r| <= pi/4 (Taylor to r^19 and r^20: truncation below 1e-19).
inline double sin_reduced(double r) {
  const double z = r * r;
  double p = -1.0 / 121645100408832000.0;           // -1/19!
  p = 1.0 / 355687428096000.0 + z * p;              // 1/17!
  p = -1.0 / 1307674368000.0 + z * p;               // -1/15!
  p = 1.0 / 6227020800.0 + z * p;                   // 1/13!
  p = -1.0 / 39916800.0 + z * p;                    // -1/11!
  p = 1.0 / 362880.0 + z * p;                       // 1/9!
  p = -1.0 / 5040.0 + z * p;                        // -1/7!
  p = 1.0 / 120.0 + z * p;                          // 1/5!
  p = -1.0 / 6.0 + z * p;                           // -1/3!
  return r + r * z * p;
}

inline double cos_reduced(double r) {
  const double z = r * r;
  double p = 1.0 / 2432902008176640000.0;  // 1/20!
  p = -1.0 / 6402373705728000.0 + z * p;   // -1/18!
  p = 1.0 / 20922789888000.0 + z * p;      // 1/16!
  p = -1.0 / 87178291200.0 + z * p;        // -1/14!
  p = 1.0 / 479001600.0 + z * p;           // 1/12!
  p = -1.0 / 3628800.0 + z * p;            // -1/10!
  p = 1.0 / 40320.0 + z * p;               // 1/8!
  p = -1.0 / 720.0 + z * p;                // -1/6!
  p = 1.0 / 24.0 + z * p;                  // 1/4!
  // 1 - z/2 + z^2 p: the large terms last, so that the rounding is that of the final sums
  return (1.0 - 0.5 * z) + z * z * p;
}

// x = k pi/2 + r with |r| <= pi/4 (about); quadrant = k mod 4.
inline double reduce_pio2(double x, int64_t& quadrant) {
  const double k = std::nearbyint(x * kTwoOverPi);
  quadrant = static_cast<int64_t>(k) & 3;
  return ((x - k * kPio2Hi) - k * kPio2Mid) - k * kPio2Lo;
}

inline void sincos(double x, double& s, double& c) {
  if (!(std::fabs(x) < 1.6e6)) {  // outside the reduction's range: no kernel angle is that large
    s = c = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  int64_t q;
  const double r = reduce_pio2(x, q);
  const double sr = sin_reduced(r), cr = cos_reduced(r);
  switch (q) {
    case 0: s = sr, c = cr; break;
    case 1: s = cr, c = -sr; break;
    case 2: s = -sr, c = -cr; break;
    default: s = -cr, c = sr; break;
  }
}

inline double sin(double x) {
  double s, c;
  sincos(x, s, c);
  return s;
}

inline double cos(double x) {
  double s, c;
  sincos(x, s, c);
  return c;
}

// atan t for 0 <= t <= 1: atan t = pi/4 + atan((t - 1)/(t + 1)) above tan(pi/8), then one halving
// atan u = 2 atan(u / (1 + sqrt(1 + u^2))) to |v| <= 0.199, Taylor to v^27 (truncation < 1e-20).
inline double atan_unit(double t) {
  double base = 0.0;
  if (t > 0.41421356237309503) {
    t = (t - 1.0) / (t + 1.0);
    base = kPiOver4;
  }
  const double v = t / (1.0 + std::sqrt(1.0 + t * t));
  const double z = v * v;
  double p = -1.0 / 27.0;
  p = 1.0 / 25.0 + z * p;
  p = -1.0 / 23.0 + z * p;
  p = 1.0 / 21.0 + z * p;
  p = -1.0 / 19.0 + z * p;
  p = 1.0 / 17.0 + z * p;
  p = -1.0 / 15.0 + z * p;
  p = 1.0 / 13.0 + z * p;
  p = -1.0 / 11.0 + z * p;
  p = 1.0 / 9.0 + z * p;
  p = -1.0 / 7.0 + z * p;
  p = 1.0 / 5.0 + z * p;
  p = -1.0 / 3.0 + z * p;
  // p now holds -1/3 + z/5 - ... : atan v = v + v z p
  return base + 2.0 * (v + v * z * p);
}

inline double atan2(double y, double x) {
  if (std::isnan(x) || std::isnan(y)) return std::numeric_limits<double>::quiet_NaN();
  const double ax = std::fabs(x), ay = std::fabs(y);
  double a;
  if (ay == 0.0)
    a = 0.0;
  else if (ax == 0.0)
    a = kPiOver2;
  else if (std::isinf(ax) || std::isinf(ay))
    a = std::isinf(ax) ? (std::isinf(ay) ? kPiOver4 : 0.0) : kPiOver2;
  else if (ay <= ax)
    a = atan_unit(ay / ax);
  else
    a = kPiOver2 - atan_unit(ax / ay);
  if (std::signbit(x)) a = kPi - a;
  return std::signbit(y) ? -a : a;
}

// exp x = 2^k exp r, r = x - k ln 2, |r| <= 0.347: Taylor to r^14 (truncation 2e-19); 2^k exact.
inline double exp(double x) {
  if (std::isnan(x)) return x;
  if (x > 709.782712893384) return std::numeric_limits<double>::infinity();
  if (x < -745.2) return 0.0;
  const double k = std::nearbyint(x * kInvLn2);
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  double p = 1.0 / 87178291200.0;  // 1/14!
  p = 1.0 / 6227020800.0 + r * p;      // 1/13!
  p = 1.0 / 479001600.0 + r * p;       // 1/12!
  p = 1.0 / 39916800.0 + r * p;        // 1/11!
  p = 1.0 / 3628800.0 + r * p;         // 1/10!
  p = 1.0 / 362880.0 + r * p;          // 1/9!
  p = 1.0 / 40320.0 + r * p;           // 1/8!
  p = 1.0 / 5040.0 + r * p;            // 1/7!
  p = 1.0 / 720.0 + r * p;             // 1/6!
  p = 1.0 / 120.0 + r * p;             // 1/5!
  p = 1.0 / 24.0 + r * p;              // 1/4!
  p = 1.0 / 6.0 + r * p;               // 1/3!
  p = 1.0 / 2.0 + r * p;               // 1/2!
  p = 1.0 / 1.0 + r * p;               // 1/1!
  return std::ldexp(1.0 + r * p, static_cast<int>(k));
}

// log x = e ln 2 + log m, m in [sqrt(1/2), sqrt(2)); log m = 2 atanh f, f = (m - 1)/(m + 1), |f| <= 0.172,
// series to f^23 (truncation 5e-20).
inline double log(double x) {
  if (std::isnan(x) || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  int e;
  double m = std::frexp(x, &e);
  if (m < kSqrtHalf) {
    m *= 2.0;
    e -= 1;
  }
  const double f = (m - 1.0) / (m + 1.0);
  const double z = f * f;
  double p = 1.0 / 23.0;
  p = 1.0 / 21.0 + z * p;
  p = 1.0 / 19.0 + z * p;
  p = 1.0 / 17.0 + z * p;
  p = 1.0 / 15.0 + z * p;
  p = 1.0 / 13.0 + z * p;
  p = 1.0 / 11.0 + z * p;
  p = 1.0 / 9.0 + z * p;
  p = 1.0 / 7.0 + z * p;
  p = 1.0 / 5.0 + z * p;
  p = 1.0 / 3.0 + z * p;
  const double s = 2.0 * f + 2.0 * f * z * p;
  return e * kLn2Hi + (e * kLn2Lo + s);
}

// x^y for x >= 0 (the kernel's use: hysteresis factors r^SHAPE, 0 <= r <= 1): exp(y log x).
inline double pow(double x, double y) {
  if (x == 1.0 || y == 0.0) return 1.0;
  if (x == 0.0) return y > 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  if (!(x > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return exp(y * log(x));
}

}  // namespace pedcert::em
