/**
 * Everything heavy about a route, as one job: read the file, import it, fill its
 * elevations, derive and merge the grade table, build the profile and thin the
 * geometry. The route Worker (routeWorker.ts) runs these off the page's main thread;
 * Node (tests, bench) calls runRouteJob directly, so both run the same code.
 *
 * Every step is O(points + rows) (docs/route-format.md): import, buildRoute,
 * gradeFromElevation (resample, two moving averages, mergeRows), gradeProfile and
 * thinRoute. What goes back to the page is bounded whatever the file: at most
 * MAX_VIEW_POINTS points, MAX_PROFILE_POINTS profile points and MAX_GRID_NODES + 2
 * grade rows.
 */
import { dragElevation, landingDelta_m, profileAt } from '../elevation/dragElevation.ts';
import { gradeProfile, type ProfilePoints } from '../gradeProfile.ts';
import { buildRoute, routeOfTrack, trackOfRoute, type RouteTrack } from '../routeImport/buildRoute.ts';
import { UNKNOWN_LICENCE, type GeoRoute } from '../routeImport/geoRoute.ts';
import { trackGradeTable } from '../routeImport/gradeTable.ts';
import { importTrack } from '../routeImport/importRoute.ts';
import { decodeRouteFile } from '../routeImport/textEncoding.ts';
import { thinRoute, thinTrack } from '../routeImport/thinRoute.ts';
import type { XmlParse } from '../routeImport/xmlParser.ts';
import { parseRouteText, type GradeTable, type SurfaceTable } from '../routes.ts';

/** A route as the page stores it: [lat_deg, lon_deg, elevation_m or null]. */
export interface PointsRoute {
  name: string;
  points: [number, number, number | null][];
}

/** A route ready for the page: everything it shows and rides, bounded in size. */
export interface PreparedRoad {
  name: string;
  grade: GradeTable;
  /** The route's end, where the ride stops; undefined for the thesis's open-ended profiles. */
  length_m?: number;
  profile: ProfilePoints;
  /** Map geometry with cumulative distance (thinned); empty for grade-only routes. */
  geometry: { lat_deg: number; lon_deg: number; distance_m: number }[];
  notes: string[];
  /** The geometric route (thinned), for export, edits, re-smoothing and saving. */
  geo?: GeoRoute;
  stops_m?: number[];
  surface?: SurfaceTable;
  /** Points in the file, before thinning (0 for a grade-only route). */
  pointCount: number;
}

export type RouteJob =
  /** A library route file's text (public/routes). */
  | { kind: 'library'; id: string; text?: string; url?: string }
  /** A file the user chose: its text, or the File itself (read in the worker). */
  | { kind: 'import'; fileName: string; text?: string; file?: Blob; window_m: number }
  /** A saved, shared or drawn route. */
  | { kind: 'points'; route: PointsRoute; source: string; notes: string[]; window_m: number }
  /** A geometric route again, e.g. with another smoothing window. */
  | { kind: 'geo'; route: GeoRoute; notes: string[]; window_m: number }
  /** The manual elevation fallback: one profile point dragged by delta_m (dragElevation.ts). */
  | { kind: 'drag'; route: GeoRoute; notes: string[]; window_m: number; left_m: number; at_m: number; right_m: number; delta_m: number; where?: string; elevation_m?: number };

export interface JobContext {
  xml: XmlParse;
  /** Reports the stage now running, for the page's progress line. */
  progress(stage: string): void;
  /** Elevations for a route that has none (the elevation API, or flat with a note). */
  fillElevation(route: GeoRoute): Promise<{ route: GeoRoute; notes: string[] }>;
  /** A library file's text by URL (the worker's fetch). */
  fetchText?(url: string): Promise<string>;
  /** Largest number of points a route may have (the importer's limit by default). */
  maxPoints?: number;
}

/** How far to draw an open-ended profile (the thesis's "then flat for the rest of the ride"). */
const OPEN_PROFILE_MIN_M = 16_000;

export async function runRouteJob(job: RouteJob, ctx: JobContext): Promise<PreparedRoad> {
  switch (job.kind) {
    case 'library':
      return libraryRoad(job, ctx);
    case 'import': {
      ctx.progress('reading the file');
      // The same decoding as the CLI's (textEncoding.ts): a UTF-16 or mis-declared file is decoded or refused alike.
      const text = job.text ?? decodeRouteFile(new Uint8Array(await job.file!.arrayBuffer()), job.fileName);
      ctx.progress(`parsing ${(text.length / 1e6).toFixed(1)} MB`);
      // As columns (buildRoute.ts, RouteTrack): GeoPoints are made only for the thinned route that goes back.
      const track = importTrack(text, { fileName: job.fileName, xml: ctx.xml, ...(ctx.maxPoints ? { maxPoints: ctx.maxPoints } : {}) });
      const notes = [`Imported from ${job.fileName}.`];
      return track.elevation_m ? trackRoad(track, notes, job.window_m, ctx) : geoRoad(routeOfTrack(track), notes, job.window_m, ctx);
    }
    case 'points':
      ctx.progress(`checking ${job.route.points.length} points`);
      return geoRoad(pointsToGeo(job.route, job.source, ctx.maxPoints), job.notes, job.window_m, ctx);
    case 'geo':
      return geoRoad(job.route, job.notes, job.window_m, ctx);
    case 'drag': {
      const drag = (delta_m: number) => geoRoad(dragElevation(job.route, job.left_m, job.at_m, job.right_m, delta_m, job.where), job.notes, job.window_m, ctx);
      const first = await drag(job.delta_m);
      if (job.elevation_m === undefined) return first;
      // The grade smoothing rounds the hat's peak off: scale it so the shown profile reaches the handle.
      const scaled = landingDelta_m(job.delta_m, job.elevation_m, profileAt(first.profile, job.at_m));
      return scaled === job.delta_m ? first : drag(scaled);
    }
  }
}

