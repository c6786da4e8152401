/*
 * detmath.h — sin, cos and x^(-1/5) from + − × ÷ and sqrt only.
 *
 * glibc (native) and musl (Emscripten) round their libm results differently in
 * the last bit. The plant must give bit-identical results natively and in wasm,
 * so it uses these instead: IEEE 754 makes every operation here exactly
 * reproducible on both targets.
 *
 * Road angles are limited to |θ| ≤ 0.6 rad (a 68 % grade), where the Taylor
 * series below are accurate to better than 1e-16 absolute.
 */
#ifndef EBIKE_DETMATH_H
#define EBIKE_DETMATH_H

static inline double det_sin(double x) {
  const double x2 = x * x;
  /* Horner form of x − x³/3! + … − x¹⁹/19!; the first omitted term is < 3e-23 at 0.6. */
  double s = -1.0 / 121645100408832000.0;
  s = s * x2 + 1.0 / 355687428096000.0;
  s = s * x2 - 1.0 / 1307674368000.0;
  s = s * x2 + 1.0 / 6227020800.0;
  s = s * x2 - 1.0 / 39916800.0;
  s = s * x2 + 1.0 / 362880.0;
  s = s * x2 - 1.0 / 5040.0;
  s = s * x2 + 1.0 / 120.0;
  s = s * x2 - 1.0 / 6.0;
  return x + x * x2 * s;
}

static inline double det_cos(double x) {
  const double x2 = x * x;
  double c = 1.0 / 6402373705728000.0;
  c = c * x2 - 1.0 / 20922789888000.0;
  c = c * x2 + 1.0 / 87178291200.0;
  c = c * x2 - 1.0 / 479001600.0;
  c = c * x2 + 1.0 / 3628800.0;
  c = c * x2 - 1.0 / 40320.0;
  c = c * x2 + 1.0 / 720.0;
  c = c * x2 - 1.0 / 24.0;
  c = c * x2 + 0.5;
  return 1.0 - x2 * c;
}

/* y = x^(-1/5) for x > 0: Newton on z⁵ = x for z = x^(1/5) in [1, 2), after exact
 * scalings by 32. Used only by the step-size controller. */
static inline double det_pow_m1_5(double x) {
  double scale = 1.0;
  if (!(x >= 1e-300)) x = 1e-300; /* also catches NaN */
  if (!(x <= 1e300)) x = 1e300;   /* and infinity, which would never scale down */
  while (x >= 32.0) { x /= 32.0; scale *= 0.5; }
  while (x < 1.0) { x *= 32.0; scale *= 2.0; }
  double z = 1.0 + (x - 1.0) / 31.0; /* the chord: below the concave root, so Newton converges */
  for (int k = 0; k < 8; ++k) {
    const double z2 = z * z;
    z = (4.0 * z + x / (z2 * z2)) / 5.0;
  }
  return scale / z;
}


/* ---- exp and log, for the road model (air density with altitude, Peukert's law) ----
 * Range reduction by powers of two reads and writes the exponent bits (exact, and no libm
 * call); the rest is + − × ÷. Accurate to a few ulp (tests/native/test_road.c compares them
 * with libm). */
#include <math.h>
#include <stdint.h>
#include <string.h>

/* 2^k for −1022 ≤ k ≤ 1023, exactly. */
static inline double det_pow2i(int k) {
  const uint64_t bits = (uint64_t)(k + 1023) << 52;
  double d;
  memcpy(&d, &bits, sizeof d);
  return d;
}

