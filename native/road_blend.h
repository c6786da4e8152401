/*
 * road_blend.h — smooth min/max of compact support for the drive's limits (road model).
 *
 * With d = a − b and a width w > 0, |d| is replaced inside |d| < w by an even polynomial
 * that meets |d| with its first and second derivatives at d = ±w (C²):
 *   |d| ≈ A(d; w) = 3w/8 + 3d²/(4w) − d⁴/(8w³)      (A ≥ |d|; A(0) = 3w/8)
 *   bl_min(a, b; w) = (a + b − A)/2 ≤ min(a, b)        bl_max(a, b; w) = (a + b + A)/2 ≥ max(a, b)
 * and exactly min/max where |a − b| ≥ w: far from a limit the model is what it was. A smooth
 * minimum never exceeds either argument, so a blended limit is never exceeded (at the corner
 * it is 3w/16 short of it).
 * One-sided max(0, x) (a current or torque that must not turn negative), with u = x/w:
 *   bl_pos(x; w) = 0 for x ≤ 0,  w·u³·(6 − 8u + 3u²) for 0 < x < w,  x for x ≥ w
 * (C², rising, ≤ x): zero stays exactly zero, where the one-sided blend is physical
 * (no reverse motoring current; no crank torque beyond the zero-torque cadence).
 * Only + − × ÷ (detmath.h's rule: bit-identical native and wasm). docs/model.md, "Smooth
 * limits", states the widths each limit uses and why.
 */
#ifndef EBIKE_ROAD_BLEND_H
#define EBIKE_ROAD_BLEND_H

/* A(d; w) − |d|, ≥ 0, zero for |d| ≥ w. */
static inline double bl_excess(double d, double w) {
  const double ad = d < 0.0 ? -d : d;
  if (!(ad < w)) return 0.0;
  const double u2 = (d / w) * (d / w);
  return w * (0.375 + u2 * (0.75 - 0.125 * u2)) - ad;
}

static inline double bl_min(double a, double b, double w) {
  const double m = a < b ? a : b;
  return m - 0.5 * bl_excess(a - b, w);
}

static inline double bl_max(double a, double b, double w) {
  const double m = a > b ? a : b;
  return m + 0.5 * bl_excess(a - b, w);
}

static inline double bl_pos(double x, double w) {
  if (!(x > 0.0)) return 0.0;
  if (!(x < w)) return x;
  const double u = x / w;
  return w * u * u * u * (6.0 + u * (-8.0 + 3.0 * u));
}

/* max(a, b) blended on one side only: exactly b where a ≤ b, exactly a where a ≥ b + w. */
static inline double bl_max_over(double a, double b, double w) {
  const double d = a - b;
  if (!(d > 0.0)) return b;
  if (!(d < w)) return a;
  return b + bl_pos(d, w);
}

/* min(a, cap) blended below the cap only: exactly cap where a ≥ cap, exactly a where
 * a ≤ cap − w, between a and cap in between (for a cap that a command may equal exactly). */
static inline double bl_min_sat(double a, double cap, double w) {
  const double d = cap - a;
  if (!(d > 0.0)) return cap;
  if (!(d < w)) return a;
  return cap - bl_pos(d, w);
}

#endif
