/**
 * startSweep in Node: worker_threads, one per core (os.availableParallelism()), roads read from
 * public/routes. Node only; the page uses browserPool.ts. Workers start from nodeWorkerBoot.mjs,
 * which registers tsx's loader (a worker does not inherit its parent's module hooks).
 */
import { availableParallelism } from 'node:os';
import { Worker } from 'node:worker_threads';
import { loadLibraryRoute } from '../node/routeFiles.ts';
import { planSweep } from './plan.ts';
import { runPool, type WorkerFactory } from './pool.ts';
import { sweepRoadOfRoute, sweepRouteIds } from './roads.ts';
import type { SweepHandle, SweepOptions, SweepRoads, SweepSpec } from './types.ts';

const WORKER_URL = new URL('./nodeWorkerBoot.mjs', import.meta.url);

export function nodeRoads(spec: SweepSpec): SweepRoads {
  return Object.fromEntries(sweepRouteIds(spec).map((id) => [id, sweepRoadOfRoute(loadLibraryRoute(id))]));
}

const nodeWorker: WorkerFactory = (onEvent, onCrash) => {
  const w = new Worker(WORKER_URL);
  w.on('message', onEvent);
  w.on('error', (e) => onCrash(e.message));
  w.on('exit', (code) => {
    if (code !== 0) onCrash(`exit code ${code}`);
  });
  return { post: (msg) => w.postMessage(msg), terminate: () => void w.terminate() };
};

/** Throws SweepSpecError for a spec that cannot be planned, RouteFormatError for a route that cannot be read. */
export function startSweep(spec: SweepSpec, opts: SweepOptions = {}): SweepHandle {
  const points = planSweep(spec, opts.shard);
  const roads = nodeRoads(spec);
  return runPool(spec, points, Promise.resolve(roads), nodeWorker, { ...opts, workers: opts.workers ?? availableParallelism() });
}
