/**
 * A scenario-set run ridden to its end with its series, as the CLI would ride the same inputs
 * (src/cli/sim.ts): a thesis variant takes the scenario's settings; the road model takes the
 * preset's bike and, from a scenario, only the rider's mode and gear; the run's own settings
 * go last. Its metrics are the sweep engine's (SweepMetrics), so a run compares with a sweep
 * point of the same inputs. Pure of I/O: the route comes in parsed.
 */
import { MODELS, isModelId, type ModelId } from '../models.ts';
import type { Settings } from '../plant.ts';
import { presetSettings } from '../presets.ts';
import { roadOfRoute } from '../rideRoad.ts';
import type { Route } from '../routes.ts';
import { runModelRide, type RunSummary } from '../run.ts';
import { findScenario } from '../scenarios.ts';
import type { SweepMetrics } from '../sweep/types.ts';
import type { EbikeCore } from '../wasm/ebikeCore.ts';
import type { ScenarioRun } from './schema.ts';

const SCENARIO_SETTINGS_FOR_ROAD = ['drive_mode', 'gear_ratio'] as const;
/** Below this a ride has no meaningful energy per distance (the sweep engine's rule). */
export const MIN_DISTANCE_FOR_RATE_MI = 0.01;
/** A row of the overlay every this many seconds of ride. */
export const SERIES_INTERVAL_S = 2;

export interface RiddenSeries {
  time_s: Float64Array;
  speed_mps: Float64Array;
  voltage_v: Float64Array;
  current_a: Float64Array;
}

export function runModelId(run: ScenarioRun): ModelId {
  const m = run.model ?? (run.scenario ? 'thesis' : 'road');
  if (!isModelId(m)) throw new RangeError(`model: "${m}" is not a model`);
  return m;
}

/** The route a run rides (its own, or its scenario's). */
export function runRouteId(run: ScenarioRun): string {
  if (run.route) return run.route;
  const s = run.scenario ? findScenario(run.scenario) : undefined;
  if (!s) throw new RangeError(`scenario: "${run.scenario}" is not a known scenario`);
  return s.routeId;
}

export function runSettings(run: ScenarioRun): Settings {
  const model = runModelId(run);
  const scenario = run.scenario ? findScenario(run.scenario) : undefined;
  const own = (run.settings ?? {}) as Settings;
  if (model !== 'road') return { ...(scenario?.settings ?? {}), model_variant: MODELS[model].variant, ...own };
  const fromScenario = Object.fromEntries(SCENARIO_SETTINGS_FOR_ROAD.flatMap((k) => (scenario?.settings[k] !== undefined ? [[k, scenario.settings[k]]] : [])));
  return { ...presetSettings(run.preset ?? 'prototype'), ...fromScenario, ...own };
}

export function metricsOf(s: RunSummary): SweepMetrics {
  const energy_wh = s.energy_wh.battery_out - s.energy_wh.battery_in;
  return {
    distance_mi: s.distance_mi,
    time_s: s.duration_s,
    energy_wh,
    wh_per_mi: s.distance_mi >= MIN_DISTANCE_FOR_RATE_MI ? energy_wh / s.distance_mi : null,
    regenerated_wh: s.energy_wh.regenerated ?? s.energy_wh.battery_in,
    final_voltage_v: s.final_voltage_v,
    stop_reason: s.stop_reason,
  };
}

export function rideRun(core: EbikeCore, run: ScenarioRun, route: Route): { summary: RunSummary; metrics: SweepMetrics; series: RiddenSeries } {
  if (run.strategy && run.strategy !== 'off') throw new RangeError(`strategy "${run.strategy}": strategies are ridden by the sweep engine, not here`);
  const model = MODELS[runModelId(run)];
  const preset = model.id === 'road' ? run.preset ?? 'prototype' : undefined;
  const result = runModelRide(core, model, runSettings(run), roadOfRoute(route), { record_interval_s: SERIES_INTERVAL_S }, {
    ...(preset ? { preset } : {}),
    route: { id: route.id, name: route.name, ...(route.length_m !== undefined ? { length_m: route.length_m } : {}) },
  });
  const s = result.series!;
  const col = (name: string) => {
    const j = s.columns.indexOf(name as never);
    return Float64Array.from({ length: s.rows }, (_, r) => s.data[r * s.columns.length + j]);
  };
  return { summary: result.summary, metrics: metricsOf(result.summary), series: { time_s: col('time_s'), speed_mps: col('speed_mps'), voltage_v: col('voltage_v'), current_a: col('current_a') } };
}
