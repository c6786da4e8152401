/**
 * Elevations put on a route that had none: from the elevation client, or the
 * manual fallback, a flat profile at 0 m (the grade is then 0 everywhere, which
 * is what "flat" means to the plant; the absolute height does not enter it).
 */
import { RouteImportError, type GeoRoute } from '../routeImport/geoRoute.ts';

export function withElevations(route: GeoRoute, elevation_m: ArrayLike<number>, note: string): GeoRoute {
  if (elevation_m.length !== route.points.length) {
    throw new RouteImportError(`${route.source}: ${elevation_m.length} elevations for ${route.points.length} points`);
  }
  return {
    ...route,
    points: route.points.map((p, k) => ({ ...p, elevation_m: elevation_m[k] })),
    needsElevation: false,
    warnings: [...route.warnings, note],
  };
}

export const flatElevation = (route: GeoRoute): GeoRoute =>
  withElevations(route, new Float64Array(route.points.length), 'flat profile: elevation 0 m assigned to every point (manual fallback)');
