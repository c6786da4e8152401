/**
 * A whole ride under a regeneration strategy (strategyPlan.ts). A strategy the plant evaluates
 * itself is only settings, so the ride is run.ts's runModelRide, unchanged. A sampled rule runs
 * the adaptive integrator slice by slice (RULE_PERIOD_S of ride time each): at each slice's
 * start the rule reads the outputs and its answer is applied, only when it changed, as one
 * setting change; the integrator keeps its step size across slices (a slice end clips a step,
 * it does not shrink the next). Deterministic: the same inputs give the same ride bit for bit.
 */
import { evaluateRule, type RuleAction } from '../rules/index.ts';
import type { ModelDescription } from '../models.ts';
import { DRIVE_MODES, type Plant, type Settings } from '../plant.ts';
import type { RideRoad } from '../rideRoad.ts';
import { runToEnd, summarize, type RunContext, type RunOptions, type RunResult } from '../run.ts';
import { selectColumns } from '../seriesColumns.ts';
import type { EbikeCore } from '../wasm/ebikeCore.ts';
import { FRESH_PLANTS, type PlantSource } from './plantSource.ts';
import { ruleInputs, type RuleInputContext } from './ruleInputs.ts';
import type { SampledRule, StrategyPlan } from './strategyPlan.ts';

const REGEN = DRIVE_MODES.indexOf('regen');
const BATTERY = DRIVE_MODES.indexOf('battery');
/** regen_motor_current_max_a's upper bound (native/plant.h); a larger cap is as good as none. */
const CAP_MAX_A = 200;

/** How often the gate switched, and for how long regeneration was allowed (s), in a sampled ride. */
export interface SampledStats {
  switches: number;
  allowed_s: number;
}

/** What the rule's answer sets: the gate and current cap (road) or the drive mode (thesis variants). */
function actionSettings(action: RuleAction | null, acts: SampledRule['acts']): Settings {
  // "regen 0 A" is no regeneration (the plant's cap of 0 means none).
  const cap = action?.regen_current_a;
  const on = action?.regen === true && cap !== 0;
  if (acts === 'mode') return { drive_mode: on ? REGEN : BATTERY };
  return { regen_gate_on: on ? 1 : 0, regen_motor_current_max_a: on && cap !== undefined ? Math.min(cap, CAP_MAX_A) : 0 };
}

function runSampled(plant: Plant, rule: SampledRule, road: RideRoad, options: RunOptions, stats: SampledStats): void {
  if ((options.integrator ?? 'adaptive') !== 'adaptive') throw new RangeError('a sampled rule strategy runs with the adaptive integrator only');
  const ctx: RuleInputContext = {
    road: plant.get('model_variant') === 2,
    stops_m: road.stops_m ?? [],
    stopDecel_mps2: plant.get('rider_stop_decel_mps2'),
  };
  let applied: Settings = {};
  let t = 0;
  for (;;) {
    const want = actionSettings(evaluateRule(rule.program, ruleInputs(plant.outputs, ctx)), rule.acts);
    for (const [name, value] of Object.entries(want) as [keyof Settings, number][]) {
      if (applied[name] !== value) {
        if (applied[name] !== undefined && (name === 'regen_gate_on' || name === 'drive_mode')) stats.switches++;
        plant.set(name, value);
      }
    }
    applied = want;
    const on = want.regen_gate_on === 1 || want.drive_mode === REGEN;
    const t0 = plant.read('time_s');
    t += rule.period_s;
    plant.advanceAdaptive(t);
    if (on) stats.allowed_s += plant.read('time_s') - t0;
    if (plant.status !== 'running') return;
  }
}

/** A fresh plant of this model on this road under this strategy plan, run to its end. */
export function runStrategyRide(
  core: EbikeCore,
  model: ModelDescription,
  settings: Settings,
  road: RideRoad,
  plan: StrategyPlan | undefined,
  options: RunOptions = {},
  context: RunContext = {},
  plants: PlantSource = FRESH_PLANTS,
): RunResult & { sampled?: SampledStats } {
  const all = plan ? { ...settings, ...plan.settings } : settings;
  const plant = plants.acquire(core, model, all, road);
  try {
    if (!plan?.sampled) return runToEnd(plant, options, context);
    plant.reset();
    const interval = options.record_interval_s ?? 0;
    plant.record(interval);
    const stats: SampledStats = { switches: 0, allowed_s: 0 };
    runSampled(plant, plan.sampled, road, options, stats);
    if (plant.status === 'numeric-error') throw new Error(plant.error());
    return {
      summary: summarize(plant, 'adaptive', context),
      series: interval > 0 ? selectColumns(plant.series(), model.seriesColumns) : undefined,
      sampled: stats,
    };
  } finally {
    plants.release(plant);
  }
}
