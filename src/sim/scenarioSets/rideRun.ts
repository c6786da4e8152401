/**
 * A scenario-set run ridden to its end with its series. A run is resolved as a one-point
 * sweep through the sweep engine's own pointRide (and so as the CLI's single run), with its
 * strategy, so a run's numbers are a sweep point's with the same inputs bit for bit; the only
 * difference is that the rows are recorded for the overlay. Pure of I/O: the route comes in parsed.
 */
import type { Route } from '../routes.ts';
import type { RunSummary } from '../run.ts';
import { runStrategyRide } from '../strategies/index.ts';
import { pointRide } from '../sweep/pointRide.ts';
import { sweepRoadOfRoute } from '../sweep/roads.ts';
import { sweepMetrics } from '../sweep/runPoint.ts';
import type { SweepMetrics, SweepSpec } from '../sweep/types.ts';
import { findScenario } from '../scenarios.ts';
import type { EbikeCore } from '../wasm/ebikeCore.ts';
import type { ScenarioRun } from './schema.ts';

/** A row of the overlay every this many seconds of ride. */
export const SERIES_INTERVAL_S = 2;

export interface RiddenSeries {
  time_s: Float64Array;
  speed_mps: Float64Array;
  voltage_v: Float64Array;
  current_a: Float64Array;
}

/** The route a run rides (its own, or its scenario's). */
export function runRouteId(run: ScenarioRun): string {
  if (run.route) return run.route;
  const s = run.scenario ? findScenario(run.scenario) : undefined;
  if (!s) throw new RangeError(`scenario: "${run.scenario}" is not a known scenario`);
  return s.routeId;
}

/** The run as the one-point sweep it is. */
export function runSpec(run: ScenarioRun): SweepSpec {
  const { label: _label, rules, ...base } = run;
  return { version: 1, base, sampling: { kind: 'grid', axes: [] }, ...(rules ? { rules } : {}) };
}

export function rideRun(core: EbikeCore, run: ScenarioRun, route: Route): { summary: RunSummary; metrics: SweepMetrics; series: RiddenSeries } {
  const ride = pointRide(core, runSpec(run), { index: 0, inputs: {} }, { [route.id]: sweepRoadOfRoute(route) });
  const result = runStrategyRide(core, ride.model, ride.settings, ride.road, ride.plan, { record_interval_s: SERIES_INTERVAL_S }, ride.context);
  const s = result.series!;
  const col = (name: string) => {
    const j = s.columns.indexOf(name as never);
    return Float64Array.from({ length: s.rows }, (_, r) => s.data[r * s.columns.length + j]);
  };
  return { summary: result.summary, metrics: sweepMetrics(result.summary), series: { time_s: col('time_s'), speed_mps: col('speed_mps'), voltage_v: col('voltage_v'), current_a: col('current_a') } };
}
