/**
 * npm run bench (its own file) — the sweep engine's speed (issue 10): 10,000 runs,
 * rider mass × gear × strategy × preset (25 × 25 × 4 × 4) of reconstructed test drive 1 on
 * the road model, on the pool, in Node (worker_threads) and in headless Chromium (module
 * Workers); targets under 5 s and under 8 s on this 2-core machine. Also the same count on
 * thesis scenario 3, and each ride's cost single-threaded. Not a test: nothing fails.
 *
 * Tolerance: the road sweep rides at rtol = atol_scale = 3e-5, the road model's own bench
 * tolerance (bench/bench.ts, docs/model.md: end distance ~2e-16, mid-ride 1e-7), given in the
 * spec's base settings, so each point equals `sim --rtol 3e-5 --atol-scale 3e-5 ...` bit for bit.
 * At the plant's default 1e-10 a ride takes ~8× the steps and ~6× the CPU (printed beside it);
 * docs/sweeps.md gives the metrics' errors at each tolerance over the grid.
 *
 * Time: wall time and CPU time. The machine is shared, so wall time counts other processes'
 * turns; CPU time (this process and its worker threads, or Chromium's processes, from /proc)
 * divided by the workers is what an idle machine's wall time would be at best. Each row also
 * gives the load average when it ran. One JSON line at the end.
 *
 * SWEEP_BENCH_SCALE=0.1 runs a tenth of every count (a quick look); SWEEP_BENCH_BROWSER=0 skips Chromium,
 * SWEEP_BENCH_ROAD=0 the road model's sweep.
 */
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { availableParallelism, loadavg } from 'node:os';
import { loadEbikeNode } from '../src/sim/node/loadWasm.ts';
import { nodeRoads, startSweep } from '../src/sim/sweep/nodePool.ts';
import { planSweep } from '../src/sim/sweep/plan.ts';
import { runSweepPoint } from '../src/sim/sweep/runPoint.ts';
import { PlantCache } from '../src/sim/sweep/plantCache.ts';
import type { Plant } from '../src/sim/plant.ts';
import type { PlantSource } from '../src/sim/strategies/index.ts';
import type { SweepOutcome, SweepSpec } from '../src/sim/sweep/types.ts';
import { PRESET_IDS } from '../src/sim/presets.ts';

const SCALE = Number(process.env.SWEEP_BENCH_SCALE ?? 1);
const BROWSER = process.env.SWEEP_BENCH_BROWSER !== '0';
const ROAD = process.env.SWEEP_BENCH_ROAD !== '0';
const CHROMIUM = '/usr/bin/chromium';
const SINGLE_RUNS = Math.max(20, Math.round(200 * SCALE));
/** The road sweep's tolerance (rtol = atol_scale): bench/bench.ts's ROAD_RTOL. */
const ROAD_RTOL = 3e-5;

const span = (lo: number, hi: number, n: number) => Array.from({ length: n }, (_, k) => Number((lo + ((hi - lo) * k) / (n - 1)).toPrecision(12)));
const side = Math.max(2, Math.round(25 * Math.sqrt(SCALE)));

/** Road model, test drive 1: mass × gear × strategy × preset. Built-in strategies run in the plant. */
const ROAD_SPEC: SweepSpec = {
  version: 1,
  base: { route: 'reconstructed-test-drive-1', model: 'road', settings: { rtol: ROAD_RTOL, atol_scale: ROAD_RTOL } },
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
      { name: 'gear_ratio', values: span(1.2, 4.6, 2 * side) },
      { name: 'strategy', values: ['off', 'always'] },
      { name: 'model', values: ['thesis', 'corrected'] },
    ],
  },
};

/** CPU time of this process, every thread (worker threads included), s. */
const cpuNow = () => {
  const c = process.cpuUsage();
  return (c.user + c.system) / 1e6;
};
const load = () => loadavg()[0];

