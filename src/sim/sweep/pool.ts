/**
 * The pool, environment-neutral: points out to workers in small chunks, outcomes back as they
 * finish, progress with an estimate of the time left, a timeout for each job, cancel.
 *
 * - Chunks: one point to begin with, then as many as take about CHUNK_TARGET_MS at the runs'
 *   mean time (at most MAX_CHUNK, and never more than a fair share of what is left), so a sweep
 *   of 0.3 ms thesis runs is not dominated by messages and a sweep of slow rides stays balanced.
 * - Timeout: a worker that reports nothing for timeout_ms once started is terminated; the point it was on
 *   fails ("timed out"), the rest of its chunk goes back in the queue and a new worker starts.
 *   A worker that crashes is treated the same way. A worker that cannot start (crashes before it
 *   answers init) fails the sweep: `done` rejects.
 * - Cancel terminates every worker at once; `done` resolves with what had finished.
 * - ETA: the mean time per finished point so far × the points left.
 */
import type { BatchCommand, BatchEvent } from '../worker/batchSession.ts';
import type { SweepHandle, SweepOptions, SweepOutcome, SweepPoint, SweepProgress, SweepRoads, SweepSpec } from './types.ts';

export const DEFAULT_TIMEOUT_MS = 30_000;
const CHUNK_TARGET_MS = 25;
const MAX_CHUNK = 64;

export interface PoolWorker {
  post(msg: BatchCommand): void;
  terminate(): void;
}
/** Starts one worker; it reports its events and, if it dies, why. */
export type WorkerFactory = (onEvent: (e: BatchEvent) => void, onCrash: (message: string) => void) => PoolWorker;

interface Slot {
  worker: PoolWorker;
  chunk: SweepPoint[];
  lastProgress_ms: number;
  alive: boolean;
  /** It answered init: a crash from now on is the job's, before it the sweep's. */
  ready: boolean;
}

export interface PoolOptions extends Omit<SweepOptions, 'shard'> {
  workers: number;
  now?: () => number;
}

export function runPool(spec: SweepSpec, points: SweepPoint[], roads: Promise<SweepRoads>, factory: WorkerFactory, opts: PoolOptions): SweepHandle {
  const now = opts.now ?? (() => performance.now());
  const t0 = now();
  const timeout_ms = spec.timeout_ms ?? DEFAULT_TIMEOUT_MS;
  const total = points.length;
  const results: SweepOutcome[] = [];
  const queue = points.slice().reverse(); // pop() takes the next in order
  const slots: Slot[] = [];
  let failed = 0;
  let runMs = 0;
  let runs = 0;
  let finished = false;
  let watchdog: ReturnType<typeof setInterval> | undefined;
  let resolve!: (o: SweepOutcome[]) => void;
  let reject!: (e: Error) => void;
  const done = new Promise<SweepOutcome[]>((res, rej) => {
    resolve = res;
    reject = rej;
  });

  const sorted = () => results.slice().sort((a, b) => a.index - b.index);
  const stopAll = () => {
    finished = true;
    if (watchdog !== undefined) clearInterval(watchdog);
    for (const s of slots) {
      s.alive = false;
      s.worker.terminate();
    }
  };
  const progress = (): SweepProgress => {
    const elapsed_s = (now() - t0) / 1000;
    const n = results.length;
    return { done: n, failed, total, elapsed_s, eta_s: n === 0 ? null : (elapsed_s / n) * (total - n) };
  };
  const record = (o: SweepOutcome) => {
    results.push(o);
    if (!o.ok) failed++;
    opts.onResult?.(o);
    opts.onProgress?.(progress());
    if (results.length === total) {
      stopAll();
      resolve(sorted());
    }
  };

  const chunkSize = () => {
    const mean = runs > 0 ? runMs / runs : Infinity;
    const fair = Math.ceil(queue.length / Math.max(1, slots.length));
    return Math.max(1, Math.min(MAX_CHUNK, fair, Math.floor(CHUNK_TARGET_MS / mean) || 1));
  };
  const dispatch = (slot: Slot) => {
    if (finished || !slot.alive || slot.chunk.length > 0 || queue.length === 0) return;
    const k = chunkSize();
    slot.chunk = queue.splice(Math.max(0, queue.length - k)).reverse();
    slot.lastProgress_ms = now();
    // A copy: the pool crosses points off slot.chunk as outcomes come in.
    slot.worker.post({ type: 'jobs', points: slot.chunk.slice() });
  };
  /** The slot's worker is gone (timeout or crash): its point fails, the rest go back, a new worker starts. */
  const replace = (slot: Slot, reason: string, roadsNow: SweepRoads) => {
    slot.alive = false;
    slot.worker.terminate();
    const [lost, ...rest] = slot.chunk;
    slot.chunk = [];
    for (let k = rest.length - 1; k >= 0; k--) queue.push(rest[k]);
    if (lost) record({ index: lost.index, inputs: lost.inputs, ok: false, error: reason });
    if (!finished) spawn(slots.indexOf(slot), roadsNow);
  };
  const spawn = (at: number, roadsNow: SweepRoads) => {
    const slot: Slot = { worker: undefined as unknown as PoolWorker, chunk: [], lastProgress_ms: now(), alive: true, ready: false };
    slot.worker = factory(
      (e) => {
        if (finished || !slot.alive) return;
        if (e.type === 'ready') {
          slot.ready = true;
          // A job's clock starts when its worker can run it, not while it loads.
          slot.lastProgress_ms = now();
        } else if (e.type === 'outcome') {
          slot.lastProgress_ms = now();
          const k = slot.chunk.findIndex((p) => p.index === e.outcome.index);
          if (k >= 0) slot.chunk.splice(k, 1);
          runMs += e.run_ms;
          runs++;
          record(e.outcome);
        } else if (e.type === 'idle') {
          dispatch(slot);
        } else if (e.type === 'error') {
          stopAll();
          reject(new Error(e.message));
        }
      },
      (message) => {
        if (finished || !slot.alive) return;
        if (slot.ready) return replace(slot, `worker crashed: ${message}`, roadsNow);
        stopAll();
        reject(new Error(`sweep worker could not start: ${message}`));
      },
    );
    slots[at] = slot;
    slot.worker.post({ type: 'init', spec, roads: roadsNow });
    dispatch(slot);
  };

  if (total === 0) {
    finished = true;
    resolve([]);
  } else {
    roads.then(
      (r) => {
        if (finished) return;
        const n = Math.max(1, Math.min(opts.workers, total));
        for (let k = 0; k < n; k++) spawn(k, r);
        watchdog = setInterval(() => {
          const t = now();
          for (const s of slots) {
            if (s.alive && s.chunk.length > 0 && t - s.lastProgress_ms > timeout_ms) replace(s, `timed out after ${timeout_ms} ms`, r);
          }
        }, Math.min(250, Math.max(10, timeout_ms / 4)));
      },
      (e: unknown) => {
        if (finished) return;
        stopAll();
        reject(e instanceof Error ? e : new Error(String(e)));
      },
    );
  }
  return {
    done,
    cancel() {
      if (finished) return;
      stopAll();
      resolve(sorted());
    },
  };
}
