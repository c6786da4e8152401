/**
 * Where the ride's road comes from: a library route file (fetched from
 * public/routes), or a custom route drawn on the map or imported, which needs
 * elevations (from the file, the elevation API, or flat as the fallback).
 */
import { flatElevation } from '../sim/elevation/applyElevations.ts';
import { fillRouteElevation } from '../sim/elevation/fillRouteElevation.ts';
import { OpenMeteoElevationClient } from '../sim/elevation/openMeteoClient.ts';
import { gradeProfile, type ProfilePoints } from '../sim/gradeProfile.ts';
import { buildRoute } from '../sim/routeImport/buildRoute.ts';
import { UNKNOWN_LICENCE, type GeoRoute } from '../sim/routeImport/geoRoute.ts';
import { routeGradeTable } from '../sim/routeImport/gradeTable.ts';
import { parseRouteText, type GradeTable, type SurfaceTable } from '../sim/routes.ts';
import type { StoredRoute } from './dashboardState.ts';

export interface RideRoad {
  name: string;
  grade: GradeTable;
  /** The route's end, where the ride stops; undefined for the thesis's open-ended profiles. */
  length_m?: number;
  profile: ProfilePoints;
  /** Map geometry with cumulative distance; empty for grade-only routes. */
  geometry: { lat_deg: number; lon_deg: number; distance_m: number }[];
  notes: string[];
  /** The geometric route, when there is one (for export and re-smoothing). */
  geo?: GeoRoute;
  /** The route file's own stop signs and surfaces (road model). */
  stops_m?: number[];
  surface?: SurfaceTable;
}

/** How far to draw an open-ended profile (the thesis's "then flat for the rest of the ride"). */
const OPEN_PROFILE_MIN_M = 16_000;

export async function libraryRoad(id: string): Promise<RideRoad> {
  const url = `${import.meta.env.BASE_URL}routes/${id}.json`;
  const response = await fetch(url);
  if (!response.ok) throw new Error(`route ${id}: HTTP ${response.status}`);
  const route = parseRouteText(await response.text(), `${id}.json`);
  const lastBreak = route.grade.distance_m[route.grade.distance_m.length - 1] ?? 0;
  const geo = (route.points ?? []).map((p) => ({ lat_deg: p.lat_deg, lon_deg: p.lon_deg, distance_m: p.distance_m }));
  const length_m = route.length_m ?? (geo.length ? geo[geo.length - 1].distance_m : undefined);
  const shown = length_m ?? Math.max(OPEN_PROFILE_MIN_M, lastBreak * 1.25);
  return {
    name: route.name,
    grade: route.grade,
    length_m,
    profile: gradeProfile(route.grade, shown),
    geometry: geo,
    notes: [route.reconstructed ? `Reconstructed route, not a recorded GPS trace. ${route.source}` : route.source],
    ...(route.stops_m ? { stops_m: route.stops_m } : {}),
    ...(route.surface ? { surface: route.surface } : {}),
    geo: route.points
      ? { name: route.name, source: route.source, licence: route.licence, format: 'ebike-route', points: route.points, needsElevation: false, warnings: [] }
      : undefined,
  };
}

const elevationClient = new OpenMeteoElevationClient({ fetch: (url, init) => fetch(url, init) });

/** Elevations for a custom route, from the API, or flat with a message when that fails. */
export async function withElevation(route: GeoRoute, progress: (text: string) => void): Promise<{ route: GeoRoute; notes: string[] }> {
  if (!route.needsElevation) return { route, notes: [] };
  progress('Fetching elevations for the route…');
  try {
    return { route: await fillRouteElevation(route, elevationClient), notes: ['Elevations from Open-Meteo.'] };
  } catch (e) {
    return { route: flatElevation(route), notes: [`No elevations (${(e as Error).message}); the route is taken as flat.`] };
  }
}

export function geoRoad(route: GeoRoute, notes: string[], window_m: number): RideRoad {
  const { grade, warnings } = routeGradeTable(route, { window_m });
  const length_m = route.points[route.points.length - 1].distance_m;
  const profile = gradeProfile(grade, length_m);
  const h0 = route.points[0].elevation_m ?? 0;
  profile.elevation_m = profile.elevation_m.map((h) => h + h0);
  return {
    name: route.name,
    grade,
    length_m,
    profile,
    geometry: route.points.map((p) => ({ lat_deg: p.lat_deg, lon_deg: p.lon_deg, distance_m: p.distance_m })),
    notes: [...notes, ...route.warnings, ...warnings],
    geo: route,
  };
}

/** A stored (or freshly drawn) route back into a GeoRoute. */
export function storedToGeo(stored: StoredRoute, source: string): GeoRoute {
  const hasElevation = stored.points.every((p) => p[2] !== null);
  return buildRoute(
    {
      lat_deg: stored.points.map((p) => p[0]),
      lon_deg: stored.points.map((p) => p[1]),
      elevation_m: stored.points.map((p) => (hasElevation ? (p[2] as number) : NaN)),
    },
    { name: stored.name, source, licence: UNKNOWN_LICENCE, format: 'geojson', where: source, warnings: [] },
  );
}

export function geoToStored(route: GeoRoute): StoredRoute {
  return { name: route.name, points: route.points.map((p) => [p.lat_deg, p.lon_deg, p.elevation_m ?? null]) };
}
