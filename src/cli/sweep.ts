/**
 * npm run --silent sim -- sweep ...: a sweep on worker threads (src/sim/sweep/nodePool.ts),
 * streamed as JSONL, or a table or CSV at the end; `sweep merge` puts shards back together.
 * Exit codes: 0 done (failed points are results: each says why, and stderr counts them),
 * 2 bad input, 1 failure, 130 interrupted (the points finished so far are printed).
 */
import { readFileSync } from 'node:fs';
import { UsageError } from './cliArgs.ts';
import { sweepSpecProblem } from '../sim/sweep/valueCheck.ts';
import { LIBRARY_ROUTES } from '../sim/routeLibrary.ts';
import { parseSweepArgs, SWEEP_USAGE, type SweepArgs } from './sweepArgs.ts';
import { CUTOFF_FLAG_FIELD } from '../sim/plausibility.ts';
import { cutoffChargeLeftText } from '../sim/sweep/cutoffCount.ts';
import { noRegenText } from '../sim/sweep/noRegenCount.ts';
import { startSweep } from '../sim/sweep/nodePool.ts';
import { planSweep } from '../sim/sweep/plan.ts';
import { sweepRouteIds } from '../sim/sweep/roads.ts';
import { loadRoadFile } from '../sim/node/loadRoad.ts';
import type { SweepOutcome, SweepProgress, SweepRoads, SweepSpec } from '../sim/sweep/types.ts';
import { isRouteFilePath } from './sweepArgs.ts';

function readText(path: string): string {
  try {
    return readFileSync(path, 'utf8');
  } catch (e) {
    throw new UsageError(`${path}: cannot read (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`);
  }
}

const METRICS = ['distance_mi', 'time_s', 'energy_wh', 'wh_per_mi', 'regenerated_wh', 'final_voltage_v', 'stop_reason'] as const;

