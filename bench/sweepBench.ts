/**
 * npm run bench (its own file) — the sweep engine's speed (issue 10): 10,000 runs,
 * rider mass × gear × strategy × preset (25 × 25 × 4 × 4) of reconstructed test drive 1 on
 * the road model, on the pool, in Node (worker_threads) and in headless Chromium (module
 * Workers); targets under 5 s and under 8 s on this 2-core machine. Also the same count on
 * thesis scenario 3 (the stand-in until the road model is fast enough), and each
 * ride's cost single-threaded. Not a test: nothing fails. One JSON line at the end.
 *
 * SWEEP_BENCH_SCALE=0.1 runs a tenth of every count (a quick look); SWEEP_BENCH_BROWSER=0 skips Chromium.
 */
import { existsSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { loadEbikeNode } from '../src/sim/node/loadWasm.ts';
import { nodeRoads, startSweep } from '../src/sim/sweep/nodePool.ts';
import { planSweep } from '../src/sim/sweep/plan.ts';
import { runSweepPoint } from '../src/sim/sweep/runPoint.ts';
import type { SweepOutcome, SweepSpec } from '../src/sim/sweep/types.ts';
import { PRESET_IDS } from '../src/sim/presets.ts';

const SCALE = Number(process.env.SWEEP_BENCH_SCALE ?? 1);
const BROWSER = process.env.SWEEP_BENCH_BROWSER !== '0';
const CHROMIUM = '/usr/bin/chromium';
const SINGLE_RUNS = Math.max(20, Math.round(200 * SCALE));

const span = (lo: number, hi: number, n: number) => Array.from({ length: n }, (_, k) => Number((lo + ((hi - lo) * k) / (n - 1)).toPrecision(12)));
const side = Math.max(2, Math.round(25 * Math.sqrt(SCALE)));

/** Road model, test drive 1: mass × gear × strategy × preset. Built-in strategies run in the plant. */
const ROAD_SPEC: SweepSpec = {
  version: 1,
  base: { route: 'reconstructed-test-drive-1', model: 'road' },
  sampling: {
    kind: 'grid',
    axes: [
      { name: 'rider_mass_kg', values: span(50, 122, side) },
      { name: 'gear_ratio', values: span(1.2, 4.6, side) },
      { name: 'strategy', values: ['off', 'always', 'descent', 'stops'] },
      { name: 'preset', values: [...PRESET_IDS] },
    ],
  },
};
/** Thesis scenario 3 (thesis model): mass × gear × strategy × model, the same count. */
const S3_SPEC: SweepSpec = {
  version: 1,
  base: { scenario: 'thesis-s3-regen' },
  sampling: {
    kind: 'grid',
    axes: [
      { name: 'rider_mass_kg', values: span(50, 122, 2 * side) },
      { name: 'gear_ratio', values: span(1.2, 4.6, side) },
      { name: 'strategy', values: ['off', 'always'] },
      { name: 'model', values: ['thesis', 'corrected'] },
    ],
  },
};

function singleThreaded(spec: SweepSpec): { us: number; steps: number } {
  const core = loadEbikeNode();
  const roads = nodeRoads(spec);
  const points = planSweep(spec);
  const stride = Math.max(1, Math.floor(points.length / SINGLE_RUNS));
  const sample = points.filter((_, k) => k % stride === 0).slice(0, SINGLE_RUNS);
  for (const p of sample.slice(0, 10)) runSweepPoint(core, spec, p, roads); // warm-up
  let steps = 0;
  const t0 = performance.now();
  for (const p of sample) {
    const o = runSweepPoint(core, spec, p, roads);
    if (o.ok) steps += o.summary.steps;
  }
  return { us: ((performance.now() - t0) * 1000) / sample.length, steps: steps / sample.length };
}

async function nodeSweep(spec: SweepSpec): Promise<{ s: number; runs: number; failed: number; workers: number }> {
  const workers = availableParallelism();
  const t0 = performance.now();
  const out: SweepOutcome[] = await startSweep(spec, { workers }).done;
  return { s: (performance.now() - t0) / 1000, runs: out.length, failed: out.filter((o) => !o.ok).length, workers };
}

async function browserSweep(specs: SweepSpec[]): Promise<{ s: number; runs: number; failed: number; workers: number }[]> {
  const { chromium } = await import('playwright-core');
  const { createServer } = await import('vite');
  const root = new URL('..', import.meta.url).pathname;
  const server = await createServer({ root, logLevel: 'error', server: { host: '127.0.0.1', port: 0, hmr: false } });
  await server.listen();
  const address = server.httpServer!.address() as { port: number };
  const base = `http://127.0.0.1:${address.port}`;
  const browser = await chromium.launch({ executablePath: CHROMIUM, args: ['--headless', '--no-sandbox', '--disable-gpu'] });
  try {
    const page = await browser.newPage();
    await page.goto(`${base}/routes/thesis-s3.json`);
    const results = [];
    for (const spec of specs) {
      // Warm the dev server's transforms and the wasm cache with a tiny sweep first.
      const warm = { ...spec, sampling: { kind: 'grid' as const, axes: [{ name: 'rider_mass_kg', values: [70, 80] }] } };
      results.push(
        await page.evaluate(
          async ({ spec, warm }) => {
            const url = '/src/sim/sweep/browserPool.ts';
            const mod = (await import(/* @vite-ignore */ url)) as typeof import('../src/sim/sweep/browserPool.ts');
            await mod.startSweep(warm).done;
            const t0 = performance.now();
            const out = await mod.startSweep(spec).done;
            return { s: (performance.now() - t0) / 1000, runs: out.length, failed: out.filter((o: { ok: boolean }) => !o.ok).length, workers: navigator.hardwareConcurrency };
          },
          { spec, warm },
        ),
      );
    }
    return results;
  } finally {
    await browser.close();
    await server.close();
  }
}

const roadSingle = singleThreaded(ROAD_SPEC);
const s3Single = singleThreaded(S3_SPEC);
const roadNode = await nodeSweep(ROAD_SPEC);
const s3Node = await nodeSweep(S3_SPEC);
const browser = BROWSER && existsSync(CHROMIUM) ? await browserSweep([ROAD_SPEC, S3_SPEC]) : undefined;

const fmt = (r: { s: number; runs: number; failed: number; workers: number }) =>
  `${r.s.toFixed(2)} s for ${r.runs} runs (${r.failed} failed), ${r.workers} workers, ${((r.s * 1e6) / r.runs).toFixed(0)} µs/run wall`;
const rows: [string, string][] = [
  ['road, test drive 1, single-threaded (wasm, Node)', `${roadSingle.us.toFixed(0)} µs/run, ${roadSingle.steps.toFixed(0)} steps/run`],
  ['road, test drive 1, mass×gear×strategy×preset, Node pool (target < 5 s at 10k)', fmt(roadNode)],
  ...(browser ? [['road, same sweep, Chromium pool (target < 8 s at 10k)', fmt(browser[0])] as [string, string]] : []),
  ['thesis scenario 3, single-threaded', `${s3Single.us.toFixed(0)} µs/run, ${s3Single.steps.toFixed(0)} steps/run`],
  ['thesis scenario 3, mass×gear×strategy×model, Node pool', fmt(s3Node)],
  ...(browser ? [['thesis scenario 3, same sweep, Chromium pool', fmt(browser[1])] as [string, string]] : []),
];
const width = Math.max(...rows.map(([k]) => k.length));
console.log('sweep engine (noisy: a shared 2-core machine; compare ratios within one run)');
for (const [k, v] of rows) console.log(`${k.padEnd(width)}  ${v}`);
console.log(
  JSON.stringify({
    scale: SCALE,
    road_single_us: roadSingle.us,
    road_node_s: roadNode.s,
    road_runs: roadNode.runs,
    road_browser_s: browser?.[0].s ?? null,
    s3_single_us: s3Single.us,
    s3_node_s: s3Node.s,
    s3_runs: s3Node.runs,
    s3_browser_s: browser?.[1].s ?? null,
    workers: roadNode.workers,
  }),
);
