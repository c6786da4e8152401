/**
 * The sweep engine end to end in Node: worker threads, the sweep CLI, and the issue's must-show
 * "sweep results equal single runs": a random subset of a sweep's points, each run by the CLI's
 * single run (`sim --json`) with the same inputs, must give the same summary bit for bit (JSON
 * keeps every double exactly); and the shards of --shard i/n, merged, must be the whole sweep.
 */
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { singleRunArgs } from '../src/cli/sweepArgs.ts';
import { ROUTES_DIR } from '../src/sim/node/routeFiles.ts';
import { nodeRoads, startSweep } from '../src/sim/sweep/nodePool.ts';
import { planSweep } from '../src/sim/sweep/plan.ts';
import { runSweepPoint } from '../src/sim/sweep/runPoint.ts';
import type { SweepOutcome, SweepSpec } from '../src/sim/sweep/types.ts';
import { core, seeded } from './helpers.ts';

const root = fileURLToPath(new URL('..', import.meta.url));
const tsx = `${root}node_modules/.bin/tsx`;
const dir = mkdtempSync(join(tmpdir(), 'ebike-sweep-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

function sim(...args: string[]): Promise<{ code: number; out: string; err: string }> {
  return new Promise((resolve) => {
    execFile(tsx, [`${root}src/cli/sim.ts`, ...args], { cwd: root, encoding: 'utf8', maxBuffer: 64 << 20 }, (error, out, err) => {
      resolve({ code: error ? Number(error.code) : 0, out, err });
    });
  });
}
const jsonl = (text: string): SweepOutcome[] =>
  text
    .split('\n')
    .filter((l) => l.trim() !== '')
    .map((l) => JSON.parse(l) as SweepOutcome)
    .sort((a, b) => a.index - b.index);

const RULE = 'grade < -1% and speed > 8 mph -> regen 6 A\nstopping -> regen\nelse -> no regen\n';
const ruleFile = join(dir, 'downhill.rule');
writeFileSync(ruleFile, RULE);

/** Road model on test drive 1: masses × strategies (in the plant, keypad and a custom rule, sampled) × presets, at the bench's tolerance. */
const ROAD_ARGS = [
  '--route', 'reconstructed-test-drive-1',
  '--param', 'rider-mass-kg=60,95',
  '--param', `strategy=off,always,stops,descent:2,speed-limit:14,keypad:2/4.5,rule:${ruleFile}`,
  '--param', 'preset=prototype,dd-500w-48v-regen',
  '--set', 'rider-speed-limit-mps=7',
  // The sweep bench's tolerance (bench/sweepBench.ts): a base setting like any other, so the single run gets it too.
  '--set', 'rtol=3e-5',
  '--set', 'atol-scale=3e-5',
];
/** Thesis scenario 3 on the thesis model: gear × strategy × model. */
const S3_ARGS = ['--scenario', 'thesis-s3-regen', '--param', 'gear=1.2:4.6:1.7', '--param', 'strategy=off,always,descent', '--param', 'model=thesis,corrected'];

describe('sweep engine (Node)', () => {
  it('the CLI sweep streams JSONL, and every point of a random subset equals the CLI single run bit for bit', async () => {
    for (const args of [ROAD_ARGS, S3_ARGS]) {
      const specRun = await sim('sweep', ...args, '--print-spec');
      expect(specRun.code).toBe(0);
      const spec = JSON.parse(specRun.out) as SweepSpec;
      const swept = await sim('sweep', ...args, '--jsonl', '--workers', '2');
      expect(swept.code, swept.err).toBe(0);
      const outcomes = jsonl(swept.out);
      const plan = planSweep(spec);
      expect(outcomes.map((o) => o.index)).toEqual(plan.map((p) => p.index));
      expect(outcomes.every((o) => o.ok)).toBe(true);
      const rnd = seeded(args.length);
      const subset = [...new Set(Array.from({ length: 4 }, () => Math.floor(rnd() * plan.length)))];
      await Promise.all(
        subset.map(async (k) => {
          const single = await sim(...singleRunArgs(spec, plan[k], ROUTES_DIR), '--json');
          expect(single.code, single.err).toBe(0);
          const { scenario: _s, strategy: _t, stop_reason_text: _r, plausibility_flags: flags, summary_notes: _n, ...summary } = JSON.parse(single.out);
          const o = outcomes[k];
          expect(o.ok && o.summary).toEqual(summary);
          // The point carries the single run's flags (a cut-off with charge left among them).
          expect(o.ok && o.plausibility_flags).toEqual(flags);
        }),
      );
    }
  }, 600_000);

  it('the shards of --shard i/n together are the whole sweep, and merge checks them against the plan', async () => {
    const whole = await sim('sweep', ...S3_ARGS, '--jsonl', '--workers', '1');
    expect(whole.code).toBe(0);
    const files = await Promise.all(
      [1, 2, 3].map(async (i) => {
        const r = await sim('sweep', ...S3_ARGS, '--jsonl', '--workers', '1', '--shard', `${i}/3`);
        expect(r.code).toBe(0);
        const indices = jsonl(r.out).map((o) => o.index);
        expect(indices.every((x) => x % 3 === i - 1)).toBe(true);
        const f = join(dir, `s3-${i}.jsonl`);
        writeFileSync(f, r.out);
        return f;
      }),
    );
    const merged = await sim('sweep', 'merge', ...S3_ARGS, ...files);
    expect(merged.code, merged.err).toBe(0);
    expect(jsonl(merged.out)).toEqual(jsonl(whole.out));
    // In index order, one line a point.
    expect(merged.out.trim().split('\n').map((l) => JSON.parse(l).index)).toEqual(jsonl(whole.out).map((o) => o.index));
    const missing = await sim('sweep', 'merge', ...S3_ARGS, files[0], files[2]);
    expect(missing.code).toBe(2);
    expect(missing.err).toMatch(/points missing: 1, 4, 7/);
    const twice = await sim('sweep', 'merge', ...S3_ARGS, files[0], files[0], files[1], files[2]);
    expect(twice.err).toMatch(/point 0 again \(first in .*s3-1\.jsonl:1\)/);
    const other = await sim('sweep', 'merge', '--scenario', 'thesis-s3-regen', '--param', 'gear=1.2:4.6:1.7', '--param', 'strategy=off,always,stops', '--param', 'model=thesis,corrected', ...files);
    expect(other.code).toBe(2);
    expect(other.err).toMatch(/has inputs .* the plan .* \(a different sweep\?\)/);
  }, 600_000);

  it('sweeps a route file (GPX with and without elevations, as sim --route reads it): each point is the single run bit for bit, a route axis mixes files and library ids', async () => {
    // Two hills 10 m high over 2.2 km (up to about 6 %, nothing to walk): elevations that change the energy.
    const pts = Array.from({ length: 101 }, (_, k) => [41.5 + k * 0.0002, -81.6, 200 + 5 * Math.sin((k / 100) * 4 * Math.PI)]);
    const gpx = (ele: boolean) =>
      `<?xml version="1.0"?><gpx version="1.1" xmlns="http://www.topografix.com/GPX/1/1"><trk><name>two hills</name><trkseg>${pts
        .map(([lat, lon, h]) => `<trkpt lat="${lat}" lon="${lon}">${ele ? `<ele>${h}</ele>` : ''}</trkpt>`)
        .join('')}</trkseg></trk></gpx>`;
    const hills = join(dir, 'hills.gpx');
    const flat = join(dir, 'flat.gpx');
    writeFileSync(hills, gpx(true));
    writeFileSync(flat, gpx(false));
    const args = ['--route', hills, '--param', 'rider-mass-kg=60,95'];
    const spec = JSON.parse((await sim('sweep', ...args, '--print-spec')).out) as SweepSpec;
    expect(spec.base.route).toBe(hills);
    const swept = await sim('sweep', ...args, '--jsonl', '--workers', '1');
    expect(swept.code, swept.err).toBe(0);
    const outcomes = jsonl(swept.out);
    expect(outcomes).toHaveLength(2);
    for (const [k, p] of planSweep(spec).entries()) {
      const single = await sim(...singleRunArgs(spec, p, ROUTES_DIR), '--json');
      expect(single.code, single.err).toBe(0);
      const { scenario: _s, strategy: _t, stop_reason_text: _r, plausibility_flags: _f, summary_notes: _n, ...summary } = JSON.parse(single.out);
      expect(outcomes[k].ok && outcomes[k].summary).toEqual(summary);
    }
    // The whole route is ridden (its haversine length, about 2.2 km), and the heavier rider needs more energy on the hills.
    const [light, heavy] = outcomes.map((o) => (o.ok ? o.metrics : undefined)!);
    expect(light.stop_reason).toBe('distance');
    expect(light.distance_mi * 1609.344).toBeGreaterThan(2200);
    expect(heavy.energy_wh).toBeGreaterThan(light.energy_wh);
    for (const o of outcomes) expect(o.ok && o.summary.road?.walks.count).toBe(0);

    // A route axis of a file without elevations (flat, with the single run's note) and a library route.
    const mixed = await sim('sweep', '--param', `route=${flat},thesis-s1-flat`, '--param', 'rider-mass-kg=70', '--jsonl', '--workers', '1');
    expect(mixed.code, mixed.err).toBe(0);
    expect(mixed.err).toContain(`sim: note: ${flat}: no point has an elevation, so the route is taken as flat`);
    const [onFile, onLibrary] = jsonl(mixed.out);
    expect(onFile.ok && onFile.summary.route).toMatchObject({ name: 'two hills' });
    expect(onLibrary.ok && onLibrary.summary.route).toMatchObject({ id: 'thesis-s1-flat' });

    // Battery against regeneration on the hills, no speed limit, no stop signs: the rider never brakes, so
    // the two rows are alike, and the sweep says why beside them (src/sim/sweep/noRegenCount.ts).
    const modes = await sim('sweep', '--route', hills, '--param', 'mode=battery,regen', '--jsonl', '--workers', '1');
    expect(modes.code, modes.err).toBe(0);
    expect(modes.err).toContain('sweep: 1 of 1 rides in regeneration mode regenerated nothing (the first: regeneration acts when braking, and this rider never braked');
    expect(jsonl(modes.out).map((o) => o.ok && o.metrics.regenerated_wh)).toEqual([0, 0]);

    // A file that is not there, or not a route, is named as it is, exit 2, and nothing runs.
    const missing = await sim('sweep', '--route', join(dir, 'nope.gpx'), '--param', 'rider-mass-kg=60,95', '--jsonl');
    expect(missing.code).toBe(2);
    expect(missing.out).toBe('');
    expect(missing.err).toBe(`sim: ${join(dir, 'nope.gpx')}: cannot read (ENOENT)\n`);
    const broken = join(dir, 'broken.gpx');
    writeFileSync(broken, gpx(true).slice(0, 400));
    const bad = await sim('sweep', '--route', broken, '--param', 'rider-mass-kg=60,95', '--jsonl');
    expect(bad.code).toBe(2);
    expect(bad.err).toMatch(/^sim: .*broken\.gpx: not well-formed XML at line 1/);
  }, 300_000);

  it('the CLI refuses a bad value before any point runs, naming its parameter and position (exit 2, no output)', async () => {
    const bad = await sim('sweep', '--route', 'reconstructed-test-drive-1', '--param', 'rider-mass-kg=70,abc,80', '--jsonl');
    expect(bad.code).toBe(2);
    expect(bad.out).toBe('');
    expect(bad.err).toMatch(/^sim: sweep: rider_mass_kg: value 2 of 3 \(abc\): rider_mass_kg: "abc" is not a number\n/);
    const far = await sim('sweep', '--scenario', 'thesis-s3', '--param', 'gear=1.2,9');
    expect(far.code).toBe(2);
    expect(far.err).toMatch(/^sim: sweep: gear_ratio: value 2 of 2 \(9\): gear_ratio: 9 is outside the allowed range 1\.2 to 4\.6\n/);
  }, 120_000);

  it('worker threads give what runSweepPoint gives in this thread, and bad points fail with their reason without stopping the sweep', async () => {
    const spec: SweepSpec = {
      version: 1,
      base: { scenario: 'thesis-s3-regen' },
      sampling: {
        kind: 'grid',
        axes: [
          { name: 'gear_ratio', values: [1.4, 9, 2.2] },
          { name: 'strategy', values: ['always', 'sometimes', 'rule:missing'] },
          { name: 'preset', values: ['prototype'] },
        ],
      },
    };
    const streamed: number[] = [];
    const out = await startSweep({ ...spec, sampling: { kind: 'grid', axes: spec.sampling.kind === 'grid' ? spec.sampling.axes.slice(0, 2) : [] } }, {
      workers: 2,
      onResult: (o) => streamed.push(o.index),
    }).done;
    expect(streamed.sort((a, b) => a - b)).toEqual(out.map((o) => o.index));
    const byKey = Object.fromEntries(out.map((o) => [`${o.inputs.gear_ratio} ${o.inputs.strategy}`, o]));
    expect(byKey['1.4 always'].ok).toBe(true);
    expect(byKey['2.2 always'].ok).toBe(true);
    expect(byKey['9 always']).toMatchObject({ ok: false, field: 'gear_ratio', error: 'gear_ratio: 9 is outside the allowed range 1.2 to 4.6' });
    expect(byKey['1.4 sometimes']).toMatchObject({ ok: false, field: 'strategy', error: expect.stringMatching(/"sometimes" is not one of off, always/) });
    expect(byKey['1.4 rule:missing']).toMatchObject({ ok: false, field: 'strategy', error: expect.stringMatching(/no rule named "missing"/) });
    const roads = nodeRoads(spec);
    const local = planSweep({ ...spec, sampling: { kind: 'grid', axes: spec.sampling.kind === 'grid' ? spec.sampling.axes.slice(0, 2) : [] } }).map((p) =>
      runSweepPoint(core, spec, p, roads),
    );
    expect(JSON.parse(JSON.stringify(out))).toEqual(JSON.parse(JSON.stringify(local)));
    // A preset on the thesis model is refused by name.
    const withPreset = runSweepPoint(core, spec, planSweep(spec)[0], roads);
    expect(withPreset).toMatchObject({ ok: false, field: 'preset', error: 'preset: presets are bikes for the road model, not thesis' });
  }, 120_000);

  it('cancel stops the worker threads: done settles within 200 ms with the points finished so far', async () => {
    const spec: SweepSpec = {
      version: 1,
      base: { route: 'reconstructed-test-drive-1' },
      sampling: { kind: 'grid', axes: [{ name: 'rider_mass_kg', values: Array.from({ length: 60 }, (_, k) => 50 + k) }] },
    };
    let cancelledAt = 0;
    const handle = startSweep(spec, {
      workers: 2,
      onResult: () => {
        if (cancelledAt) return;
        cancelledAt = performance.now();
        handle.cancel();
      },
    });
    const out = await handle.done;
    expect(performance.now() - cancelledAt).toBeLessThan(200);
    expect(out.length).toBeGreaterThanOrEqual(1);
    expect(out.length).toBeLessThan(60);
  }, 120_000);
});

describe('the Node pool starts its workers from a bundle', () => {
  it('builds the worker as one module whose manifest names its inputs with their current size and time, and reuses it', async () => {
    const { nodeWorkerBundle } = await import('../src/sim/sweep/nodeWorkerBundle.ts');
    const url = await nodeWorkerBundle();
    expect(url).toBeDefined();
    const bundle = fileURLToPath(url!);
    expect(statSync(bundle).size).toBeGreaterThan(10_000);
    const manifest = JSON.parse(readFileSync(join(dirname(bundle), 'manifest.json'), 'utf8')) as Record<string, string>;
    expect(Object.keys(manifest)).toEqual(expect.arrayContaining(['src/sim/sweep/nodeWorker.ts', 'src/sim/worker/batchSession.ts', 'src/sim/sweep/runPoint.ts']));
    for (const [path, stamp] of Object.entries(manifest)) {
      const s = statSync(join(root, path));
      expect(stamp, path).toBe(`${s.size}:${s.mtimeMs}`);
    }
    // Plain JavaScript: nothing in it needs tsx's loader.
    const text = readFileSync(bundle, 'utf8');
    expect(text).not.toMatch(/from ["']tsx/);
  });
});

describe('a strategy is planned once per spec', () => {
  it('every point gets the same ride and the same refusal as with a spec of its own', () => {
    const spec: SweepSpec = {
      version: 1,
      base: { route: 'reconstructed-test-drive-1', model: 'road', settings: { rtol: 1e-4, atol_scale: 1e-4, max_distance_m: 3000 } },
      rules: { down: 'grade < -1% -> regen 5 A\nelse -> no regen' },
      sampling: {
        kind: 'grid',
        axes: [
          { name: 'strategy', values: ['nope', 'descent:2', 'rule:down', 'rule:missing', 'descent:2', 'nope', 'rule:down'] },
          { name: 'model', values: ['road', 'thesis'] },
        ],
      },
    };
    const roads = nodeRoads(spec);
    const points = planSweep(spec);
    const shared = points.map((p) => runSweepPoint(core, spec, p, roads));
    const alone = points.map((p) => runSweepPoint(core, structuredClone(spec), p, roads));
    expect(shared).toEqual(alone);
    const byStrategy = (s: string, model: string) => shared.filter((o) => o.inputs.strategy === s && o.inputs.model === model);
    for (const model of ['road', 'thesis']) {
      const [a, b] = byStrategy('nope', model);
      expect(a.ok || b.ok).toBe(false);
      expect(!a.ok && a.field).toBe('strategy');
      expect(!a.ok && !b.ok && a.error === b.error && /"nope" is not one of/.test(a.error)).toBe(true);
      const [m] = byStrategy('rule:missing', model);
      expect(!m.ok && m.error).toMatch(/no rule named "missing"/);
      // The same strategy twice: the same ride (the shared plan was not changed by the first).
      const [d1, d2] = byStrategy('descent:2', model);
      const [r1, r2] = byStrategy('rule:down', model);
      expect(d1.ok && d2.ok && r1.ok && r2.ok).toBe(true);
      expect(d1.ok && d2.ok && d1.summary).toEqual(d2.ok && d2.summary);
      expect(r1.ok && r2.ok && r1.summary).toEqual(r2.ok && r2.summary);
    }
  });
});
