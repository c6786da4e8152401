/**
 * CPU time (process.cpuUsage, user + system) of a GPX route job, in two parts:
 *
 * 1. the whole route job (src/sim/worker/routeJob.ts, as tests/corpus/corpus.test.ts
 *    runs it: every corpus file once, in order, in a fresh process) for every corpus
 *    file, each flagged if over the 2 s target of issue 11, and for the large files the
 *    ratio of the job to saxes alone reading the same text (saxes is the floor of any
 *    strict reading; the ratio moves far less with the machine's load than the
 *    milliseconds do);
 * 2. each stage, for one file of the route corpus (1 000 000 points over 20 000 km by
 *    default).
 *
 * The machine running it may be loaded, so wall time says little; the load average is
 * printed with the table. Not a test: nothing fails.
 * Run: npx tsx bench/importStages.ts [points] [length_km] (for part 2; part 1 always covers the corpus).
 */
import { SaxesParser } from 'saxes';
import { spawnSync } from 'node:child_process';
import { availableParallelism, loadavg } from 'node:os';
import { CORPUS, corpusText, type CorpusSpec } from '../tests/corpus/generators.ts';
import { flatElevation } from '../src/sim/elevation/applyElevations.ts';
import { gradeProfile } from '../src/sim/gradeProfile.ts';
import { checkTrack, routeOfTrack } from '../src/sim/routeImport/buildRoute.ts';
import { readGpx } from '../src/sim/routeImport/gpxRead.ts';
import { trackGradeTable } from '../src/sim/routeImport/gradeTable.ts';
import { importRoute } from '../src/sim/routeImport/importRoute.ts';
import { joinLines } from '../src/sim/routeImport/lines.ts';
import { thinTrack } from '../src/sim/routeImport/thinRoute.ts';
import { readXml } from '../src/sim/routeImport/xmlReader.ts';
import { xmldomParser } from '../src/sim/routeImport/xmldomParser.ts';
import { runRouteJob, type JobContext } from '../src/sim/worker/routeJob.ts';
import type { GeoRoute } from '../src/sim/routeImport/geoRoute.ts';

function cpu<T>(label: string, run: () => T): T {
  const before = process.cpuUsage();
  const out = run();
  const used = process.cpuUsage(before);
  console.log(`${label.padEnd(44)} ${((used.user + used.system) / 1000).toFixed(0).padStart(6)} ms CPU`);
  return out;
}

async function main(): Promise<void> {
  await corpusJobs();
  const points = Number(process.argv[2] ?? 1_000_000);
  const length_m = Number(process.argv[3] ?? 20_000) * 1000;
  const spec = { ...(CORPUS.find((s) => s.points === points) ?? CORPUS[CORPUS.length - 1]), points, length_m, name: 'stages' };
  const text = corpusText(spec);
  const bytes = new TextEncoder().encode(text);
  console.log(`\nstages of one GPX of ${points} points over ${length_m / 1000} km, ${(text.length / 1e6).toFixed(1)} MB`);
  cpu('decode (TextDecoder, UTF-8)', () => new TextDecoder('utf-8', { fatal: true }).decode(bytes));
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
  // Plain saxes last: beside readXml's subclass it makes saxes's shared methods polymorphic (see saxesAlone_ms).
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
}

const TARGET_MS = 2000;
const cpuMs = (before: NodeJS.CpuUsage): number => {
  const used = process.cpuUsage(before);
  return (used.user + used.system) / 1000;
};
const fileName = (spec: CorpusSpec) => `corpus.${spec.format === 'geojson' ? 'geojson' : spec.format ?? 'gpx'}`;

/**
 * saxes alone (a plain SaxesParser, no handlers) reading text, in a process of its own:
 * beside readXml's subclass in this one, saxes's shared methods see two object shapes and
 * its time doubled (2.6-2.8 s against 0.8-1.2 s alone), which said nothing about the job.
 */
function saxesAlone_ms(text: string): number {
  const script = `const { SaxesParser } = require('saxes'); const text = require('node:fs').readFileSync(0, 'utf8');
    const b = process.cpuUsage(); new SaxesParser({ position: false }).write(text).close(); const u = process.cpuUsage(b);
    process.stdout.write(String((u.user + u.system) / 1000));`;
  const out = spawnSync(process.execPath, ['-e', script], { input: text, encoding: 'utf8', maxBuffer: 1 << 20 });
  if (out.status !== 0) throw new Error(`saxes alone failed: ${out.stderr}`);
  return Number(out.stdout);
}

/**
 * Part 1: every corpus file once through the whole job, in the corpus test's order (each
 * after the files before it), then saxes alone on the large files, each in a process of
 * its own (saxesAlone_ms).
 */
async function corpusJobs(): Promise<void> {
  const ctx: JobContext = { xml: xmldomParser, progress() {}, fillElevation: async (route) => ({ route: flatElevation(route), notes: ['flat'] }) };
  const load = loadavg().map((l) => l.toFixed(1)).join(' ');
  const jobs: { spec: CorpusSpec; job_ms: number }[] = [];
  for (const spec of CORPUS) {
    const text = corpusText(spec);
    const before = process.cpuUsage();
    await runRouteJob({ kind: 'import', fileName: fileName(spec), text, window_m: 200 }, ctx);
    jobs.push({ spec, job_ms: cpuMs(before) });
  }
  console.log(`whole route job per corpus file (CPU ms, one run each; load average ${load} at the start on ${availableParallelism()} cores)`);
  console.log(`${'file'.padEnd(52)}${'job'.padStart(8)}${'saxes'.padStart(8)}${'ratio'.padStart(7)}`);
  let worst = 0;
  let over = 0;
  for (const { spec, job_ms } of jobs) {
    // saxes alone on the same text, for the large XML files: the job's floor.
    const saxes_ms = spec.points >= 100_000 && spec.format !== 'geojson' ? saxesAlone_ms(corpusText(spec)) : undefined;
    worst = Math.max(worst, job_ms);
    if (job_ms > TARGET_MS) over++;
    const ratio = saxes_ms === undefined ? '' : (job_ms / saxes_ms).toFixed(2);
    console.log(
      `${spec.name.padEnd(52)}${job_ms.toFixed(0).padStart(8)}${(saxes_ms === undefined ? '' : saxes_ms.toFixed(0)).padStart(8)}${ratio.padStart(7)}${job_ms > TARGET_MS ? `  OVER the ${TARGET_MS} ms target` : ''}`,
    );
  }
  console.log(`worst file: ${worst.toFixed(0)} ms CPU; ${over === 0 ? `none over ${TARGET_MS} ms` : `${over} over ${TARGET_MS} ms`}; load average now ${loadavg().map((l) => l.toFixed(1)).join(' ')}`);
}

void main();