async function libraryRoad(job: Extract<RouteJob, { kind: 'library' }>, ctx: JobContext): Promise<PreparedRoad> {
  ctx.progress('loading the route file');
  const text = job.text ?? (await ctx.fetchText!(job.url!));
  const route = parseRouteText(text, `${job.id}.json`);
  const lastBreak = route.grade.distance_m[route.grade.distance_m.length - 1] ?? 0;
  const points = route.points ?? [];
  const length_m = route.length_m ?? (points.length ? points[points.length - 1].distance_m : undefined);
  const shown = length_m ?? Math.max(OPEN_PROFILE_MIN_M, lastBreak * 1.25);
  ctx.progress('building the profile');
  const geo: GeoRoute | undefined = route.points
    ? thinRoute({ name: route.name, source: route.source, licence: route.licence, format: 'ebike-route', points: route.points, needsElevation: false, warnings: [] })
    : undefined;
  return {
    name: route.name,
    grade: route.grade,
    length_m,
    profile: gradeProfile(route.grade, shown),
    geometry: geometryOf(geo),
    notes: [route.reconstructed ? `Reconstructed route, not a recorded GPS trace. ${route.source}` : route.source],
    ...(route.stops_m ? { stops_m: route.stops_m } : {}),
    ...(route.surface ? { surface: route.surface } : {}),
    ...(geo ? { geo } : {}),
    pointCount: points.length,
  };
}

const geometryOf = (geo: GeoRoute | undefined): PreparedRoad['geometry'] =>
  (geo?.points ?? []).map((p) => ({ lat_deg: p.lat_deg, lon_deg: p.lon_deg, distance_m: p.distance_m }));

async function geoRoad(imported: GeoRoute, notes: string[], window_m: number, ctx: JobContext): Promise<PreparedRoad> {
  let route = imported;
  const all = [...notes];
  if (route.needsElevation) {
    ctx.progress('fetching elevations');
    const filled = await ctx.fillElevation(route);
    route = filled.route;
    all.push(...filled.notes);
  }
  return trackRoad(trackOfRoute(route), all, window_m, ctx);
}

function trackRoad(track: RouteTrack, notes: string[], window_m: number, ctx: JobContext): PreparedRoad {
  const n = track.distance_m.length;
  ctx.progress(`deriving the grade of ${n} points`);
  const { grade, warnings } = trackGradeTable(track, { window_m });
  const length_m = track.distance_m[n - 1];
  ctx.progress(`building the profile of ${grade.distance_m.length} grade rows`);
  const profile = gradeProfile(grade, length_m);
  const h0 = track.elevation_m?.[0] ?? 0;
  for (let k = 0; k < profile.elevation_m.length; k++) profile.elevation_m[k] += h0;
  const geo = thinTrack(track);
  return {
    name: track.name,
    grade,
    length_m,
    profile,
    geometry: geometryOf(geo),
    // Each once: an edited route brings its first note back with its own warnings.
    notes: [...new Set([...notes, ...geo.warnings, ...warnings])],
    geo,
    pointCount: n,
  };
}

/** A stored route back into a GeoRoute, through the importer's own checks and limits. */
export function pointsToGeo(stored: PointsRoute, source: string, maxPoints?: number): GeoRoute {
  const n = stored.points.length;
  const lat_deg = new Array<number>(n);
  const lon_deg = new Array<number>(n);
  const elevation_m = new Array<number>(n);
  const hasElevation = stored.points.every((p) => p[2] !== null);
  for (let k = 0; k < n; k++) {
    const p = stored.points[k];
    lat_deg[k] = p[0];
    lon_deg[k] = p[1];
    elevation_m[k] = hasElevation ? (p[2] as number) : NaN;
  }
  return buildRoute(
    { lat_deg, lon_deg, elevation_m },
    { name: stored.name, source, licence: UNKNOWN_LICENCE, format: 'geojson', where: source, warnings: [], ...(maxPoints ? { maxPoints } : {}) },
  );
}
