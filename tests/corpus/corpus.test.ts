/**
 * The route corpus (generators.ts) through the whole route job the page's Worker
 * runs (src/sim/worker/routeJob.ts): import, elevations, grade, merging, profile,
 * thinning. From 1 m to 20 000 km and from 2 to 1 000 000 points.
 *
 * Time is not asserted here: the 2 s target (issue 11) lives in the benchmarks,
 * bench/importStages.ts (each stage's CPU time, then this corpus file by file through
 * the same job, each flagged if over 2 s) and bench/routeScaling.ts (the curve),
 * because CPU time inflates with contention on a shared runner while the code does no
 * more work (a run at 3 002 ms against a 3 000 ms bound failed CI once). What this test
 * guards is the shape: a quadratic step at a million points takes hours, so the
 * per-file timeout (HANG_GUARD_MS) catches it, and the log line prints the CPU time
 * for the record.
 */
import { describe, expect, it } from 'vitest';
import { flatElevation } from '../../src/sim/elevation/applyElevations.ts';
import { MAX_GRID_NODES } from '../../src/sim/elevation/gradeFromElevation.ts';
import { MAX_PROFILE_POINTS } from '../../src/sim/gradeProfile.ts';
import { IMPORT_GRADE_TOLERANCE_RAD } from '../../src/sim/routeImport/gradeTable.ts';
import { MAX_VIEW_POINTS } from '../../src/sim/routeImport/thinRoute.ts';
import { xmldomParser } from '../../src/sim/routeImport/xmldomParser.ts';
import { checkGradeTable } from '../../src/sim/routes.ts';
import { runRouteJob, type JobContext } from '../../src/sim/worker/routeJob.ts';
import { CORPUS, corpusPoints, corpusText, type CorpusSpec } from './generators.ts';

const HANG_GUARD_MS = 60_000;
const ctx: JobContext = { xml: xmldomParser, progress() {}, fillElevation: async (route) => ({ route: flatElevation(route), notes: ['flat'] }) };
const fileName = (spec: CorpusSpec) => `corpus.${spec.format === 'geojson' ? 'geojson' : spec.format ?? 'gpx'}`;

async function check(spec: CorpusSpec): Promise<void> {
  const text = corpusText(spec);
  const before = process.cpuUsage();
  const wall0 = performance.now();
  const road = await runRouteJob({ kind: 'import', fileName: fileName(spec), text, window_m: 200 }, ctx);
  const used = process.cpuUsage(before);
  const cpu_ms = (used.user + used.system) / 1000;
  console.log(`${spec.name}: ${cpu_ms.toFixed(0)} ms CPU (${(performance.now() - wall0).toFixed(0)} ms wall), ${road.grade.distance_m.length} grade rows`);

  // The length in closed form: along the equator haversine is R·Δλ, which the generator laid out.
  expect(road.pointCount).toBe(spec.points);
  expect(Math.abs(road.length_m! - spec.length_m)).toBeLessThanOrEqual(1e-6 * spec.length_m + 1e-6);
  // Bounded whatever the file: 100 rows a km (a node every 10 m) and MAX_GRID_NODES in all, plus the ends.
  checkGradeTable(road.grade, spec.name);
  expect(road.grade.distance_m.length).toBeLessThanOrEqual(Math.min(spec.length_m / 10 + 3, MAX_GRID_NODES + 2));
  expect(road.profile.distance_m.length).toBeLessThanOrEqual(MAX_PROFILE_POINTS);
  expect(road.geometry.length).toBeLessThanOrEqual(MAX_VIEW_POINTS);
  expect(road.geo!.points.length).toBe(road.geometry.length);
  for (const v of [...road.grade.angle_rad, ...road.profile.elevation_m, ...road.profile.grade_pct]) expect(Number.isFinite(v)).toBe(true);
  // The profile ends where the file does, up to the smoothing of the ends (a few metres
  // of a ±20 m sinusoid) and the merge tolerance over the route's length.
  const end_m = spec.noElevation ? 0 : corpusPoints(spec).elevation_m[spec.points - 1];
  expect(Math.abs(road.profile.elevation_m.at(-1)! - end_m)).toBeLessThanOrEqual(25 + IMPORT_GRADE_TOLERANCE_RAD * spec.length_m);
}

describe('the route corpus, 1 m to 20 000 km, 2 to 1 000 000 points, comments and CDATA included', () => {
  for (const spec of CORPUS) it(spec.name, () => check(spec), HANG_GUARD_MS);
});