/** One thread, CPU time per ride: the whole job (runSweepPoint) and, on the same plant, the integrator alone. */
function singleThreaded(spec: SweepSpec): { us: number; integrator_us: number; steps: number; events: number; rhs_evals: number } {
  const core = loadEbikeNode();
  const roads = nodeRoads(spec);
  const points = planSweep(spec);
  const stride = Math.max(1, Math.floor(points.length / SINGLE_RUNS));
  const sample = points.filter((_, k) => k % stride === 0).slice(0, SINGLE_RUNS);
  const cache = new PlantCache();
  let last: Plant | undefined;
  const plants: PlantSource = {
    acquire: (...a) => (last = cache.acquire(...a)),
    release: (p) => cache.release(p),
  };
  // Warm-up: the JIT's tiers and the wasm's; with ten rides the first row read ~35 % high,
  // above the same grid at a tighter tolerance measured after it.
  for (let k = 0; k < 3; k++) for (const p of sample.slice(0, 40)) runSweepPoint(core, spec, p, roads, plants);
  let steps = 0;
  let events = 0;
  let rhs = 0;
  let jobs_s = 0;
  let integrator_s = 0;
  for (const p of sample) {
    const t0 = cpuNow();
    const o = runSweepPoint(core, spec, p, roads, plants);
    const t1 = cpuNow();
    if (o.ok) {
      steps += o.summary.steps;
      events += o.summary.events;
      rhs += o.summary.rhs_evals;
    }
    // The same ride again on the plant it left: reset and the adaptive run, nothing else.
    last!.reset();
    const t2 = cpuNow();
    last!.advanceAdaptive();
    integrator_s += cpuNow() - t2;
    jobs_s += t1 - t0;
  }
  const n = sample.length;
  return { us: (jobs_s * 1e6) / n, integrator_us: (integrator_s * 1e6) / n, steps: steps / n, events: events / n, rhs_evals: rhs / n };
}

interface PoolRun {
  s: number;
  cpu_s: number;
  runs: number;
  failed: number;
  workers: number;
  load: number;
}

async function nodeSweep(spec: SweepSpec): Promise<PoolRun> {
  const workers = availableParallelism();
  const l0 = load();
  const c0 = cpuNow();
  const t0 = performance.now();
  const out: SweepOutcome[] = await startSweep(spec, { workers }).done;
  const s = (performance.now() - t0) / 1000;
  return { s, cpu_s: cpuNow() - c0, runs: out.length, failed: out.filter((o) => !o.ok).length, workers, load: (l0 + load()) / 2 };
}

/** CPU time (s) of every process descended from this one: the Chromium that playwright started. */
function childrenCpu_s(): number {
  const parent = new Map<number, number>();
  const ticks = new Map<number, number>();
  for (const d of readdirSync('/proc')) {
    if (!/^\d+$/.test(d)) continue;
    try {
      const stat = readFileSync(`/proc/${d}/stat`, 'utf8');
      const f = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
      parent.set(Number(d), Number(f[1]));
      ticks.set(Number(d), Number(f[11]) + Number(f[12])); // utime + stime
    } catch {
      // gone meanwhile
    }
  }
  const mine = (pid: number): boolean => {
    for (let p = parent.get(pid), n = 0; p !== undefined && n < 64; p = parent.get(p), n++) if (p === process.pid) return true;
    return false;
  };
  let sum = 0;
  for (const [pid, t] of ticks) if (mine(pid)) sum += t;
  return sum / 100; // USER_HZ
}

async function browserSweep(specs: SweepSpec[]): Promise<PoolRun[]> {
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
      const l0 = load();
      const c0 = childrenCpu_s();
      const r = await page.evaluate(
        async ({ spec, warm }) => {
          const url = '/src/sim/sweep/browserPool.ts';
          const mod = (await import(/* @vite-ignore */ url)) as typeof import('../src/sim/sweep/browserPool.ts');
          await mod.startSweep(warm).done;
          const t0 = performance.now();
          const out = await mod.startSweep(spec).done;
          return { s: (performance.now() - t0) / 1000, runs: out.length, failed: out.filter((o: { ok: boolean }) => !o.ok).length, workers: navigator.hardwareConcurrency };
        },
        { spec, warm },
      );
      // The warm-up's two rides are in the CPU time too: under a millisecond each.
      results.push({ ...r, cpu_s: childrenCpu_s() - c0, load: (l0 + load()) / 2 });
    }
    return results;
  } finally {
    await browser.close();
    await server.close();
  }
}

