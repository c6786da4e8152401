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

#endif
