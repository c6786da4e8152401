/**
 * The road a ride is loaded with: the route's own tables (grade, heading, its stop
 * signs and surfaces) with what the user placed on it added.
 */
import { headingTable, withStops, type RideRoad as SimRoad } from '../../sim/rideRoad.ts';
import type { SurfaceTable } from '../../sim/routes.ts';
import { surfaceById } from '../../sim/surfaces.ts';
import type { RouteFeatures } from '../dashboardState.ts';
import type { RideRoad } from '../routeSource.ts';

/** The user's surfaces over the route's: from each placed distance on, the placed one wins. */
function mergedSurface(route: SurfaceTable | undefined, placed: RouteFeatures['surfaces']): SurfaceTable | undefined {
  const known = placed.flatMap((s) => {
    const surface = surfaceById(s.surface);
    return surface ? [{ x: s.from_m, crr: surface.crr, name: surface.id }] : [];
  });
  if (known.length === 0) return route;
  const firstPlaced = known[0].x;
  const before = route ? route.distance_m.map((x, k) => ({ x, crr: route.crr[k], name: route.names?.[k] ?? '' })).filter((e) => e.x < firstPlaced) : [];
  const all = [...before, ...known].sort((a, b) => a.x - b.x);
  return { distance_m: all.map((e) => e.x), crr: all.map((e) => e.crr), names: all.map((e) => e.name) };
}

export function simRoadOf(road: RideRoad, features: RouteFeatures | undefined): SimRoad {
  const base: SimRoad = { grade: road.grade, ...(road.length_m !== undefined ? { length_m: road.length_m } : {}) };
  const heading = road.geometry.length >= 2 ? headingTable(road.geometry) : undefined;
  if (heading) base.heading = heading;
  if (road.stops_m?.length) base.stops_m = road.stops_m;
  const surface = mergedSurface(road.surface, features?.surfaces ?? []);
  if (surface) base.surface = surface;
  return features?.stops_m.length ? withStops(base, features.stops_m) : base;
}
