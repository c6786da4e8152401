/**
 * Route files (public/routes/*.json, format "ebike-route/1"): a grade-by-distance
 * table with its source and licence. Parsing never throws anything but a
 * RouteFormatError whose message names the file and the field.
 *
 * Optional "points": [[lat_deg, lon_deg, elevation_m], …], the route's geometry.
 * A file with points and no "grade" gets its grade table from the elevations
 * (docs/elevation.md; window "grade_window_m", default 200 m); a file with both
 * keeps its grade table as written.
 */
import { DEFAULT_GRADE_WINDOW_M, gradeFromElevation } from './elevation/gradeFromElevation.ts';
import type { GeoPoint } from './routeImport/geoRoute.ts';
import { cumulativeDistance_m } from './routeImport/geodesy.ts';
import { M_PER_FOOT, M_PER_MILE } from './units.ts';

export interface GradeTable {
  distance_m: number[];
  angle_rad: number[];
}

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
}

export class RouteFormatError extends Error {
  override name = 'RouteFormatError';
}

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
  if (points) route.points = points;
  return route;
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
