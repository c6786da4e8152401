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

/* 2^k for −1022 ≤ k ≤ 1023, exactly. */
static inline double det_pow2i(int k) {
  /* A union, not memcpy: build-wasm.sh's -fno-builtin-memcpy makes every memcpy a call. */
  const union { uint64_t u; double d; } b = {.u = (uint64_t)(k + 1023) << 52};
  return b.d;
}

/* Tables for det_exp and det_log, made with mpmath at 200 bits (each entry the double nearest):
 * 2^(j/64) as hi + lo; for c_j = 1 + (j + ½)/64, invc_j = 1/c_j rounded and −ln(invc_j) as hi + lo. */
static const double DET_EXP2_HI[64] = {
    0x1.0000000000000p+0, 0x1.02c9a3e778061p+0, 0x1.059b0d3158574p+0, 0x1.0874518759bc8p+0,
    0x1.0b5586cf9890fp+0, 0x1.0e3ec32d3d1a2p+0, 0x1.11301d0125b51p+0, 0x1.1429aaea92de0p+0,
    0x1.172b83c7d517bp+0, 0x1.1a35beb6fcb75p+0, 0x1.1d4873168b9aap+0, 0x1.2063b88628cd6p+0,
    0x1.2387a6e756238p+0, 0x1.26b4565e27cddp+0, 0x1.29e9df51fdee1p+0, 0x1.2d285a6e4030bp+0,
    0x1.306fe0a31b715p+0, 0x1.33c08b26416ffp+0, 0x1.371a7373aa9cbp+0, 0x1.3a7db34e59ff7p+0,
    0x1.3dea64c123422p+0, 0x1.4160a21f72e2ap+0, 0x1.44e086061892dp+0, 0x1.486a2b5c13cd0p+0,
    0x1.4bfdad5362a27p+0, 0x1.4f9b2769d2ca7p+0, 0x1.5342b569d4f82p+0, 0x1.56f4736b527dap+0,
    0x1.5ab07dd485429p+0, 0x1.5e76f15ad2148p+0, 0x1.6247eb03a5585p+0, 0x1.6623882552225p+0,
    0x1.6a09e667f3bcdp+0, 0x1.6dfb23c651a2fp+0, 0x1.71f75e8ec5f74p+0, 0x1.75feb564267c9p+0,
    0x1.7a11473eb0187p+0, 0x1.7e2f336cf4e62p+0, 0x1.82589994cce13p+0, 0x1.868d99b4492edp+0,
    0x1.8ace5422aa0dbp+0, 0x1.8f1ae99157736p+0, 0x1.93737b0cdc5e5p+0, 0x1.97d829fde4e50p+0,
    0x1.9c49182a3f090p+0, 0x1.a0c667b5de565p+0, 0x1.a5503b23e255dp+0, 0x1.a9e6b5579fdbfp+0,
    0x1.ae89f995ad3adp+0, 0x1.b33a2b84f15fbp+0, 0x1.b7f76f2fb5e47p+0, 0x1.bcc1e904bc1d2p+0,
    0x1.c199bdd85529cp+0, 0x1.c67f12e57d14bp+0, 0x1.cb720dcef9069p+0, 0x1.d072d4a07897cp+0,
    0x1.d5818dcfba487p+0, 0x1.da9e603db3285p+0, 0x1.dfc97337b9b5fp+0, 0x1.e502ee78b3ff6p+0,
    0x1.ea4afa2a490dap+0, 0x1.efa1bee615a27p+0, 0x1.f50765b6e4540p+0, 0x1.fa7c1819e90d8p+0,
};
static const double DET_EXP2_LO[64] = {
    0x0.0p+0, -0x1.19083535b085dp-56, 0x1.d73e2a475b465p-55, 0x1.186be4bb284ffp-57,
    0x1.8a62e4adc610bp-54, 0x1.03a1727c57b53p-59, -0x1.6c51039449b3ap-54, -0x1.32fbf9af1369ep-54,
    -0x1.19041b9d78a76p-55, 0x1.e5b4c7b4968e4p-55, 0x1.e016e00a2643cp-54, 0x1.dc775814a8495p-55,
    0x1.9b07eb6c70573p-54, 0x1.2bd339940e9d9p-55, 0x1.612e8afad1255p-55, 0x1.0024754db41d5p-54,
    0x1.6f46ad23182e4p-55, 0x1.32721843659a6p-54, -0x1.63aeabf42eae2p-54, -0x1.5e436d661f5e3p-56,
    0x1.ada0911f09ebcp-55, -0x1.ef3691c309278p-58, 0x1.89b7a04ef80d0p-59, 0x1.3c1a3b69062f0p-56,
    0x1.d4397afec42e2p-56, -0x1.4b309d25957e3p-54, -0x1.07abe1db13cadp-55, 0x1.9bb2c011d93adp-54,
    0x1.6324c054647adp-54, 0x1.ba6f93080e65ep-54, -0x1.383c17e40b497p-54, -0x1.bb60987591c34p-54,
    -0x1.bdd3413b26456p-54, -0x1.bbe3a683c88abp-57, -0x1.16e4786887a99p-55, -0x1.0245957316dd3p-54,
    -0x1.41577ee04992fp-55, 0x1.05d02ba15797ep-56, -0x1.d4c1dd41532d8p-54, -0x1.fc6f89bd4f6bap-54,
    0x1.6e9f156864b27p-54, 0x1.5cc13a2e3976cp-55, -0x1.75fc781b57ebcp-57, -0x1.d185b7c1b85d1p-54,
    0x1.c7c46b071f2bep-56, -0x1.359495d1cd533p-54, -0x1.d2f6edb8d41e1p-54, 0x1.0fac90ef7fd31p-54,
    0x1.7a1cd345dcc81p-54, -0x1.2805e3084d708p-57, -0x1.5584f7e54ac3bp-56, 0x1.23dd07a2d9e84p-55,
    0x1.11065895048ddp-55, 0x1.2884dff483cadp-54, 0x1.503cbd1e949dbp-56, -0x1.cbc3743797a9cp-54,
    0x1.2ed02d75b3707p-55, 0x1.c2300696db532p-54, -0x1.1a5cd4f184b5cp-54, 0x1.39e8980a9cc8fp-55,
    -0x1.e9c23179c2893p-54, 0x1.dc7f486a4b6b0p-54, 0x1.9d3e12dd8a18bp-54, 0x1.74853f3a5931ep-55,
};
static const double DET_LOG_INVC[64] = {
    0x1.fc07f01fc07f0p-1, 0x1.f44659e4a4271p-1, 0x1.ecc07b301ecc0p-1, 0x1.e573ac901e574p-1,
    0x1.de5d6e3f8868ap-1, 0x1.d77b654b82c34p-1, 0x1.d0cb58f6ec074p-1, 0x1.ca4b3055ee191p-1,
    0x1.c3f8f01c3f8f0p-1, 0x1.bdd2b899406f7p-1, 0x1.b7d6c3dda338bp-1, 0x1.b2036406c80d9p-1,
    0x1.ac5701ac5701bp-1, 0x1.a6d01a6d01a6dp-1, 0x1.a16d3f97a4b02p-1, 0x1.9c2d14ee4a102p-1,
    0x1.970e4f80cb872p-1, 0x1.920fb49d0e229p-1, 0x1.8d3018d3018d3p-1, 0x1.886e5f0abb04ap-1,
    0x1.83c977ab2beddp-1, 0x1.7f405fd017f40p-1, 0x1.7ad2208e0ecc3p-1, 0x1.767dce434a9b1p-1,
    0x1.724287f46debcp-1, 0x1.6e1f76b4337c7p-1, 0x1.6a13cd1537290p-1, 0x1.661ec6a5122f9p-1,
    0x1.623fa77016240p-1, 0x1.5e75bb8d015e7p-1, 0x1.5ac056b015ac0p-1, 0x1.571ed3c506b3ap-1,
    0x1.5390948f40febp-1, 0x1.5015015015015p-1, 0x1.4cab88725af6ep-1, 0x1.49539e3b2d067p-1,
    0x1.460cbc7f5cf9ap-1, 0x1.42d6625d51f87p-1, 0x1.3fb013fb013fbp-1, 0x1.3c995a47babe7p-1,
    0x1.3991c2c187f63p-1, 0x1.3698df3de0748p-1, 0x1.33ae45b57bcb2p-1, 0x1.30d190130d190p-1,
    0x1.2e025c04b8097p-1, 0x1.2b404ad012b40p-1, 0x1.288b01288b013p-1, 0x1.25e22708092f1p-1,
    0x1.23456789abcdfp-1, 0x1.20b470c67c0d9p-1, 0x1.1e2ef3b3fb874p-1, 0x1.1bb4a4046ed29p-1,
    0x1.19453808ca29cp-1, 0x1.16e0689427379p-1, 0x1.1485f0e0acd3bp-1, 0x1.12358e75d3033p-1,
    0x1.0fef010fef011p-1, 0x1.0db20a88f4696p-1, 0x1.0b7e6ec259dc8p-1, 0x1.0953f39010954p-1,
    0x1.073260a47f7c6p-1, 0x1.05197f7d73404p-1, 0x1.03091b51f5e1ap-1, 0x1.0101010101010p-1,
};
static const double DET_LOG_LOGC[64] = {
    0x1.fe02a6b106799p-8, 0x1.7b91b07d5b126p-6, 0x1.39e87b9febd68p-5, 0x1.b42dd711971b9p-5,
    0x1.16536eea37ae3p-4, 0x1.51b073f06183cp-4, 0x1.8c345d6319b23p-4, 0x1.c5e548f5bc743p-4,
    0x1.fec9131dbeabcp-4, 0x1.1b72ad52f67a2p-3, 0x1.371fc201e8f75p-3, 0x1.526e5e3a1b438p-3,
    0x1.6d60fe719d21bp-3, 0x1.87fa06520c911p-3, 0x1.a23bc1fe2b561p-3, 0x1.bc286742d8cd4p-3,
    0x1.d5c216b4fbb94p-3, 0x1.ef0adcbdc5935p-3, 0x1.0402594b4d041p-2, 0x1.1058bf9ae4ad4p-2,
    0x1.1c898c16999fbp-2, 0x1.2895a13de86a4p-2, 0x1.347dd9a987d56p-2, 0x1.404308686a7e4p-2,
    0x1.4be5f957778a1p-2, 0x1.5767717455a6cp-2, 0x1.62c82f2b9c796p-2, 0x1.6e08eaa2ba1e4p-2,
    0x1.792a55fdd47a1p-2, 0x1.842d1da1e8b18p-2, 0x1.8f11e873662c8p-2, 0x1.99d958117e08ap-2,
    0x1.a484090e5bb09p-2, 0x1.af1293247786bp-2, 0x1.b9858969310fdp-2, 0x1.c3dd7a7cdad4dp-2,
    0x1.ce1af0b85f3ecp-2, 0x1.d83e7258a2f3ep-2, 0x1.e24881a7c6c26p-2, 0x1.ec399d2468cc1p-2,
    0x1.f6123fa7028adp-2, 0x1.ffd2e0857f497p-2, 0x1.04bdf9da926d2p-1, 0x1.0986f4f573521p-1,
    0x1.0e44985d1cc8cp-1, 0x1.12f719593efbdp-1, 0x1.179eabbd899a0p-1, 0x1.1c3b81f713c25p-1,
    0x1.20cdcd192ab6ep-1, 0x1.2555bce98f7cap-1, 0x1.29d37fec2b08bp-1, 0x1.2e47436e40268p-1,
    0x1.32b1339121d71p-1, 0x1.37117b54747b6p-1, 0x1.3b68449fffc23p-1, 0x1.3fb5b84d16f43p-1,
    0x1.43f9fe2f9ce67p-1, 0x1.48353d1ea88dfp-1, 0x1.4c679afccee39p-1, 0x1.50913cc01686bp-1,
    0x1.54b2467999498p-1, 0x1.58cadb5cd7989p-1, 0x1.5cdb1dc6c1765p-1, 0x1.60e32f44788d9p-1,
};
static const double DET_LOG_LOGC_LO[64] = {
    -0x1.e44b7e3711e7fp-67, -0x1.6d80ab38e9430p-62, -0x1.5bfa937f551b7p-59, 0x1.0a34531f67db5p-59,
    0x1.2189705cf74cap-58, -0x1.5b61c65e5741ap-58, -0x1.294d2f5668495p-58, 0x1.2eb0bf7c0b0d9p-59,
    -0x1.5746b9981b36cp-58, -0x1.fbe7ee5c69946p-57, 0x1.e6cb62af18a02p-62, -0x1.546ff8a470d3ap-57,
    0x1.d551d97132e87p-57, -0x1.9f7fdbfa08d9ap-57, 0x1.24dc46c1ea664p-57, 0x1.cfce744870f57p-58,
    -0x1.a37794d03657dp-58, 0x1.e8637950dc20dp-57, -0x1.08ec217a5022dp-57, 0x1.3f415699663ecp-63,
    0x1.9f1a39d500e3cp-56, 0x1.7ad24c13f040fp-56, -0x1.16ea62c048cfbp-56, -0x1.f79f6c1059cdbp-57,
    -0x1.4b366b609027ap-58, -0x1.fb2a49af933e8p-57, -0x1.090a0dd59fe35p-58, -0x1.bfb1b39ca3a0fp-56,
    0x1.f057691fe9ed7p-56, 0x1.54ec519784677p-56, 0x1.f85da755a61a3p-56, -0x1.315b444ee1f38p-56,
    0x1.fff29adc3ad3bp-56, 0x1.533844a15dc28p-58, -0x1.f3827583b8877p-57, 0x1.7d9e0a5bd4d37p-57,
    -0x1.6416a1aa97b31p-57, 0x1.c515ba2ec9444p-58, 0x1.05ec7a2caa523p-57, -0x1.94623581958cfp-59,
    0x1.5456c3cb6cd06p-58, -0x1.4d05f9366f27fp-59, 0x1.8fe60804593bfp-56, -0x1.37012b5805e02p-56,
    -0x1.c546885a5a707p-59, -0x1.67f6e731c1795p-56, -0x1.c73e320bf059fp-58, -0x1.0b583899021d1p-56,
    -0x1.aabf0bc229014p-55, 0x1.9810eb6b440f4p-55, 0x1.01735b2e9733fp-55, 0x1.0950861a4886bp-55,
    0x1.d02ab5b3d916bp-56, -0x1.808bf6deec882p-55, 0x1.c63b7b06164dap-55, 0x1.0a74ea82e55dfp-56,
    0x1.e1c9ee6d83b86p-55, -0x1.40a85d133f80bp-55, -0x1.e971322ce7900p-57, 0x1.9e59d2d85ab62p-56,
    0x1.f4550a2d0f60cp-55, 0x1.624bc9764c22cp-55, 0x1.47b71e2eb8419p-56, -0x1.58376a5f4b135p-57,
};
/* ln2/64 = DET_EXP_L_HI + DET_EXP_L_LO, the high part with 36 significant bits (n·L_HI exact for |n| < 2^17) */
#define DET_EXP_L_HI 0x1.62e42fefa0000p-7
#define DET_EXP_L_LO 0x1.cf79abc9e3b3ap-46
#define DET_EXP_INV_L 0x1.71547652b82fep+6

