/**
 * CPU time (process.cpuUsage, user + system) of each stage of a GPX route job, for one
 * file of the route corpus: the machine running it may be loaded, so wall time says
 * little. Run: npx tsx bench/importStages.ts [points] [length_km].
 */
import { SaxesParser } from 'saxes';
import { CORPUS, corpusText } from '../tests/corpus/generators.ts';
import { flatElevation } from '../src/sim/elevation/applyElevations.ts';
import { gradeProfile } from '../src/sim/gradeProfile.ts';
import { checkTrack, routeOfTrack } from '../src/sim/routeImport/buildRoute.ts';
import { readGpx } from '../src/sim/routeImport/gpxRead.ts';
import { trackGradeTable } from '../src/sim/routeImport/gradeTable.ts';
import { importRoute } from '../src/sim/routeImport/importRoute.ts';
import { joinLines } from '../src/sim/routeImport/lines.ts';
import { thinTrack } from '../src/sim/routeImport/thinRoute.ts';
import { readXml } from '../src/sim/routeImport/xmlReader.ts';
import { runRouteJob } from '../src/sim/worker/routeJob.ts';
import type { GeoRoute } from '../src/sim/routeImport/geoRoute.ts';

function cpu<T>(label: string, run: () => T): T {
  const before = process.cpuUsage();
  const out = run();
  const used = process.cpuUsage(before);
  console.log(`${label.padEnd(44)} ${((used.user + used.system) / 1000).toFixed(0).padStart(6)} ms CPU`);
  return out;
}

async function main(): Promise<void> {
  const points = Number(process.argv[2] ?? 1_000_000);
  const length_m = Number(process.argv[3] ?? 20_000) * 1000;
  const spec = { ...(CORPUS.find((s) => s.points === points) ?? CORPUS[CORPUS.length - 1]), points, length_m, name: 'stages' };
  const text = corpusText(spec);
  const bytes = new TextEncoder().encode(text);
  console.log(`GPX of ${points} points over ${length_m / 1000} km, ${(text.length / 1e6).toFixed(1)} MB`);
  cpu('decode (TextDecoder, UTF-8)', () => new TextDecoder('utf-8', { fatal: true }).decode(bytes));
  cpu('saxes alone, no handlers', () => new SaxesParser({ position: false }).write(text).close());
  cpu('saxes with opentag/closetag/text handlers', () => {
    const p = new SaxesParser({ position: false });
    let n = 0;
    p.on('opentag', () => n++);
    p.on('closetag', () => n++);
    p.on('text', () => n++);
    p.write(text).close();
    return n;
  });
  cpu('readXml (saxes + namespace checks), no-op handler', () => readXml(text, 'x', { open() {}, close() {} }));
  const gpx = cpu('readGpx (GPX events, point arrays)', () => readGpx(text, 'x'));
  const raw = cpu('joinLines', () => joinLines(gpx.tracks, 'segments', []));
  const track = cpu('checkTrack (checks, geodesy; columns)', () =>
    checkTrack(raw, { name: 'x', source: 'x', licence: 'x', format: 'gpx', where: 'x', warnings: [] }),
  );
  const { grade } = cpu('trackGradeTable (resample, smooth, merge)', () => trackGradeTable(track, { window_m: 200 }));
  cpu('gradeProfile', () => gradeProfile(grade, track.distance_m[track.distance_m.length - 1]));
  cpu('thinTrack (GeoPoints of the kept points)', () => thinTrack(track));
  // What the job no longer does (it grades and thins the columns): a GeoPoint for every point.
  cpu('routeOfTrack (every point a GeoPoint; not in the job)', () => routeOfTrack(track));
  cpu('importRoute (all of the import)', () => importRoute(text, { fileName: 'x.gpx' }));
  const ctx = { xml: undefined as never, progress() {}, fillElevation: async (r: GeoRoute) => ({ route: flatElevation(r), notes: [] }) };
  const before = process.cpuUsage();
  await runRouteJob({ kind: 'import', fileName: 'x.gpx', text, window_m: 200 }, ctx);
  const used = process.cpuUsage(before);
  console.log(`${'runRouteJob (the corpus test\'s measure)'.padEnd(44)} ${((used.user + used.system) / 1000).toFixed(0).padStart(6)} ms CPU`);
}

void main();
