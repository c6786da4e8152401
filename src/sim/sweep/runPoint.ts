/**
 * What a worker does with one job: the point's ride (pointRide.ts) run to its end under its
 * strategy, its headline metrics and its plausibility flags. Never throws: a refused input, a plant refusal or a
 * numeric failure becomes { ok: false, error, field }, so one bad point never stops a sweep.
 */
import { PlantInputError } from '../plant.ts';
import { plausibilityFlags } from '../plausibility.ts';
import { RouteFormatError } from '../routes.ts';
import type { RunSummary } from '../run.ts';
import { FRESH_PLANTS, runStrategyRide, type PlantSource } from '../strategies/index.ts';
import type { EbikeCore } from '../wasm/ebikeCore.ts';
import { pointRide, SweepInputError } from './pointRide.ts';
import type { SweepMetrics, SweepOutcome, SweepPoint, SweepRoads, SweepSpec } from './types.ts';

/** Below this a ride's Wh per mile means nothing. */
const MIN_DISTANCE_MI = 0.01;

export function sweepMetrics(s: RunSummary): SweepMetrics {
  const energy_wh = s.energy_wh.battery_out - s.energy_wh.battery_in;
  return {
    distance_mi: s.distance_mi,
    time_s: s.duration_s,
    energy_wh,
    wh_per_mi: s.distance_mi >= MIN_DISTANCE_MI ? energy_wh / s.distance_mi : null,
    // The thesis variants have no regeneration ledger entry: what went into the battery.
    regenerated_wh: s.energy_wh.regenerated ?? s.energy_wh.battery_in,
    final_voltage_v: s.final_voltage_v,
    stop_reason: s.stop_reason,
  };
}

/** The setting a plant message is about ("gear_ratio: 9 is outside …"). */
const plantField = (message: string): string | undefined => /^([a-z_][a-z0-9_]*):/i.exec(message)?.[1];

/** plants: where the ride's plant comes from (a worker passes its PlantCache). */
export function runSweepPoint(core: EbikeCore, spec: SweepSpec, point: SweepPoint, roads: SweepRoads, plants: PlantSource = FRESH_PLANTS): SweepOutcome {
  const base = { index: point.index, inputs: point.inputs };
  try {
    const ride = pointRide(core, spec, point, roads);
    const { summary } = runStrategyRide(core, ride.model, ride.settings, ride.road, ride.plan, {}, ride.context, plants);
    return { ...base, ok: true, metrics: sweepMetrics(summary), summary, plausibility_flags: plausibilityFlags(summary) };
  } catch (e) {
    const message = e instanceof Error ? e.message : String(e);
    if (e instanceof SweepInputError) return { ...base, ok: false, error: message, field: e.field };
    if (e instanceof PlantInputError) {
      const field = plantField(message);
      return { ...base, ok: false, error: message, ...(field ? { field } : {}) };
    }
    if (e instanceof RouteFormatError) return { ...base, ok: false, error: message, field: 'route' };
    return { ...base, ok: false, error: `run failed: ${message}` };
  }
}
