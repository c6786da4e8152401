/**
 * startSweep in Node: worker_threads, one per core (os.availableParallelism()), roads read from
 * public/routes. Node only; the page uses browserPool.ts. Workers run the bundled worker
 * (nodeWorkerBundle.ts), or, where it cannot be built, start from nodeWorkerBoot.mjs, which
 * registers tsx's loader (a worker does not inherit its parent's module hooks). Each gets the
 * wasm module compiled once here.
 */
import { readFileSync } from 'node:fs';
import { availableParallelism } from 'node:os';
import { Worker } from 'node:worker_threads';
import { WASM_PATH } from '../node/loadWasm.ts';
import { loadLibraryRoute } from '../node/routeFiles.ts';
import { nodeWorkerBundle } from './nodeWorkerBundle.ts';
import { planSweep } from './plan.ts';
import { runPool, type WorkerFactory } from './pool.ts';
import { sweepRoadOfRoute, sweepRouteIds } from './roads.ts';
import type { SweepHandle, SweepOptions, SweepRoads, SweepSpec } from './types.ts';

const BOOT_URL = new URL('./nodeWorkerBoot.mjs', import.meta.url);
let wasmModule: WebAssembly.Module | undefined;

export function nodeRoads(spec: SweepSpec, given: SweepRoads = {}): SweepRoads {
  const ids = sweepRouteIds(spec).filter((id) => !Object.prototype.hasOwnProperty.call(given, id));
  return { ...Object.fromEntries(ids.map((id) => [id, sweepRoadOfRoute(loadLibraryRoute(id))])), ...given };
}

/** The wasm compiled once for every worker; undefined if it cannot be (each worker then loads it and reports why it cannot). */
function compiledWasm(): WebAssembly.Module | undefined {
  try {
    return (wasmModule ??= new WebAssembly.Module(readFileSync(WASM_PATH)));
  } catch {
    return undefined;
  }
}

const nodeWorker = (url: URL): WorkerFactory => (onEvent, onCrash) => {
  const module = compiledWasm();
  const w = new Worker(url, { workerData: module ? { wasmModule: module } : {} });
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
  const roads = nodeRoads(spec, opts.roads);
  let url = BOOT_URL;
  // The pool spawns its workers once the roads are there: by then the bundle is too.
  const ready = nodeWorkerBundle().then((bundle) => {
    url = bundle ?? BOOT_URL;
    return roads;
  });
  return runPool(spec, points, ready, (onEvent, onCrash) => nodeWorker(url)(onEvent, onCrash), { ...opts, workers: opts.workers ?? availableParallelism() });
}
