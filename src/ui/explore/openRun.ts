/**
 * A finished run (a sweep point, a scenario-set run) as the dashboard's state, so that
 * "open in the ride" loads exactly what the run used: its model, its preset, its route and
 * every setting its summary lists (only those that differ from the base are stored as edits,
 * so an unmodified preset reads unmodified). What the ride view cannot hold (a regeneration
 * strategy, a route that is no library route) is returned as a note, never dropped silently.
 */
import type { RunSummary } from '../../sim/run.ts';
import { isPresetId } from '../../sim/presets.ts';
import { LIBRARY_ROUTES } from '../../sim/routeLibrary.ts';
import { baseValue, modelById, type ModelId } from '../bike/catalog.ts';
import type { DashboardState } from '../dashboardState.ts';
import { RIDE_ROUTE_ID } from './rideRoute.ts';

export function dashboardStateOf(summary: RunSummary, current: DashboardState, strategy?: string): { state: DashboardState; notes: string[] } {
  const notes: string[] = [];
  const model = modelById(summary.model as ModelId);
  const routeId = summary.route?.id;
  const isLibrary = LIBRARY_ROUTES.some((r) => r.id === routeId);
  // A sweep of the ride's drawn or imported route: opened on it while the ride still has one.
  const onRideRoute = routeId === RIDE_ROUTE_ID && current.routeId === RIDE_ROUTE_ID;
  if (!isLibrary && !onRideRoute) notes.push(`the run's route "${summary.route?.name ?? '?'}" is not a library route; the ride keeps its own`);
  const preset = model.id === 'road' && summary.preset && isPresetId(summary.preset) ? summary.preset : current.preset;
  const edits: Record<string, number> = {};
  for (const row of model.settings) {
    const v = summary.settings?.[row.name];
    if (row.name === 'model_variant' || v === undefined) continue;
    if (v !== baseValue(model.id, preset, row)) edits[row.name] = v;
  }
  if (strategy && strategy !== 'off') notes.push(`the regeneration strategy "${strategy}" is the sweep's; the ride view rides the model's own regeneration setting`);
  return {
    state: {
      ...current,
      model: model.id,
      preset,
      routeId: isLibrary ? routeId! : current.routeId,
      settings: { ...current.settings, [model.id]: edits },
    },
    notes,
  };
}
