/**
 * A whole ride from start to stop, fixed-step or adaptive, with its summary.
 * Used by the CLI, the validation report, the tests and the benchmarks alike.
 */
import { DRIVE_MODES, MODEL_VARIANTS, outputId, Plant, STATUS, type OutputName, type PlantStatus, type Series, type Settings } from './plant.ts';
import type { GradeTable } from './routes.ts';
import type { EbikeCore } from './wasm/ebikeCore.ts';
import { J_PER_WH, mpsToMph, mToMi } from './units.ts';

export type Integrator = 'fixed' | 'adaptive';

export interface RunOptions {
  integrator?: Integrator;
  /** Fixed-step length. */
  dt_s?: number;
  /** Record a series row every this many seconds (0 or absent: none). */
  record_interval_s?: number;
}

export const DEFAULT_DT_S = 0.05;

export interface RunSummary {
  model: string;
  mode: string;
  integrator: Integrator;
  stop_reason: PlantStatus;
  distance_mi: number;
  distance_m: number;
  duration_min: number;
  duration_s: number;
  mean_current_a: number;
  final_voltage_v: number;
  final_speed_mph: number;
  min_speed_mph: number;
  max_speed_mph: number;
  max_speed_mps: number;
  max_pedal_rpm: number;
  energy_balance_rel_error: number;
  energy_wh: {
    battery_out: number;
    battery_in: number;
    pedal_work: number;
    re_loss: number;
    friction_rear: number;
    friction_front_hub: number;
    rolling_loss: number;
    potential_change: number;
    kinetic_change: number;
  };
  steps: number;
  rhs_evals: number;
  events: number;
}

export interface RunResult {
  summary: RunSummary;
  series?: Series;
}

export function summarize(plant: Plant, integrator: Integrator): RunSummary {
  return summarizeOutputs(plant.outputs, plant.get('model_variant'), integrator);
}

/** The summary from a plant's outputs (OUTPUTS order), e.g. a snapshot posted by the ride Worker. */
export function summarizeOutputs(outputs: ArrayLike<number>, model_variant: number, integrator: Integrator): RunSummary {
  const r = (name: OutputName) => outputs[outputId(name)];
  const wh = (name: OutputName) => r(name) / J_PER_WH;
  return {
    model: MODEL_VARIANTS[model_variant],
    mode: DRIVE_MODES[r('drive_mode')],
    integrator,
    stop_reason: STATUS[r('status')],
    distance_mi: mToMi(r('distance_m')),
    distance_m: r('distance_m'),
    duration_min: r('time_s') / 60,
    duration_s: r('time_s'),
    mean_current_a: r('mean_current_a'),
    final_voltage_v: r('voltage_v'),
    final_speed_mph: mpsToMph(r('speed_mps')),
    min_speed_mph: mpsToMph(r('min_speed_mps')),
    max_speed_mph: mpsToMph(r('max_speed_mps')),
    max_speed_mps: r('max_speed_mps'),
    max_pedal_rpm: r('max_pedal_rpm'),
    energy_balance_rel_error: r('energy_balance_rel_error'),
    energy_wh: {
      battery_out: wh('battery_out_j'),
      battery_in: wh('battery_in_j'),
      pedal_work: wh('pedal_work_j'),
      re_loss: wh('re_loss_j'),
      friction_rear: wh('friction_rear_j'),
      friction_front_hub: wh('friction_front_hub_j'),
      rolling_loss: wh('rolling_loss_j'),
      potential_change: wh('potential_change_j'),
      kinetic_change: wh('kinetic_change_j'),
    },
    steps: r('steps'),
    rhs_evals: r('rhs_evals'),
    events: r('events'),
  };
}

/** Runs an already configured plant from reset to the end of the ride. */
export function runToEnd(plant: Plant, options: RunOptions = {}): RunResult {
  const integrator = options.integrator ?? 'adaptive';
  const dt = options.dt_s ?? DEFAULT_DT_S;
  if (!(dt > 0) || !Number.isFinite(dt)) throw new RangeError(`dt_s: ${dt} is not a positive step`);
  plant.reset();
  const interval = options.record_interval_s ?? 0;
  plant.record(interval);
  if (integrator === 'adaptive') {
    plant.advanceAdaptive();
  } else {
    while (plant.status === 'running') plant.advanceFixed(dt, 10000);
  }
  if (plant.status === 'numeric-error') throw new Error(plant.error());
  return { summary: summarize(plant, integrator), series: interval > 0 ? plant.series() : undefined };
}

/** A fresh plant for these settings and this road, run to its end. */
export function runRide(core: EbikeCore, settings: Settings, grade: GradeTable, options: RunOptions = {}): RunResult {
  const plant = new Plant(core);
  try {
    plant.setMany(settings);
    plant.setGradeTable(grade.distance_m, grade.angle_rad);
    return runToEnd(plant, options);
  } finally {
    plant.destroy();
  }
}
