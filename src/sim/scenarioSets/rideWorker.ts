/**
 * The module Worker that rides scenario-set runs for a comparison (a few rides with their
 * series: up to four thesis rides can take a few hundred ms, so not on the page's thread).
 * In: { id, runs }. Out: { id, results: ({ ok, summary, metrics, series } | { ok: false, error })[] }
 * with the series' buffers transferred.
 */
import { parseRouteText, type Route } from '../routes.ts';
import { loadEbikeBrowser } from '../wasm/loadBrowser.ts';
import { rideRun, runRouteId } from './rideRun.ts';
import type { ScenarioRun } from './schema.ts';

const scope = self as unknown as DedicatedWorkerGlobalScope;
const core = loadEbikeBrowser();
const routes = new Map<string, Promise<Route>>();

function route(id: string): Promise<Route> {
  if (!routes.has(id)) {
    routes.set(id, fetch(`${import.meta.env.BASE_URL}routes/${id}.json`).then(async (r) => {
      if (!r.ok) throw new Error(`route ${id}: HTTP ${r.status}`);
      return parseRouteText(await r.text(), `${id}.json`);
    }));
  }
  return routes.get(id)!;
}

scope.onmessage = async (event: MessageEvent<{ id: number; runs: ScenarioRun[] }>) => {
  const { id, runs } = event.data;
  const transfer: ArrayBuffer[] = [];
  const results = [];
  for (const run of runs) {
    try {
      const r = rideRun(await core, run, await route(runRouteId(run)));
      transfer.push(...Object.values(r.series).map((a) => a.buffer as ArrayBuffer));
      results.push({ ok: true as const, ...r });
    } catch (e) {
      results.push({ ok: false as const, error: (e as Error).message, field: (e as { field?: string }).field });
    }
  }
  scope.postMessage({ id, results }, transfer);
};
