/**
 * startSweep in the page: module Workers (worker/sweepWorker.ts), one per core
 * (navigator.hardwareConcurrency), roads fetched from the app's routes/ folder. No Node code.
 */
import { parseRouteText } from '../routes.ts';
import { planSweep } from './plan.ts';
import { runPool, type WorkerFactory } from './pool.ts';
import { sweepRoadOfRoute, sweepRouteIds } from './roads.ts';
import type { SweepHandle, SweepOptions, SweepRoads, SweepSpec } from './types.ts';

async function fetchRoads(spec: SweepSpec): Promise<SweepRoads> {
  const base = import.meta.env.BASE_URL;
  const entries = await Promise.all(
    sweepRouteIds(spec).map(async (id) => {
      const url = `${base}routes/${id}.json`;
      const response = await fetch(url);
      if (!response.ok) throw new Error(`route ${id}: could not load ${url} (HTTP ${response.status})`);
      return [id, sweepRoadOfRoute(parseRouteText(await response.text(), id))] as const;
    }),
  );
  return Object.fromEntries(entries);
}

const browserWorker: WorkerFactory = (onEvent, onCrash) => {
  const w = new Worker(new URL('../worker/sweepWorker.ts', import.meta.url), { type: 'module' });
  w.onmessage = (e) => onEvent(e.data);
  w.onerror = (e) => {
    e.preventDefault();
    onCrash(e.message || 'the worker failed');
  };
  return { post: (msg) => w.postMessage(msg), terminate: () => w.terminate() };
};

/** Throws SweepSpecError for a spec that cannot be planned; a route that cannot be fetched rejects `done`. */
export function startSweep(spec: SweepSpec, opts: SweepOptions = {}): SweepHandle {
  const points = planSweep(spec, opts.shard);
  const workers = opts.workers ?? Math.max(1, navigator.hardwareConcurrency || 1);
  return runPool(spec, points, fetchRoads(spec), browserWorker, { ...opts, workers });
}
