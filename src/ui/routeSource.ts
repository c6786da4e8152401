/**
 * Where the ride's road comes from: a library route file (public/routes), or a
 * custom route drawn on the map, imported or restored from storage, which needs
 * elevations (from the file, the elevation API, or flat as the fallback).
 *
 * All of it runs in the route Worker (src/sim/worker/routeJob.ts) through the ride view's
 * RouteSource, one RouteImportClient: the main thread only receives the PreparedRoad, bounded in size
 * (at most 20 000 points, 2 000 profile points, 200 002 smoothed grade rows), and shows a
 * progress line with Cancel for work that takes over 200 ms.
 */
import type { GeoRoute } from '../sim/routeImport/geoRoute.ts';
import type { PreparedRoad } from '../sim/worker/routeJob.ts';
import type { StoredRoute } from './dashboardState.ts';
import { ROUTE_BUDGET_MS, RouteImportClient } from './routeImportClient.ts';
import { RouteProgressView } from './routeProgressView.ts';

export type RideRoad = PreparedRoad;

/**
 * One ride view's route work: its own RouteImportClient (and so its own route Worker) and its
 * progress line, made at mount and taken down by dispose, which ends a running job (as
 * superseded: nobody is left to show its result) and the worker with it.
 */
export class RouteSource {
  private progressView: RouteProgressView | undefined;
  private readonly client = new RouteImportClient({ onProgress: (p) => this.progressView?.update(p) });

  /** Puts the progress line (and its Cancel button) after this element (the bar's status line). */
  showProgressAfter(el: HTMLElement): void {
    this.progressView?.dispose();
    this.progressView = new RouteProgressView(el, () => this.client.cancel());
  }

  libraryRoad(id: string): Promise<RideRoad> {
    // Absolute: the worker resolves URLs against its own script.
    const url = new URL(`${import.meta.env.BASE_URL}routes/${id}.json`, location.href).href;
    return this.client.run({ kind: 'library', id, url }, `Loading route ${id}`);
  }

  importedRoad(file: File, window_m: number): Promise<RideRoad> {
    return this.client.run({ kind: 'import', fileName: file.name, file, window_m }, `Importing ${file.name}`);
  }

  /** A drawn, saved or shared route (budget: RESTORE_BUDGET_MS for one restored from storage). */
  pointsRoad(route: StoredRoute, source: string, window_m: number, budget_ms = ROUTE_BUDGET_MS): Promise<RideRoad> {
    return this.client.run({ kind: 'points', route, source, notes: [], window_m }, source === 'drawn on the map' ? 'Preparing the drawn route' : `Restoring the ${source}`, budget_ms);
  }

  /** The same geometric route with another smoothing window. */
  regradedRoad(route: GeoRoute, notes: string[], window_m: number): Promise<RideRoad> {
    return this.client.run({ kind: 'geo', route, notes, window_m }, 'Smoothing the grade');
  }

  /** The manual elevation fallback: one handle dragged by delta_m, tapering to its neighbours (where: the place in the page's units). */
  draggedRoad(route: GeoRoute, notes: string[], window_m: number, edit: { left_m: number; at_m: number; right_m: number; delta_m: number; where: string }): Promise<RideRoad> {
    return this.client.run({ kind: 'drag', route, notes, window_m, ...edit }, 'Editing the elevation');
  }

  dispose(): void {
    this.client.dispose();
    this.progressView?.dispose();
    this.progressView = undefined;
  }
}

export function geoToStored(route: GeoRoute): StoredRoute {
  return { name: route.name, points: route.points.map((p) => [p.lat_deg, p.lon_deg, p.elevation_m ?? null]) };
}