/* e^x. Below −708 the result is a subnormal or 0 and above 709 it overflows: both clamp.
 * x = (64k + j)·ln2/64 + r with |r| ≤ ln2/128, e^x = 2^k·2^(j/64)·e^r: a table and a short
 * polynomial (Peukert's law takes one a right-hand side, where a 15-term Horner chain's latency
 * was ~15 % of a sweep's time). Accurate to about an ulp. */
static inline double det_exp(double x) {
  if (!(x > -708.0)) return x != x ? x : 0.0; /* NaN passes through */
  if (x > 709.0) x = 709.0;
  const double nf = floor(x * DET_EXP_INV_L + 0.5);
  const double r = (x - nf * DET_EXP_L_HI) - nf * DET_EXP_L_LO;
  const int n = (int)nf, j = n & 63, k = (n - j) / 64;
  /* e^r − 1 to r^6/720 (the first omitted term < 3e-20 at |r| = 0.0055), in Estrin's form. */
  const double r2 = r * r;
  const double p = r + r2 * (0.5 + r * (1.0 / 6.0)) + (r2 * r2) * ((1.0 / 24.0 + r * (1.0 / 120.0)) + r2 * (1.0 / 720.0));
  const double s = DET_EXP2_HI[j] + (DET_EXP2_HI[j] * p + DET_EXP2_LO[j]);
  /* 2^k in two factors: k reaches −1022 − 1 near the bottom of the range. */
  return k >= -1021 ? s * det_pow2i(k) : s * det_pow2i(k + 60) * det_pow2i(-60);
}

/* ln x for x > 0 (x ≤ 0 gives −708, so exp(log) stays finite; NaN passes through).
 * x = m·2^e with m in [1, 2); ln m = −ln(invc_j) + ln(1 + r), r = m·invc_j − 1, |r| < 1/128,
 * j from m's top six bits. */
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
  union { double d; uint64_t u; } b = {.d = x};
  const int e = (int)((b.u >> 52) & 0x7ff) - 1023, j = (int)((b.u >> 46) & 63);
  b.u = (b.u & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;
  const double m = b.d;
  const double r = m * DET_LOG_INVC[j] - 1.0;
  /* ln(1 + r) to r^7/7 (the first omitted term < 2e-18), in Estrin's form. */
  const double r2 = r * r;
  const double q = (-0.5 + r * (1.0 / 3.0)) + r2 * (-0.25 + r * 0.2) + (r2 * r2) * (-1.0 / 6.0 + r * (1.0 / 7.0));
  const double ln_m = DET_LOG_LOGC[j] + (r + (r2 * q + DET_LOG_LOGC_LO[j]));
  const double ef = (double)e + scale;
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
