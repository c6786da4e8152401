/**
 * The manual elevation fallback: the user drags one handle of the profile, at
 * distance x₀, by Δh. The change tapers linearly to nothing at the neighbouring
 * handles x₋ and x₊ (a hat), so the profile stays continuous and the rest of the
 * route is untouched:
 *
 *   h'(x) = h(x) + Δh · w(x),  w = (x − x₋)/(x₀ − x₋) on [x₋, x₀], (x₊ − x)/(x₊ − x₀) on [x₀, x₊], 0 elsewhere
 *
 * The route gets a point at x₋, x₀ and x₊ when it has none within 0.5 m (on the
 * great circle between its neighbours, elevation linear between theirs): a route's
 * points can be far apart (a straight road, thinned), and the hat's peak must be
 * where the handle was, not at whichever point happens to be nearest.
 *
 * The page shows the profile after the grade smoothing (gradeFromElevation.ts), which
 * takes a little off a narrow hat's peak. Smoothing is linear, so one trial edit
 * measures the factor c = (shown after − shown before)/Δh at x₀ and the edit is
 * made again with Δh/c (landingDelta_m): the shown profile then passes through the
 * height the pointer was released at.
 */
import { withElevations } from './applyElevations.ts';
import type { GeoPoint, GeoRoute } from '../routeImport/geoRoute.ts';
import { greatCirclePoint } from './sampleLine.ts';

/** Closer than this to an existing point, a new one is not needed. */
const SAME_PLACE_M = 0.5;
export const EDIT_NOTE = 'Elevation edited by hand';

/** where: the place in the page's units ("1.20 mi"), for the note. */
export function dragElevation(route: GeoRoute, left_m: number, at_m: number, right_m: number, delta_m: number, where?: string): GeoRoute {
  if (!(left_m <= at_m && at_m <= right_m) || !Number.isFinite(delta_m)) {
    throw new RangeError(`an elevation edit needs left ≤ at ≤ right and a finite change (got ${left_m}, ${at_m}, ${right_m} m, ${delta_m} m)`);
  }
  const points = withPointsAt(route.points, [left_m, at_m, right_m]);
  const h = points.map((p) => {
    const x = p.distance_m;
    const base = p.elevation_m ?? 0;
    let w = 0;
    if (Math.abs(x - at_m) <= SAME_PLACE_M) w = 1;
    else if (x > left_m && x < at_m) w = (x - left_m) / (at_m - left_m);
    else if (x > at_m && x < right_m) w = (right_m - x) / (right_m - at_m);
    return base + delta_m * w;
  });
  // One note for all the edits, not one per drag.
  const earlier = route.warnings.filter((w) => w.startsWith(EDIT_NOTE));
  const count = 1 + earlier.reduce((n, w) => n + Number(/ at (\d+) places/.exec(w)?.[1] ?? 1), 0);
  const place = where ?? `${Math.round(at_m)} m`;
  const note = count === 1 ? `${EDIT_NOTE} at ${place}.` : `${EDIT_NOTE} at ${count} places, the last at ${place}.`;
  return withElevations({ ...route, points, warnings: route.warnings.filter((w) => !w.startsWith(EDIT_NOTE)) }, h, note);
}

/** The points, with one inserted at each distance that has none within SAME_PLACE_M (inside the route). */
function withPointsAt(points: readonly GeoPoint[], at: number[]): GeoPoint[] {
  let out = points.slice();
  for (const x of at) {
    let k = 0;
    while (k < out.length && out[k].distance_m < x) k++;
    if (k === 0 || k === out.length) continue; // at or beyond an end: the end point stands for it
    const a = out[k - 1];
    const b = out[k];
    if (x - a.distance_m <= SAME_PLACE_M || b.distance_m - x <= SAME_PLACE_M) continue;
    const t = (x - a.distance_m) / (b.distance_m - a.distance_m);
    const ha = a.elevation_m ?? 0;
    const hb = b.elevation_m ?? 0;
    const p: GeoPoint = { ...greatCirclePoint(a, b, t), distance_m: x, elevation_m: ha + t * (hb - ha) };
    out = [...out.slice(0, k), p, ...out.slice(k)];
  }
  return out;
}

/**
 * The change that makes the shown profile reach target_m at the handle, from a trial
 * with delta_m that reached reached_m there (shown before = target − delta_m). Kept
 * as it was when the trial is already within 1 cm or the factor is not plausible
 * (under 0.3: a hat far narrower than the smoothing window, where scaling would
 * throw the neighbours about).
 */
export function landingDelta_m(delta_m: number, target_m: number, reached_m: number): number {
  if (Math.abs(target_m - reached_m) < 0.01 || delta_m === 0) return delta_m;
  const c = (reached_m - (target_m - delta_m)) / delta_m;
  return c >= 0.3 && c <= 1.5 ? delta_m / c : delta_m;
}

/** A profile's elevation at distance x, linear between its rows (ends held). */
export function profileAt(profile: { distance_m: ArrayLike<number>; elevation_m: ArrayLike<number> }, x_m: number): number {
  const x = profile.distance_m;
  const h = profile.elevation_m;
  const n = x.length;
  if (x_m <= x[0]) return h[0];
  if (x_m >= x[n - 1]) return h[n - 1];
  let lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (x[mid] <= x_m) lo = mid;
    else hi = mid;
  }
  const t = x[hi] > x[lo] ? (x_m - x[lo]) / (x[hi] - x[lo]) : 0;
  return h[lo] + t * (h[hi] - h[lo]);
}
