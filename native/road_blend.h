/*
 * road_blend.h — smooth min/max of compact support for the drive's limits (road model).
 *
 * With d = a − b and a width w > 0, |d| is replaced inside |d| < w by an even polynomial
 * that meets |d| with its first and second derivatives at d = ±w (C²):
 *   |d| ≈ A(d; w) = 3w/8 + 3d²/(4w) − d⁴/(8w³)      (A ≥ |d|; A(0) = 3w/8)
 *   bl_min(a, b; w) = (a + b − A)/2 ≤ min(a, b)
 * and exactly min(a, b) where |a − b| ≥ w: far from a limit the model is what it was. A smooth
 * minimum never exceeds either argument, so a blended limit is never exceeded (at the corner
 * it is 3w/16 short of it). Used for the controller's phase and battery current limits
 * (road_controller.h).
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

#endif