/* e^x. Below −708 the result is a subnormal or 0 and above 709 it overflows: both clamp. */
static inline double det_exp(double x) {
  if (!(x > -708.0)) return x != x ? x : 0.0; /* NaN passes through */
  if (x > 709.0) x = 709.0;
  /* x = k·ln2 + r with |r| ≤ ln2/2; ln2 split so that k·LN2_HI is exact for |k| < 2^11. */
  static const double LN2_HI = 6.93147180369123816490e-01, LN2_LO = 1.90821492927058770002e-10;
  const double kf = floor(x * 1.44269504088896338700 + 0.5);
  const double r = (x - kf * LN2_HI) - kf * LN2_LO;
  /* Taylor to r^14/14!: the first omitted term is < 4e-18 at |r| = 0.347. */
  double s = 1.0 / 87178291200.0;
  s = s * r + 1.0 / 6227020800.0;
  s = s * r + 1.0 / 479001600.0;
  s = s * r + 1.0 / 39916800.0;
  s = s * r + 1.0 / 3628800.0;
  s = s * r + 1.0 / 362880.0;
  s = s * r + 1.0 / 40320.0;
  s = s * r + 1.0 / 5040.0;
  s = s * r + 1.0 / 720.0;
  s = s * r + 1.0 / 120.0;
  s = s * r + 1.0 / 24.0;
  s = s * r + 1.0 / 6.0;
  s = s * r + 0.5;
  s = s * r + 1.0;
  s = s * r + 1.0;
  /* 2^k in two factors: k reaches −1022 − 1 near the bottom of the range. */
  const int k = (int)kf;
  return k >= -1021 ? s * det_pow2i(k) : s * det_pow2i(k + 60) * det_pow2i(-60);
}

/* ln x for x > 0 (x ≤ 0 gives −708, so exp(log) stays finite; NaN passes through). */
static inline double det_log(double x) {
  if (x != x) return x;
  if (!(x > 0.0)) return -708.0;
  if (x > 1.79e308) x = 1.79e308;
  static const double LN2_HI = 6.93147180369123816490e-01, LN2_LO = 1.90821492927058770002e-10;
  double scale = 0.0;
  if (x < 2.2250738585072014e-308) { /* subnormal: make it normal first */
    x *= 18014398509481984.0; /* 2^54 */
    scale = -54.0;
  }
  uint64_t bits;
  memcpy(&bits, &x, sizeof bits);
  int e = (int)((bits >> 52) & 0x7ff) - 1022; /* x = m·2^e, m in [0.5, 1) */
  bits = (bits & 0x800fffffffffffffULL) | 0x3fe0000000000000ULL;
  double m;
  memcpy(&m, &bits, sizeof m);
  e += (int)scale;
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    e -= 1;
  }
  /* ln m = 2·atanh(s), s = (m − 1)/(m + 1), |s| ≤ 0.1716: the series to s^23 is exact to 1e-18. */
  const double s = (m - 1.0) / (m + 1.0), s2 = s * s;
  double q = 1.0 / 23.0;
  q = q * s2 + 1.0 / 21.0;
  q = q * s2 + 1.0 / 19.0;
  q = q * s2 + 1.0 / 17.0;
  q = q * s2 + 1.0 / 15.0;
  q = q * s2 + 1.0 / 13.0;
  q = q * s2 + 1.0 / 11.0;
  q = q * s2 + 1.0 / 9.0;
  q = q * s2 + 1.0 / 7.0;
  q = q * s2 + 1.0 / 5.0;
  q = q * s2 + 1.0 / 3.0;
  const double ln_m = 2.0 * s + 2.0 * s * s2 * q;
  const double ef = (double)e;
  return ef * LN2_HI + (ln_m + ef * LN2_LO);
}

/* cos of any angle (rad): reduced to [−π, π], then three double-angle steps from x/8
 * (|x/8| ≤ 0.393, inside det_cos's range). Not for hot loops: tables are built with it. */
static inline double det_cos_any(double x) {
  static const double TWO_PI_ = 6.283185307179586;
  if (!(x == x) || x > 1e9 || x < -1e9) return 1.0;
  x -= TWO_PI_ * floor(x / TWO_PI_ + 0.5);
  double c = det_cos(x / 8.0);
  for (int k = 0; k < 3; ++k) c = 2.0 * c * c - 1.0;
  return c;
}

#endif
