/**
 * Perturbed reconstructions of a route, to measure what the reconstruction contributes to a fit's
 * uncertainty. Each variant changes one thing the thesis does not pin down:
 *   - the relief: heights about the start scaled ×0.9 and ×1.1 (the app's altitude accuracy; assumption ±10 %);
 *   - where the landmarks fall: test drive 1's reconstruction puts its low, high and 680 ft points at
 *     2.33, 6.14 and 11.16 mi, the text at 2.47, 7.01 and 10.5 mi; the variant warps the profile onto the text's;
 *   - the number of stop signs (fewer, more), the time stood still kept (the dwell is recomputed);
 *   - the grade smoothing window (100 m and 400 m against the default 200 m).
 */
import { DEFAULT_GRADE_WINDOW_M, gradeFromElevation } from '../elevation/gradeFromElevation.ts';
import { roadOfRoute, type RideRoad } from '../rideRoad.ts';
import { MAX_ANGLE_RAD, type Route } from '../routes.ts';
import { M_PER_MILE } from '../units.ts';

export interface RouteVariant {
  id: string;
  /** Which uncertainty it probes; the report combines the largest shift within each. */
  category: 'relief' | 'landmarks' | 'stops' | 'smoothing' | 'nominal';
  description: string;
  road: RideRoad;
  stops: number;
}

interface Profile {
  x_m: number[];
  h_m: number[];
}

const profileOf = (route: Route): Profile => ({
  x_m: route.points!.map((p) => p.distance_m),
  h_m: route.points!.map((p) => p.elevation_m as number),
});

function roadFrom(route: Route, p: Profile, window_m: number, stops_m: number[]): RideRoad {
  const grade = gradeFromElevation({ distance_m: p.x_m, elevation_m: p.h_m }, MAX_ANGLE_RAD, { window_m }).grade;
  return { ...roadOfRoute(route), grade, stops_m };
}

const interp = (xs: number[], ys: number[], x: number): number => {
  if (x <= xs[0]) return ys[0];
  for (let k = 1; k < xs.length; k++) {
    if (x <= xs[k]) return ys[k - 1] + ((ys[k] - ys[k - 1]) * (x - xs[k - 1])) / (xs[k] - xs[k - 1]);
  }
  return ys[ys.length - 1];
};

/** Every other stop kept and dropped alternately: n·(1 − 1/every) stops. */
const dropEvery = (stops: number[], every: number) => stops.filter((_, i) => i % every !== every - 1);

/** Midpoints added in the `count` longest gaps between stops (and the start). */
function addInGaps(stops: number[], count: number): number[] {
  const edges = [0, ...stops];
  const gaps = edges.slice(1).map((x, i) => ({ mid: (x + edges[i]) / 2, len: x - edges[i] }));
  const added = [...gaps].sort((a, b) => b.len - a.len || a.mid - b.mid).slice(0, count).map((g) => g.mid);
  return [...stops, ...added].sort((a, b) => a - b);
}

/** Landmarks of test drive 1: where the reconstruction puts them and where the text does (mi). */
export const TD1_LANDMARKS_MI = { reconstruction: [2.33, 6.14, 11.16], text: [2.47, 7.01, 10.5] };

export function routeVariants(route: Route): RouteVariant[] {
  if (!route.points) throw new Error(`${route.id}: variants need a route with points`);
  const p = profileOf(route);
  const stops = route.stops_m ?? [];
  const W = DEFAULT_GRADE_WINDOW_M;
  const L = p.x_m[p.x_m.length - 1];
  const h0 = p.h_m[0];
  const scaled = (s: number): Profile => ({ x_m: p.x_m, h_m: p.h_m.map((h) => h0 + s * (h - h0)) });
  // h'(x) = h(w(x)), w taking the text's landmark positions to the reconstruction's.
  const text = [0, ...TD1_LANDMARKS_MI.text.map((m) => m * M_PER_MILE), L];
  const recon = [0, ...TD1_LANDMARKS_MI.reconstruction.map((m) => m * M_PER_MILE), L];
  const warped: Profile = { x_m: p.x_m, h_m: p.x_m.map((x) => interp(p.x_m, p.h_m, interp(text, recon, x))) };
  const fewer = dropEvery(stops, 4);
  const more = addInGaps(stops, Math.round(stops.length / 4));
  const v = (id: string, category: RouteVariant['category'], description: string, prof: Profile, window_m: number, s: number[]): RouteVariant => ({
    id,
    category,
    description,
    road: roadFrom(route, prof, window_m, s),
    stops: s.length,
  });
  return [
    v('nominal', 'nominal', 'the route file as committed', p, W, stops),
    v('relief-0.9', 'relief', 'heights about the start ×0.9', scaled(0.9), W, stops),
    v('relief-1.1', 'relief', 'heights about the start ×1.1', scaled(1.1), W, stops),
    v('landmarks-text', 'landmarks', `landmarks moved to the text's ${TD1_LANDMARKS_MI.text.join(', ')} mi`, warped, W, stops),
    v(`stops-${fewer.length}`, 'stops', `${fewer.length} stops (every 4th dropped)`, p, W, fewer),
    v(`stops-${more.length}`, 'stops', `${more.length} stops (one added in each of the ${more.length - stops.length} longest gaps)`, p, W, more),
    v('window-100', 'smoothing', 'grade smoothed over 100 m', p, 100, stops),
    v('window-400', 'smoothing', 'grade smoothed over 400 m', p, 400, stops),
  ];
}
