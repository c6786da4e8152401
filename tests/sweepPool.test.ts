/**
 * The pool's scheduling (src/sim/sweep/pool.ts) with in-process workers that run the real batch
 * session (real rides of thesis scenario 3), plus two kinds of bad worker: one that hangs on a
 * point and one that dies on a point, to check timeouts, crashes, cancel and streaming.
 */
import { describe, expect, it } from 'vitest';
import { nodeRoads } from '../src/sim/sweep/nodePool.ts';
import { planSweep } from '../src/sim/sweep/plan.ts';
import { runPool, type WorkerFactory } from '../src/sim/sweep/pool.ts';
import { runSweepPoint } from '../src/sim/sweep/runPoint.ts';
import type { SweepOutcome, SweepProgress, SweepSpec } from '../src/sim/sweep/types.ts';
import { BatchSession, type BatchCommand } from '../src/sim/worker/batchSession.ts';
import { core } from './helpers.ts';

const HANG_KG = 66.6;
const CRASH_KG = 77.7;

const spec = (masses: number[], timeout_ms?: number): SweepSpec => ({
  version: 1,
  base: { scenario: 'thesis-s3-regen' },
  sampling: { kind: 'grid', axes: [{ name: 'rider_mass_kg', values: masses }, { name: 'strategy', values: ['off', 'always'] }] },
  ...(timeout_ms ? { timeout_ms } : {}),
});

interface Fleet {
  factory: WorkerFactory;
  started: number;
  terminated: number;
  jobMessages: number[];
}

/** Workers in this thread: each job message runs a tick later, point by point, as a Worker would. */
function fleet(opts: { failStart?: boolean } = {}): Fleet {
  const f: Fleet = { started: 0, terminated: 0, jobMessages: [], factory: undefined as unknown as WorkerFactory };
  f.factory = (onEvent, onCrash) => {
    f.started++;
    const session = new BatchSession(core);
    let dead = false;
    const emit = (out: { events: unknown[] }) => out.events.forEach((e) => !dead && onEvent(e as never));
    return {
      post(msg: BatchCommand) {
        setTimeout(() => {
          if (dead) return;
          if (opts.failStart) return onCrash('no wasm here');
          if (msg.type === 'init') return session.handle(msg, emit);
          f.jobMessages.push(msg.points.length);
          for (const p of msg.points) {
            if (dead) return;
            if (p.inputs.rider_mass_kg === HANG_KG) return; // never answers again
            if (p.inputs.rider_mass_kg === CRASH_KG) {
              dead = true;
              return onCrash('boom');
            }
            session.handle({ type: 'jobs', points: [p] }, (out) => emit({ events: out.events.filter((e) => e.type === 'outcome') }));
          }
          emit({ events: [{ type: 'idle' }] });
        }, 0);
      },
      terminate() {
        if (!dead) f.terminated++;
        dead = true;
      },
    };
  };
  return f;
}

const masses = Array.from({ length: 12 }, (_, k) => 55 + 4 * k);

describe('sweep pool', () => {
  it('streams every outcome once, with progress and a time-left estimate, and they equal single runs bit for bit', async () => {
    const s = spec(masses);
    const points = planSweep(s);
    const roads = nodeRoads(s);
    const f = fleet();
    const results: SweepOutcome[] = [];
    const progress: SweepProgress[] = [];
    const out = await runPool(s, points, Promise.resolve(roads), f.factory, { workers: 3, onResult: (o) => results.push(o), onProgress: (p) => progress.push(p) }).done;
    expect(out.map((o) => o.index)).toEqual(points.map((p) => p.index));
    expect(results.map((o) => o.index).sort((a, b) => a - b)).toEqual(points.map((p) => p.index));
    expect(progress.map((p) => p.done)).toEqual(points.map((_, k) => k + 1));
    expect(progress.every((p) => p.total === points.length && p.failed === 0 && p.eta_s !== null && p.eta_s >= 0)).toBe(true);
    expect(progress.at(-1)!.eta_s).toBe(0);
    // A reused plant in the worker (PlantCache) rides as a fresh one does.
    expect(JSON.parse(JSON.stringify(out))).toEqual(JSON.parse(JSON.stringify(points.map((p) => runSweepPoint(core, s, p, roads)))));
    expect(f.started).toBe(3);
    // Fast rides go out in chunks, never more than a fair share of what is left.
    expect(Math.max(...f.jobMessages)).toBeGreaterThan(1);
    expect(Math.max(...f.jobMessages)).toBeLessThanOrEqual(Math.ceil(points.length / 3));
  });

  it('a job that hangs times out: its point fails with the reason, its worker is replaced, the rest still run', async () => {
    const s = spec([60, HANG_KG, 70, 80], 300);
    const points = planSweep(s);
    const f = fleet();
    const out = await runPool(s, points, Promise.resolve(nodeRoads(s)), f.factory, { workers: 1 }).done;
    expect(out).toHaveLength(points.length);
    const bad = out.filter((o) => !o.ok);
    expect(bad.map((o) => o.inputs)).toEqual([{ rider_mass_kg: HANG_KG, strategy: 'off' }, { rider_mass_kg: HANG_KG, strategy: 'always' }]);
    for (const o of bad) expect(o.ok ? '' : o.error).toBe('timed out after 300 ms');
    expect(out.filter((o) => o.ok)).toHaveLength(points.length - 2);
    expect(f.started).toBe(3); // the first and two replacements
  });

  it('a worker that dies fails the point it was on and a new one carries on', async () => {
    const s = spec([60, CRASH_KG, 70]);
    const points = planSweep(s);
    const f = fleet();
    const out = await runPool(s, points, Promise.resolve(nodeRoads(s)), f.factory, { workers: 2 }).done;
    expect(out).toHaveLength(points.length);
    const bad = out.filter((o) => !o.ok);
    expect(bad).toHaveLength(2);
    for (const o of bad) expect(o.ok ? '' : o.error).toBe('worker crashed: boom');
  });

  it('a worker that cannot start fails the sweep with the reason', async () => {
    const s = spec([60, 70]);
    await expect(runPool(s, planSweep(s), Promise.resolve(nodeRoads(s)), fleet({ failStart: true }).factory, { workers: 2 }).done).rejects.toThrow(
      'sweep worker could not start: no wasm here',
    );
  });

  it('cancel terminates every worker at once; done holds what had finished and nothing is reported after', async () => {
    const s = spec(Array.from({ length: 40 }, (_, k) => 50 + k));
    const f = fleet();
    let after = 0;
    let cancelled = false;
    const seen: number[] = [];
    const handle = runPool(s, planSweep(s), Promise.resolve(nodeRoads(s)), f.factory, {
      workers: 2,
      onResult: (o) => {
        if (cancelled) after++;
        seen.push(o.index);
        if (seen.length === 3) {
          cancelled = true;
          handle.cancel();
        }
      },
    });
    const out = await handle.done;
    expect(out.map((o) => o.index)).toEqual([...seen].sort((a, b) => a - b));
    expect(out.length).toBeLessThan(80);
    expect(after).toBe(0);
    expect(f.terminated).toBe(2);
    handle.cancel(); // idempotent
  });

  it('an empty shard is done at once', async () => {
    const s = spec([60]);
    expect(await runPool(s, [], Promise.resolve({}), fleet().factory, { workers: 2 }).done).toEqual([]);
  });
});