const none: PoolRun = { s: NaN, cpu_s: NaN, runs: 0, failed: 0, workers: 0, load: NaN };
const noSingle = { us: NaN, integrator_us: NaN, steps: NaN, events: NaN, rhs_evals: NaN };
const l0 = load();
const roadSingle = ROAD ? singleThreaded(ROAD_SPEC) : noSingle;
const roadAt = (rtol?: number): SweepSpec => ({ ...ROAD_SPEC, base: { ...ROAD_SPEC.base, settings: rtol === undefined ? {} : { rtol, atol_scale: rtol } } });
const roadSingle1e6 = ROAD ? singleThreaded(roadAt(1e-6)) : noSingle;
const roadSingleDefault = ROAD ? singleThreaded(roadAt()) : noSingle;
const s3Single = singleThreaded(S3_SPEC);
const singleLoad = (l0 + load()) / 2;
const roadNode = ROAD ? await nodeSweep(ROAD_SPEC) : none;
const s3Node = await nodeSweep(S3_SPEC);
const browserRuns = BROWSER && existsSync(CHROMIUM) ? await browserSweep(ROAD ? [ROAD_SPEC, S3_SPEC] : [S3_SPEC]) : undefined;
const browser = browserRuns && (ROAD ? browserRuns : [none, browserRuns[0]]);

// CPU time includes starting the workers (~0.3 s in Node), so a scaled-down run is not a tenth of the whole.
const fmt = (r: PoolRun) =>
  `${r.s.toFixed(2)} s wall, ${r.cpu_s.toFixed(2)} s CPU (${(r.cpu_s / r.workers).toFixed(2)} s a worker) ` +
  `for ${r.runs} runs (${r.failed} failed), ${r.workers} workers, load ${r.load.toFixed(1)}`;
const fmtSingle = (x: typeof roadSingle) =>
  `${x.us.toFixed(0)} µs CPU/run (integrator ${x.integrator_us.toFixed(0)} µs), ${x.steps.toFixed(0)} steps, ${x.events.toFixed(0)} events, ${x.rhs_evals.toFixed(0)} rhs/run`;
const rows: [string, string][] = [
  [`road, test drive 1, one thread, rtol ${ROAD_RTOL} (load ${singleLoad.toFixed(1)})`, fmtSingle(roadSingle)],
  ['road, the same at rtol 1e-6', fmtSingle(roadSingle1e6)],
  ['road, the same at the default rtol 1e-10', fmtSingle(roadSingleDefault)],
  ['road, mass×gear×strategy×preset, Node pool (target < 5 s at 10k)', fmt(roadNode)],
  ...(browser ? [['road, same sweep, Chromium pool (target < 8 s at 10k)', fmt(browser[0])] as [string, string]] : []),
  ['thesis scenario 3, one thread', fmtSingle(s3Single)],
  ['thesis scenario 3, mass×gear×strategy×model, Node pool', fmt(s3Node)],
  ...(browser ? [['thesis scenario 3, same sweep, Chromium pool', fmt(browser[1])] as [string, string]] : []),
];
const width = Math.max(...rows.map(([k]) => k.length));
console.log('sweep engine (a shared 2-core machine: CPU time is the steadier figure; compare within one run)');
for (const [k, v] of rows) console.log(`${k.padEnd(width)}  ${v}`);
console.log(
  JSON.stringify({
    scale: SCALE,
    road_rtol: ROAD_RTOL,
    road_single_us: roadSingle.us,
    road_single_integrator_us: roadSingle.integrator_us,
    road_single_1e6_us: roadSingle1e6.us,
    road_single_default_rtol_us: roadSingleDefault.us,
    road_steps: roadSingle.steps,
    road_node_s: roadNode.s,
    road_node_cpu_s: roadNode.cpu_s,
    road_runs: roadNode.runs,
    road_browser_s: browser?.[0].s ?? null,
    road_browser_cpu_s: browser?.[0].cpu_s ?? null,
    s3_single_us: s3Single.us,
    s3_node_s: s3Node.s,
    s3_node_cpu_s: s3Node.cpu_s,
    s3_runs: s3Node.runs,
    s3_browser_s: browser?.[1].s ?? null,
    s3_browser_cpu_s: browser?.[1].cpu_s ?? null,
    workers: s3Node.workers,
    load: singleLoad,
  }),
);
