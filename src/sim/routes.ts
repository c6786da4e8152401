/**
 * Route files (public/routes/*.json, format "ebike-route/1"): a grade-by-distance
 * table with its source and licence. Parsing never throws anything but a
 * RouteFormatError whose message names the file and the field.
 *
 * Optional "points": [[lat_deg, lon_deg, elevation_m], …], the route's geometry.
 * A file with points and no "grade" gets its grade table from the elevations
 * (docs/elevation.md; window "grade_window_m", default 200 m); a file with both
 * keeps its grade table as written, and rides end at the last point.
 *
 * Optional, read by the road model only:
 *   "stops":   { "distance_unit", "distance": [...] }  stop signs, increasing
 *   "surface": { "distance_unit", "distance": [...], "surface": [names] or "crr": [...] }
 *              the rolling coefficient from each distance on (names: src/sim/surfaces.ts);
 *              before the first distance the crr setting holds.
 */
import { DEFAULT_GRADE_WINDOW_M, gradeFromElevation } from './elevation/gradeFromElevation.ts';
import type { GeoPoint } from './routeImport/geoRoute.ts';
import { cumulativeDistance_m } from './routeImport/geodesy.ts';
import { SURFACES, surfaceById } from './surfaces.ts';
import { M_PER_FOOT, M_PER_MILE } from './units.ts';

import { RouteFormatError, type GradeTable } from './routeTypes.ts';

export { RouteFormatError, type GradeTable } from './routeTypes.ts';

export interface Route {
  id: string;
  name: string;
  source: string;
  licence: string;
  reconstructed: boolean;
  notes: string;
  grade: GradeTable;
  /** The geometry, when the file has "points"; distance_m is the cumulative haversine distance. */
  points?: GeoPoint[];
  /** Where the route ends (its last point); absent for the thesis's open-ended profiles. */
  length_m?: number;
  /** Stop signs (m, increasing). */
  stops_m?: number[];
  surface?: SurfaceTable;
}

/** Rolling coefficient crr[k] from distance_m[k] on (piecewise constant). */
export interface SurfaceTable {
  distance_m: number[];
  crr: number[];
  /** The surface names, when the file gave names. */
  names?: string[];
}

/** The road model's crr range (native/plant.h). */
export const MAX_CRR = 0.5;

const DISTANCE_UNITS: Record<string, number> = { m: 1, km: 1000, mi: M_PER_MILE, ft: M_PER_FOOT };
/** The plant accepts |θ| ≤ 0.6 rad; see native/plant.c. */
export const MAX_ANGLE_RAD = 0.6;

function field<T>(obj: Record<string, unknown>, key: string, kind: string, where: string): T {
  const value = obj[key];
  if (typeof value !== kind) throw new RouteFormatError(`${where}: "${key}" must be a ${kind}`);
  return value as T;
}

function numberArray(value: unknown, where: string): number[] {
  if (!Array.isArray(value)) throw new RouteFormatError(`${where} must be an array of numbers`);
  return value.map((v, i) => {
    if (typeof v !== 'number' || !Number.isFinite(v)) {
      throw new RouteFormatError(`${where}[${i}] is not a finite number (${JSON.stringify(v)})`);
    }
    return v;
  });
}

/** Checks a grade table the way the plant will, so errors surface before a run. */
export function checkGradeTable(grade: GradeTable, where: string): void {
  const { distance_m: x, angle_rad: a } = grade;
  if (x.length !== a.length) {
    throw new RouteFormatError(`${where}: ${x.length} distances but ${a.length} angles`);
  }
  if (x.length === 0) throw new RouteFormatError(`${where}: the grade table is empty`);
  for (let k = 0; k < x.length; k++) {
    if (k > 0 && x[k] < x[k - 1]) {
      throw new RouteFormatError(`${where}: distance decreases at point ${k} (${x[k]} m after ${x[k - 1]} m)`);
    }
    if (k > 1 && x[k] === x[k - 2]) {
      throw new RouteFormatError(`${where}: more than two points share distance ${x[k]} m (point ${k})`);
    }
    if (Math.abs(a[k]) > MAX_ANGLE_RAD) {
      throw new RouteFormatError(`${where}: point ${k} has angle ${a[k]} rad, beyond ±${MAX_ANGLE_RAD} rad`);
    }
  }
}

