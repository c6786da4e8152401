/**
 * The route job reads an imported file as columns (buildRoute.ts, RouteTrack) and makes
 * GeoPoints only for the thinned route it returns. That must change nothing: for every
 * format and for files above and below the thinning limit, runRouteJob gives, to the
 * last bit, what the GeoRoute path gives (importRoute, routeGradeTable, gradeProfile,
 * thinRoute, as the job did before). And cumulativeDistance_m, which computes each
 * point's cosine once, is the running sum of haversine_m to the last bit.
 */
import { describe, expect, it } from 'vitest';
import { flatElevation } from '../src/sim/elevation/applyElevations.ts';
import { gradeProfile } from '../src/sim/gradeProfile.ts';
import { routeOfTrack, trackOfRoute } from '../src/sim/routeImport/buildRoute.ts';
import { cumulativeDistance_m, haversine_m } from '../src/sim/routeImport/geodesy.ts';
import { routeGradeTable } from '../src/sim/routeImport/gradeTable.ts';
import { importRoute, importTrack } from '../src/sim/routeImport/importRoute.ts';
import { thinRoute } from '../src/sim/routeImport/thinRoute.ts';
import { runRouteJob, type JobContext } from '../src/sim/worker/routeJob.ts';
import { corpusText, type CorpusSpec } from './corpus/generators.ts';

const ctx: JobContext = { xml: undefined as never, progress() {}, fillElevation: async (route) => ({ route: flatElevation(route), notes: ['flat'] }) };

/** The job as it was before the columns: every step on the GeoRoute. */
function byGeoRoute(text: string, fileName: string, window_m: number) {
  let route = importRoute(text, { fileName });
  const notes = [`Imported from ${fileName}.`];
  if (route.needsElevation) {
    route = flatElevation(route);
    notes.push('flat');
  }
  const { grade, warnings } = routeGradeTable(route, { window_m });
  const length_m = route.points[route.points.length - 1].distance_m;
  const profile = gradeProfile(grade, length_m);
  const h0 = route.points[0].elevation_m ?? 0;
  for (let k = 0; k < profile.elevation_m.length; k++) profile.elevation_m[k] += h0;
  const geo = thinRoute(route);
  const geometry = geo.points.map((p) => ({ lat_deg: p.lat_deg, lon_deg: p.lon_deg, distance_m: p.distance_m }));
  return { name: route.name, grade, length_m, profile, geometry, notes: [...notes, ...geo.warnings, ...warnings], geo, pointCount: route.points.length };
}

const specs: CorpusSpec[] = [
  { name: 'GPX above the thinning limit', points: 20_500, length_m: 40_000, comments: 1000, cdata: true },
  { name: 'GPX below it', points: 500, length_m: 5_000 },
  { name: 'GPX without elevations', points: 20_100, length_m: 40_000, noElevation: true },
  { name: 'GeoJSON', points: 20_200, length_m: 40_000, format: 'geojson' },
  { name: 'KML', points: 3_000, length_m: 30_000, format: 'kml', comments: 100 },
];

describe('the route job on columns', () => {
  for (const spec of specs) {
    it(`gives what the GeoRoute path gives: ${spec.name}`, async () => {
      const text = corpusText(spec);
      const fileName = `columns.${spec.format ?? 'gpx'}`;
      const road = await runRouteJob({ kind: 'import', fileName, text, window_m: 200 }, ctx);
      expect(road).toStrictEqual(byGeoRoute(text, fileName, 200));
    });
  }

  it('routeOfTrack and trackOfRoute are inverse, and importRoute is routeOfTrack(importTrack)', () => {
    const text = corpusText(specs[0]);
    const route = importRoute(text, { fileName: 'a.gpx' });
    expect(routeOfTrack(importTrack(text, { fileName: 'a.gpx' }))).toStrictEqual(route);
    expect(routeOfTrack(trackOfRoute(route))).toStrictEqual(route);
  });
});

describe('cumulativeDistance_m', () => {
  it('is the running sum of haversine_m to the last bit, near and far, at every latitude', () => {
    let s = 12345;
    const u = () => (s = (Math.imul(s, 1664525) + 1013904223) >>> 0) / 2 ** 32;
    const differ: number[] = [];
    for (let t = 0; t < 100; t++) {
      const n = 1000;
      const lat = new Float64Array(n);
      const lon = new Float64Array(n);
      for (let k = 0; k < n; k++) {
        lat[k] = t % 2 ? (u() - 0.5) * 180 : 41.5 + u() * 1e-3 - t * 0.9;
        lon[k] = t % 2 ? (u() - 0.5) * 360 : -81.6 + u() * 1e-3;
      }
      const d = cumulativeDistance_m(lat, lon);
      let sum = 0;
      for (let k = 1; k < n; k++) {
        sum += haversine_m(lat[k - 1], lon[k - 1], lat[k], lon[k]);
        if (!Object.is(sum, d[k])) differ.push(k);
      }
    }
    expect(differ).toEqual([]);
    expect(cumulativeDistance_m([], [])).toEqual(new Float64Array(0));
  });
});
