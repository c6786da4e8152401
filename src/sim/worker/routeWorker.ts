/**
 * The route Worker: runs route jobs (routeJob.ts) off the page's main thread, so a
 * 1 000 000-point file or a 20 000 km route never blocks the page. XML goes through
 * @xmldom/xmldom (a Worker has no DOMParser); elevations come from Open-Meteo with the
 * worker's fetch, every 30 m along the line (fillRouteElevation.ts), or from what
 * was fetched before, or flat, with one plain note, when that fails.
 */
/// <reference lib="webworker" />
import { fillRouteElevation } from '../elevation/fillRouteElevation.ts';
import { OpenMeteoElevationClient } from '../elevation/openMeteoClient.ts';
import type { GeoRoute } from '../routeImport/geoRoute.ts';
import { xmldomParser } from '../routeImport/xmldomParser.ts';
import { packRoad, type RouteJobMessage, type RouteWorkerEvent } from './routeProtocol.ts';
import { runRouteJob } from './routeJob.ts';

const scope = self as unknown as DedicatedWorkerGlobalScope;
const post = (e: RouteWorkerEvent, transfer: Transferable[] = []) => scope.postMessage(e, transfer);
const elevationClient = new OpenMeteoElevationClient({ fetch: (url, init) => fetch(url, init) });

// Offline, fillRouteElevation falls back itself (cached or flat) and says so in the route's one note.
const fillElevation = async (route: GeoRoute): Promise<{ route: GeoRoute; notes: string[] }> => ({ route: (await fillRouteElevation(route, elevationClient)).route, notes: [] });

async function fetchText(url: string): Promise<string> {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url.replace(/^.*\//, '')}: HTTP ${response.status}`);
  return response.text();
}

scope.onmessage = async (e: MessageEvent<RouteJobMessage>) => {
  const { id, job } = e.data;
  const t0 = performance.now();
  try {
    const road = await runRouteJob(job, { xml: xmldomParser, progress: (stage) => post({ id, type: 'progress', stage }), fillElevation, fetchText });
    const { packed, transfer } = packRoad(road);
    post({ id, type: 'done', packed, elapsed_ms: performance.now() - t0 }, transfer);
  } catch (err) {
    const error = err instanceof Error ? err : new Error(String(err));
    post({ id, type: 'error', message: error.message, name: error.name });
  }
};