function parsePoints(value: unknown, where: string): GeoPoint[] {
  if (!Array.isArray(value) || value.length < 2) {
    throw new RouteFormatError(`${where} must be an array of at least two [lat_deg, lon_deg, elevation_m] points`);
  }
  const lat: number[] = [];
  const lon: number[] = [];
  value.forEach((p: unknown, i) => {
    const ok =
      Array.isArray(p) && (p.length === 2 || p.length === 3) && p.every((v) => typeof v === 'number' && Number.isFinite(v));
    if (!ok) {
      throw new RouteFormatError(`${where}[${i}] must be [lat_deg, lon_deg] or [lat_deg, lon_deg, elevation_m] (got ${JSON.stringify(p)})`);
    }
    if (Math.abs(p[0]) > 90 || Math.abs(p[1]) > 180) {
      throw new RouteFormatError(`${where}[${i}]: latitude ${p[0]}° or longitude ${p[1]}° is out of range`);
    }
    lat.push(p[0]);
    lon.push(p[1]);
  });
  const distance_m = cumulativeDistance_m(lat, lon);
  return value.map((p: number[], i) =>
    p.length === 3
      ? { lat_deg: lat[i], lon_deg: lon[i], elevation_m: p[2], distance_m: distance_m[i] }
      : { lat_deg: lat[i], lon_deg: lon[i], distance_m: distance_m[i] },
  );
}

function gradeFromPoints(points: GeoPoint[], obj: Record<string, unknown>, fileName: string): GradeTable {
  const window = obj.grade_window_m ?? DEFAULT_GRADE_WINDOW_M;
  if (typeof window !== 'number' || !(window >= 0) || !Number.isFinite(window)) {
    throw new RouteFormatError(`${fileName}: "grade_window_m" must be a number of metres, 0 or more`);
  }
  const missing = points.findIndex((p) => p.elevation_m === undefined);
  if (missing >= 0) {
    throw new RouteFormatError(`${fileName}: points[${missing}] has no elevation, needed to derive the grade when "grade" is absent`);
  }
  const elevation_m = points.map((p) => p.elevation_m as number);
  if (points[points.length - 1].distance_m === 0) throw new RouteFormatError(`${fileName}: all points are at the same place`);
  return gradeFromElevation({ distance_m: points.map((p) => p.distance_m), elevation_m }, MAX_ANGLE_RAD, { window_m: window }).grade;
}

export function parseRoute(json: unknown, fileName: string): Route {
  if (typeof json !== 'object' || json === null || Array.isArray(json)) {
    throw new RouteFormatError(`${fileName}: a route file must hold a JSON object`);
  }
  const obj = json as Record<string, unknown>;
  if (obj.format !== 'ebike-route/1') {
    throw new RouteFormatError(`${fileName}: "format" must be "ebike-route/1" (got ${JSON.stringify(obj.format)})`);
  }
  const points = obj.points === undefined ? undefined : parsePoints(obj.points, `${fileName}: points`);
  const table = points && obj.grade === undefined ? gradeFromPoints(points, obj, fileName) : parseGrade(obj.grade, fileName);
  checkGradeTable(table, `${fileName}: grade`);
  const route: Route = {
    id: field<string>(obj, 'id', 'string', fileName),
    name: field<string>(obj, 'name', 'string', fileName),
    source: field<string>(obj, 'source', 'string', fileName),
    licence: field<string>(obj, 'licence', 'string', fileName),
    reconstructed: field<boolean>(obj, 'reconstructed', 'boolean', fileName),
    notes: typeof obj.notes === 'string' ? obj.notes : '',
    grade: table,
  };
  if (points) {
    route.points = points;
    route.length_m = points[points.length - 1].distance_m;
  }
  if (obj.stops !== undefined) route.stops_m = parseStops(obj.stops, fileName, route.length_m);
  if (obj.surface !== undefined) route.surface = parseSurface(obj.surface, fileName);
  return route;
}

