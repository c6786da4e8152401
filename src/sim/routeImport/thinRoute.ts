/**
 * A route with at most max points, for what the page holds on its main thread (map,
 * edits, saving): every ⌈n/max⌉-th point by index and the last, each keeping its
 * cumulative distance, so a position along the thinned route is the one along the
 * full route. O(n). The grade is always derived from every point before thinning.
 */
import { routeOfTrack, type RouteTrack } from './buildRoute.ts';
import type { GeoRoute } from './geoRoute.ts';

/** Leaflet draws 4 000 vertices; 20 000 keep a 1 000 km route's shape at 50 m. */
export const MAX_VIEW_POINTS = 20_000;

export function thinIndices(n: number, max: number): number[] {
  if (n <= max) return Array.from({ length: n }, (_, k) => k);
  const step = Math.ceil((n - 1) / (max - 1));
  const out: number[] = [];
  for (let k = 0; k < n - 1; k += step) out.push(k);
  out.push(n - 1);
  return out;
}

export function thinRoute(route: GeoRoute, max = MAX_VIEW_POINTS): GeoRoute {
  const n = route.points.length;
  if (n <= max) return route;
  const points = thinIndices(n, max).map((k) => route.points[k]);
  return { ...route, points, warnings: [...route.warnings, `${n} points thinned to ${points.length} for the map, edits and saving (the grade uses all ${n})`] };
}

/** thinRoute of a route's columns (buildRoute.ts): only the points kept are ever made. */
export function thinTrack(track: RouteTrack, max = MAX_VIEW_POINTS): GeoRoute {
  const n = track.lat_deg.length;
  if (n <= max) return routeOfTrack(track);
  const kept = thinIndices(n, max);
  return routeOfTrack(track, kept, [`${n} points thinned to ${kept.length} for the map, edits and saving (the grade uses all ${n})`]);
}