function csvCell(v: unknown): string {
  const s = v === null || v === undefined ? '' : String(v);
  return /[",\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

function inputNames(outcomes: SweepOutcome[]): string[] {
  const names: string[] = [];
  for (const o of outcomes) for (const k of Object.keys(o.inputs)) if (!names.includes(k)) names.push(k);
  return names;
}

function printCsv(outcomes: SweepOutcome[]): void {
  const names = inputNames(outcomes);
  const lines = [['index', ...names, 'ok', ...METRICS, 'error'].join(',')];
  for (const o of outcomes) {
    const m = o.ok ? o.metrics : undefined;
    lines.push([o.index, ...names.map((n) => o.inputs[n]), o.ok, ...METRICS.map((k) => m?.[k]), o.ok ? '' : o.error].map(csvCell).join(','));
  }
  process.stdout.write(`${lines.join('\n')}\n`);
}

function printTable(outcomes: SweepOutcome[]): void {
  const names = inputNames(outcomes);
  const head = ['#', ...names, 'mi', 'min', 'Wh', 'Wh/mi', 'regen Wh', 'end V', 'stop'];
  const rows = outcomes.map((o) => {
    const inputs = names.map((n) => String(o.inputs[n] ?? ''));
    if (!o.ok) return [String(o.index), ...inputs, `failed: ${o.error}`];
    const m = o.metrics;
    return [
      String(o.index), ...inputs, m.distance_mi.toFixed(3), (m.time_s / 60).toFixed(1), m.energy_wh.toFixed(2),
      m.wh_per_mi === null ? '—' : m.wh_per_mi.toFixed(2), m.regenerated_wh.toFixed(3), m.final_voltage_v.toFixed(2),
      // The cut-off with charge left: this range is the cut-off's (the JSONL's plausibility_flags say by how much).
      m.stop_reason + (o.plausibility_flags?.some((f) => f.field === CUTOFF_FLAG_FIELD) ? ' ⚠ charge left' : ''),
    ];
  });
  const widths = head.map((h, k) => Math.max(h.length, ...rows.map((r) => (k < r.length - 1 || r.length === head.length ? (r[k] ?? '').length : 0))));
  const line = (r: string[]) => r.map((c, k) => (k === r.length - 1 ? c : c.padEnd(widths[k]))).join('  ');
  process.stdout.write(`${[line(head), ...rows.map(line)].join('\n')}\n`);
}

function progressLine(p: SweepProgress): string {
  const eta = p.eta_s === null ? '' : `, about ${p.eta_s < 90 ? `${p.eta_s.toFixed(0)} s` : `${(p.eta_s / 60).toFixed(1)} min`} left`;
  return `sweep: ${p.done}/${p.total} points${p.failed ? ` (${p.failed} failed)` : ''}, ${p.elapsed_s.toFixed(1)} s${eta}`;
}

/** The shards' lines checked against the plan: every point once, with the inputs the plan gives it. */
function merge(args: SweepArgs): number {
  const plan = planSweep(args.spec);
  const seen = new Map<number, { where: string; line: string }>();
  for (const file of args.merge!) {
    readText(file)
      .split('\n')
      .forEach((line, k) => {
        if (line.trim() === '') return;
        const where = `${file}:${k + 1}`;
        let o: SweepOutcome;
        try {
          o = JSON.parse(line) as SweepOutcome;
        } catch {
          throw new UsageError(`${where}: not a JSON line`);
        }
        const p = Number.isInteger(o?.index) ? plan[o.index] : undefined;
        if (!p) throw new UsageError(`${where}: index ${JSON.stringify(o?.index)} is not a point of this sweep (0 to ${plan.length - 1})`);
        if (JSON.stringify(o.inputs) !== JSON.stringify(p.inputs)) {
          throw new UsageError(`${where}: point ${o.index} has inputs ${JSON.stringify(o.inputs)}, the plan ${JSON.stringify(p.inputs)} (a different sweep?)`);
        }
        if (seen.has(o.index)) throw new UsageError(`${where}: point ${o.index} again (first in ${seen.get(o.index)!.where})`);
        seen.set(o.index, { where, line });
      });
  }
  const missing = plan.filter((p) => !seen.has(p.index)).map((p) => p.index);
  if (missing.length) {
    const list = missing.slice(0, 10).join(', ') + (missing.length > 10 ? `, … (${missing.length} in all)` : '');
    throw new UsageError(`sweep merge: points missing: ${list}`);
  }
  const out = [...seen.entries()].sort((a, b) => a[0] - b[0]).map(([, v]) => v.line);
  process.stdout.write(`${out.join('\n')}\n`);
  return 0;
}

/**
 * The route files a sweep names (--route FILE, or a route axis of files) read here once, as
 * `sim --route FILE` reads them (GPX, GeoJSON, KML or route JSON; no elevations: flat, with a
 * note), and handed to every worker; the spec keeps the path as the route's name, so shards
 * and merge plan the same points.
 */
function routeFileRoads(spec: SweepSpec): { roads: SweepRoads; notes: string[] } {
  const library = new Set<string>(LIBRARY_ROUTES.map((r) => r.id));
  const roads: SweepRoads = {};
  const notes: string[] = [];
  for (const id of sweepRouteIds(spec)) {
    if (library.has(id) || !isRouteFilePath(id)) continue;
    const loaded = loadRoadFile(id);
    roads[id] = { road: loaded.road, route: loaded.route };
    notes.push(...loaded.notes.map((n) => (n.startsWith(id) ? n : `${id}: ${n}`)));
  }
  return { roads, notes };
}

export async function sweepMain(argv: string[]): Promise<number> {
  const args = parseSweepArgs(argv, readText);
  if (args === 'help') {
    process.stdout.write(SWEEP_USAGE);
    return 0;
  }
  if (args.printSpec) {
    process.stdout.write(`${JSON.stringify(args.spec, null, 2)}\n`);
    return 0;
  }
  if (args.merge) return merge(args);
  const files = routeFileRoads(args.spec);
  // Every value checked before any point runs: a typo is one message, not a failure a point.
  const problem = sweepSpecProblem(args.spec, [...LIBRARY_ROUTES.map((r) => r.id), ...Object.keys(files.roads)]);
  if (problem) throw new UsageError(`sweep: ${problem}`);
  for (const note of files.notes) process.stderr.write(`sim: note: ${note}\n`);
  const tty = process.stderr.isTTY;
  let lastShown = 0;
  const handle = startSweep(args.spec, {
    roads: files.roads,
    ...(args.workers !== undefined ? { workers: args.workers } : {}),
    ...(args.shard ? { shard: args.shard } : {}),
    onResult: (o) => {
      if (args.jsonl) process.stdout.write(`${JSON.stringify(o)}\n`);
    },
    onProgress: (p) => {
      const now = performance.now();
      if (tty && (now - lastShown > 200 || p.done === p.total)) {
        lastShown = now;
        process.stderr.write(`\r${progressLine(p)}\x1b[K`);
      }
    },
  });
  let interrupted = false;
  const onSigint = () => {
    interrupted = true;
    handle.cancel();
  };
  process.once('SIGINT', onSigint);
  const outcomes = await handle.done;
  process.off('SIGINT', onSigint);
  if (tty) process.stderr.write('\n');
  if (args.csv) printCsv(outcomes);
  else if (!args.jsonl) printTable(outcomes);
  const failed = outcomes.filter((o) => !o.ok).length;
  if (failed) process.stderr.write(`sweep: ${failed} of ${outcomes.length} points failed (each says why)\n`);
  const cutoff = cutoffChargeLeftText(outcomes);
  if (cutoff) process.stderr.write(`sweep: ${cutoff}\n`);
  const noRegen = noRegenText(outcomes);
  if (noRegen) process.stderr.write(`sweep: ${noRegen}\n`);
  if (interrupted) {
    process.stderr.write(`sweep: interrupted after ${outcomes.length} points\n`);
    return 130;
  }
  return 0;
}