function distances(table: unknown, key: string, fileName: string): number[] {
  if (typeof table !== 'object' || table === null || Array.isArray(table)) {
    throw new RouteFormatError(`${fileName}: "${key}" must be an object { distance_unit, distance, ... }`);
  }
  const t = table as Record<string, unknown>;
  const unit = field<string>(t, 'distance_unit', 'string', `${fileName}: ${key}`);
  const scale = DISTANCE_UNITS[unit];
  if (scale === undefined) {
    throw new RouteFormatError(`${fileName}: ${key}.distance_unit "${unit}" is not one of ${Object.keys(DISTANCE_UNITS).join(', ')}`);
  }
  const x = numberArray(t.distance, `${fileName}: ${key}.distance`).map((d) => d * scale);
  x.forEach((d, i) => {
    if (d < 0) throw new RouteFormatError(`${fileName}: ${key}.distance[${i}] is negative (${d} m)`);
    if (i > 0 && !(d > x[i - 1])) {
      throw new RouteFormatError(`${fileName}: ${key}.distance must increase (point ${i}: ${d} m after ${x[i - 1]} m)`);
    }
  });
  return x;
}

/** Stop signs: increasing distances, on the route when it has an end. */
export function parseStops(stops: unknown, fileName: string, length_m?: number): number[] {
  const x = distances(stops, 'stops', fileName);
  if (length_m !== undefined) {
    const beyond = x.findIndex((d) => d > length_m);
    if (beyond >= 0) {
      throw new RouteFormatError(`${fileName}: stops.distance[${beyond}] (${x[beyond]} m) is beyond the route's end (${length_m} m)`);
    }
  }
  return x;
}

export function parseSurface(surface: unknown, fileName: string): SurfaceTable {
  const x = distances(surface, 'surface', fileName);
  const t = surface as Record<string, unknown>;
  if ((t.surface === undefined) === (t.crr === undefined)) {
    throw new RouteFormatError(`${fileName}: surface needs one of "surface" (names) or "crr" (coefficients)`);
  }
  let crr: number[];
  let names: string[] | undefined;
  if (t.crr !== undefined) {
    crr = numberArray(t.crr, `${fileName}: surface.crr`);
    crr.forEach((c, i) => {
      if (c < 0 || c > MAX_CRR) throw new RouteFormatError(`${fileName}: surface.crr[${i}] = ${c} is outside the allowed range 0 to ${MAX_CRR}`);
    });
  } else {
    if (!Array.isArray(t.surface)) throw new RouteFormatError(`${fileName}: surface.surface must be an array of surface names`);
    names = t.surface.map((name: unknown, i) => {
      if (typeof name !== 'string' || !surfaceById(name)) {
        throw new RouteFormatError(
          `${fileName}: surface.surface[${i}] ${JSON.stringify(name)} is not a known surface (${SURFACES.map((s) => s.id).join(', ')})`,
        );
      }
      return name;
    });
    crr = names.map((n) => surfaceById(n)!.crr);
  }
  if (crr.length !== x.length) {
    throw new RouteFormatError(`${fileName}: surface has ${x.length} distances but ${crr.length} ${names ? 'surfaces' : 'coefficients'}`);
  }
  if (x.length === 0) throw new RouteFormatError(`${fileName}: surface.distance is empty`);
  return names ? { distance_m: x, crr, names } : { distance_m: x, crr };
}

function parseGrade(grade: unknown, fileName: string): GradeTable {
  if (typeof grade !== 'object' || grade === null) throw new RouteFormatError(`${fileName}: "grade" is missing`);
  const g = grade as Record<string, unknown>;
  const unit = field<string>(g, 'distance_unit', 'string', `${fileName}: grade`);
  const scale = DISTANCE_UNITS[unit];
  if (scale === undefined) {
    throw new RouteFormatError(`${fileName}: grade.distance_unit "${unit}" is not one of ${Object.keys(DISTANCE_UNITS).join(', ')}`);
  }
  return {
    distance_m: numberArray(g.distance, `${fileName}: grade.distance`).map((d) => d * scale),
    angle_rad: numberArray(g.angle_rad, `${fileName}: grade.angle_rad`),
  };
}

/** Parses the text of a route file; bad JSON becomes a RouteFormatError too. */
export function parseRouteText(text: string, fileName: string): Route {
  let json: unknown;
  try {
    json = JSON.parse(text);
  } catch (e) {
    throw new RouteFormatError(`${fileName}: not valid JSON (${(e as Error).message})`);
  }
  return parseRoute(json, fileName);
}
