/**
 * From the raw coordinates of any importer to a checked GeoRoute: at least two
 * points, latitudes in [−90, 90]°, longitudes in [−180, 180]°, distances by
 * haversine (geodesy.ts), and one elevation policy for every format:
 *
 * - no usable elevation at all → needsElevation, no elevation_m on any point;
 * - some missing, NaN or implausible (outside [MIN_ELEVATION_M, MAX_ELEVATION_M]) →
 *   linear interpolation in distance between the nearest usable neighbours (the
 *   ends take the nearest usable value), with a warning that counts them;
 * - elevations that change faster than a road can (STEEP_JUMP_GRADE over STEEP_JUMP_SPAN_M or
 *   more) are kept, but a warning counts the places and names the steepest: the grade window
 *   smooths them into a gentler profile that no longer passes through the file's heights, and
 *   without the warning a file of noise, or of feet read as metres, would ride as a plausible hill.
 */
import { cumulativeDistance_m } from './geodesy.ts';
import { NEEDS_ELEVATION_WARNING, RouteImportError, type GeoFormat, type GeoPoint, type GeoRoute } from './geoRoute.ts';

/** Lower than the Dead Sea shore, higher than any road: outside is a broken value, not a place. */
export const MIN_ELEVATION_M = -500;
export const MAX_ELEVATION_M = 9000;
/** Steeper than the steepest streets (Ffordd Pen Llech and Baldwin Street, about 37 %). */
export const STEEP_JUMP_GRADE = 0.5;
/** Over at least this horizontal distance: nearer points' GPS noise is the grade window's to smooth. */
export const STEEP_JUMP_SPAN_M = 20;
/** Far above a day's GPS track at 1 Hz (86 400) and the 200 000-point benchmark. */
export const DEFAULT_MAX_POINTS = 1_000_000;

/** Plain arrays from the GeoJSON and KML readers, typed arrays from the GPX reader. */
export type Coordinates = number[] | Float64Array;

export interface RawTrack {
  lat_deg: Coordinates;
  lon_deg: Coordinates;
  /** NaN where the file has no usable elevation. */
  elevation_m: Coordinates;
}

export interface RouteMeta {
  name: string;
  source: string;
  licence: string;
  format: GeoFormat;
  /** Prefix of every message: the file name. */
  where: string;
  warnings: string[];
  maxPoints?: number;
}

const usable = (h: number): boolean => Number.isFinite(h) && h >= MIN_ELEVATION_M && h <= MAX_ELEVATION_M;

/**
 * A checked route as columns, before any GeoPoint is made: what a route job grades and
 * thins (routeJob.ts), so a 1 000 000-point file never becomes a million objects (each
 * of a GeoPoint's four numbers is a heap object of its own in V8; making and moving
 * them cost a sixth of the whole job). routeOfTrack makes the GeoRoute.
 */
export interface RouteTrack {
  name: string;
  source: string;
  licence: string;
  format: GeoFormat;
  lat_deg: Coordinates;
  lon_deg: Coordinates;
  /** Undefined when no point has one (the route needs elevation). */
  elevation_m: Coordinates | undefined;
  distance_m: Float64Array;
  warnings: string[];
}

export function buildRoute(raw: RawTrack, meta: RouteMeta): GeoRoute {
  return routeOfTrack(checkTrack(raw, meta));
}

/** Every check and repair of buildRoute, without making the points. */
export function checkTrack(raw: RawTrack, meta: RouteMeta): RouteTrack {
  const { where } = meta;
  const n = raw.lat_deg.length;
  const maxPoints = meta.maxPoints ?? DEFAULT_MAX_POINTS;
  if (n === 0) throw new RouteImportError(`${where}: the file holds no points`);
  if (n === 1) throw new RouteImportError(`${where}: the file holds only one point; a route needs at least two`);
  if (n > maxPoints) throw new RouteImportError(`${where}: ${n} points is more than the limit of ${maxPoints}`);
  const { lat_deg, lon_deg } = raw;
  for (let k = 0; k < n; k++) {
    const lat = lat_deg[k];
    const lon = lon_deg[k];
    if (!(Math.abs(lat) <= 90) || !(Math.abs(lon) <= 180)) {
      throw new RouteImportError(`${where}: point ${k + 1} has latitude ${lat}°, longitude ${lon}°, outside ±90°/±180°`);
    }
  }
  const distance_m = cumulativeDistance_m(lat_deg, lon_deg);
  if (distance_m[n - 1] === 0) throw new RouteImportError(`${where}: all ${n} points are at the same place`);

  const warnings = [...meta.warnings];
  const elevation_m = fillElevations(raw.elevation_m, distance_m, warnings);
  if (!elevation_m) warnings.push(NEEDS_ELEVATION_WARNING);
  else {
    const jump = steepJumpWarning(elevation_m, distance_m);
    if (jump) warnings.push(jump);
  }
  return { name: meta.name, source: meta.source, licence: meta.licence, format: meta.format, lat_deg, lon_deg, elevation_m, distance_m, warnings };
}

