/**
 * Messages between the page (src/ui/routeImportClient.ts) and the route Worker
 * (routeWorker.ts). One job at a time; the page stops a job by terminating the
 * worker, which is the only way to stop synchronous work, and starts a new one.
 *
 * A PreparedRoad travels packed: its point lists (geometry, route points, grade
 * rows, profile) as Float64Array columns whose buffers are transferred, not copied,
 * because structured-cloning 20 000 point objects and 200 000 rows costs the page's
 * main thread a long task to read; unpacking them there is a few ms.
 */
import type { GeoPoint } from '../routeImport/geoRoute.ts';
import type { PreparedRoad, RouteJob } from './routeJob.ts';

export interface RouteJobMessage {
  id: number;
  job: RouteJob;
}

export interface PackedRoad {
  road: Omit<PreparedRoad, 'grade' | 'profile' | 'geometry' | 'geo'> & { geo?: Omit<NonNullable<PreparedRoad['geo']>, 'points'> };
  /** lat, lon, distance, elevation (NaN: none) of each point; grade distance, angle; profile distance, elevation, grade. */
  columns: Float64Array[];
}

export type RouteWorkerEvent =
  | { id: number; type: 'progress'; stage: string }
  | { id: number; type: 'done'; packed: PackedRoad; elapsed_ms: number }
  | { id: number; type: 'error'; message: string; name: string };

export function packRoad(prepared: PreparedRoad): { packed: PackedRoad; transfer: ArrayBuffer[] } {
  const { grade, profile, geometry, geo, ...rest } = prepared;
  const pts = geo?.points ?? geometry;
  const n = pts.length;
  const lat = new Float64Array(n);
  const lon = new Float64Array(n);
  const dist = new Float64Array(n);
  const ele = new Float64Array(n);
  for (let k = 0; k < n; k++) {
    const p = pts[k] as GeoPoint;
    lat[k] = p.lat_deg;
    lon[k] = p.lon_deg;
    dist[k] = p.distance_m;
    ele[k] = p.elevation_m ?? NaN;
  }
  const columns = [lat, lon, dist, ele, Float64Array.from(grade.distance_m), Float64Array.from(grade.angle_rad), Float64Array.from(profile.distance_m), Float64Array.from(profile.elevation_m), Float64Array.from(profile.grade_pct)];
  const road: PackedRoad['road'] = { ...rest };
  if (geo) {
    const { points: _points, ...geoRest } = geo;
    road.geo = geoRest;
  }
  return { packed: { road, columns }, transfer: columns.map((c) => c.buffer as ArrayBuffer) };
}

export function unpackRoad({ road, columns }: PackedRoad): PreparedRoad {
  const [lat, lon, dist, ele, gx, ga, px, ph, pg] = columns;
  const n = lat.length;
  const geometry: PreparedRoad['geometry'] = new Array(n);
  for (let k = 0; k < n; k++) geometry[k] = { lat_deg: lat[k], lon_deg: lon[k], distance_m: dist[k] };
  const out: PreparedRoad = {
    ...road,
    geo: undefined,
    grade: { distance_m: Array.from(gx), angle_rad: Array.from(ga) },
    profile: { distance_m: Array.from(px), elevation_m: Array.from(ph), grade_pct: Array.from(pg) },
    geometry,
  };
  if (road.geo) {
    const points: GeoPoint[] = new Array(n);
    for (let k = 0; k < n; k++) {
      points[k] = Number.isNaN(ele[k]) ? { lat_deg: lat[k], lon_deg: lon[k], distance_m: dist[k] } : { lat_deg: lat[k], lon_deg: lon[k], elevation_m: ele[k], distance_m: dist[k] };
    }
    out.geo = { ...road.geo, points };
  } else {
    delete out.geo;
  }
  return out;
}
