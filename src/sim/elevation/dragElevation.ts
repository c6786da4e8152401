/**
 * The manual elevation fallback: the user drags one point of the profile to a new
 * height. The change is spread over the route points between the neighbouring
 * profile points with a hat weight (1 at the dragged point, 0 at its neighbours),
 * so the profile stays continuous and the rest of the route is untouched.
 *
 *   h'(x) = h(x) + Δh · w(x),  w = (x − x₋)/(x₀ − x₋) on [x₋, x₀], (x₊ − x)/(x₊ − x₀) on [x₀, x₊]
 */
import { withElevations } from './applyElevations.ts';
import type { GeoRoute } from '../routeImport/geoRoute.ts';

export function dragElevation(route: GeoRoute, left_m: number, at_m: number, right_m: number, delta_m: number): GeoRoute {
  const h = route.points.map((p) => {
    const x = p.distance_m;
    const base = p.elevation_m ?? 0;
    let w = 0;
    if (x === at_m) w = 1;
    else if (x > left_m && x < at_m) w = (x - left_m) / (at_m - left_m);
    else if (x > at_m && x < right_m) w = (right_m - x) / (right_m - at_m);
    return base + delta_m * w;
  });
  return withElevations(route, h, `elevation edited by hand near ${(at_m / 1000).toFixed(2)} km`);
}