/** The GeoRoute of a track: every point, or those at the given indices (increasing), with the track's warnings and more. */
export function routeOfTrack(track: RouteTrack, indices?: ArrayLike<number>, moreWarnings: string[] = []): GeoRoute {
  const { lat_deg, lon_deg, elevation_m, distance_m } = track;
  const n = indices ? indices.length : lat_deg.length;
  // One loop per shape, so each allocation site makes objects of one shape.
  const points: GeoPoint[] = new Array(n);
  if (elevation_m) {
    for (let j = 0; j < n; j++) {
      const k = indices ? indices[j] : j;
      points[j] = { lat_deg: lat_deg[k], lon_deg: lon_deg[k], elevation_m: elevation_m[k], distance_m: distance_m[k] };
    }
  } else {
    for (let j = 0; j < n; j++) {
      const k = indices ? indices[j] : j;
      points[j] = { lat_deg: lat_deg[k], lon_deg: lon_deg[k], distance_m: distance_m[k] };
    }
  }
  return {
    name: track.name,
    source: track.source,
    licence: track.licence,
    format: track.format,
    points,
    needsElevation: !elevation_m,
    warnings: moreWarnings.length ? [...track.warnings, ...moreWarnings] : track.warnings,
  };
}

/** A GeoRoute's columns again (O(n)): elevation_m undefined unless every point has one. */
export function trackOfRoute(route: GeoRoute): RouteTrack {
  const n = route.points.length;
  const lat_deg = new Float64Array(n);
  const lon_deg = new Float64Array(n);
  const distance_m = new Float64Array(n);
  let elevation_m: Float64Array | undefined = route.needsElevation ? undefined : new Float64Array(n);
  for (let k = 0; k < n; k++) {
    const p = route.points[k];
    lat_deg[k] = p.lat_deg;
    lon_deg[k] = p.lon_deg;
    distance_m[k] = p.distance_m;
    if (elevation_m) {
      if (p.elevation_m === undefined) elevation_m = undefined;
      else elevation_m[k] = p.elevation_m;
    }
  }
  return { name: route.name, source: route.source, licence: route.licence, format: route.format, lat_deg, lon_deg, elevation_m, distance_m, warnings: route.warnings };
}

/**
 * From each point, the grade to the first point STEEP_JUMP_SPAN_M or more further on (one pass: that
 * point only moves forward); counts the points it is over STEEP_JUMP_GRADE from, and keeps the steepest.
 */
function steepJumpWarning(h: Coordinates, x: Float64Array): string | undefined {
  const n = h.length;
  let count = 0;
  let worst: { grade: number; dh: number; dx: number; at: number } | undefined;
  let j = 0;
  for (let i = 0; i < n; i++) {
    if (j <= i) j = i + 1;
    while (j < n && x[j] - x[i] < STEEP_JUMP_SPAN_M) j++;
    if (j >= n) break;
    const dx = x[j] - x[i];
    const grade = Math.abs(h[j] - h[i]) / dx;
    if (!(grade > STEEP_JUMP_GRADE)) continue;
    count++;
    if (!worst || grade > worst.grade) worst = { grade, dh: h[j] - h[i], dx, at: x[i] };
  }
  if (!worst) return undefined;
  const sign = worst.dh > 0 ? '+' : '−';
  return (
    `from ${count} of ${n} points the elevation changes faster than ${STEEP_JUMP_GRADE * 100} % grade over the next ${STEEP_JUMP_SPAN_M} m or more ` +
    `(the steepest: ${sign}${Math.abs(worst.dh).toFixed(1)} m over ${worst.dx.toFixed(1)} m, ${(worst.at / 1000).toFixed(2)} km in): no road is that steep, ` +
    'so the file\'s elevations are likely noisy or not in metres; the ride smooths them over the grade window, and its profile does not pass through them'
  );
}

/** The elevations with gaps interpolated, or undefined when there is nothing to interpolate from. */
function fillElevations(h: Coordinates, x: Float64Array, warnings: string[]): Coordinates | undefined {
  const n = h.length;
  let bad = 0;
  for (let k = 0; k < n; k++) if (!usable(h[k])) bad++;
  if (bad === n) return undefined;
  if (bad === 0) return h;
  const out = h.slice();
  let prev = -1; // index of the last usable elevation
  for (let k = 0; k <= n; k++) {
    if (k < n && !usable(h[k])) continue;
    for (let j = prev + 1; j < k; j++) {
      if (prev < 0) out[j] = h[k];
      else if (k === n) out[j] = h[prev];
      else {
        const span = x[k] - x[prev];
        const t = span > 0 ? (x[j] - x[prev]) / span : 0;
        out[j] = h[prev] + t * (h[k] - h[prev]);
      }
    }
    prev = k;
  }
  warnings.push(
    `${bad} of ${n} points had a missing, non-numeric or implausible elevation (outside ${MIN_ELEVATION_M}…${MAX_ELEVATION_M} m); interpolated along the route`,
  );
  return out;
}
