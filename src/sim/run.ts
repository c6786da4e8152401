/**
 * A whole ride from start to stop, fixed-step or adaptive, with its summary.
 * Used by the CLI, the validation report, the tests and the benchmarks alike.
 *
 * The summary records everything the run used: the model, the preset, every setting the
 * model reads (by name), the route, why it stopped, the changes made mid-ride, and the
 * energy ledger in Wh; for the road model also the battery, motor, stops and walks.
 */
import { modelOfVariant, type ModelDescription } from './models.ts';
import { DRIVE_MODES, outputId, Plant, settingId, STATUS, type OutputName, type PlantStatus, type Series, type Settings } from './plant.ts';
import { applyRoad, type RideRoad } from './rideRoad.ts';
import type { GradeTable } from './routes.ts';
import { selectColumns } from './seriesColumns.ts';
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

/** A change made mid-ride (mode, gear, mass, preset, any setting), for the charts and the summary. */
export interface RideMark {
  time_s: number;
  distance_m: number;
  /** A setting's name, or "preset". */
  name: string;
  from: number | string;
  to: number | string;
}

/** What a run was told besides its settings. */
export interface RunContext {
  preset?: string;
  route?: RouteInfo;
  marks?: readonly RideMark[];
}

export interface RouteInfo {
  id?: string;
  name: string;
  /** Absent for an open-ended profile. */
  length_m?: number;
}

/** The road model's ledger terms (Wh), beside the thesis's nine. */
export interface RoadEnergyWh {
  drag: number;
  brakes: number;
  drivetrain: number;
  motor_copper: number;
  motor_iron: number;
  controller: number;
  rectifier: number;
  converter: number;
  battery_internal: number;
  walking: number;
  regenerated: number;
}

export interface RoadSummary {
  final_soc: number;
  /** The pack's rest (open-circuit) voltage at the end: what it reads unloaded, beside the loaded final_voltage_v. */
  final_ocv_v: number;
  energy_left_wh: number;
  min_voltage_v: number;
  max_motor_temp_c: number;
  stops_made: number;
  walks: { count: number; time_s: number; distance_m: number };
}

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
  /** The battery current at the end (positive: discharging), the load the final voltage was read under. */
  final_current_a: number;
  /** The road's angle at the end (positive: climbing). */
  final_grade_rad: number;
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
  } & Partial<RoadEnergyWh>;
  steps: number;
  rhs_evals: number;
  events: number;
  preset?: string;
  route?: RouteInfo;
  /** Every setting the model reads, by name (absent when summarised from outputs alone). */
  settings?: Record<string, number>;
  marks: RideMark[];
  /** The road model only. */
  road?: RoadSummary;
}

export interface RunResult {
  summary: RunSummary;
  series?: Series;
}

/** Every setting the plant's model reads, by name, as the plant holds them now. */
export function modelSettings(plant: Plant, model: ModelDescription = modelOfVariant(plant.get('model_variant'))): Record<string, number> {
  const values = plant.settingValues;
  const out: Record<string, number> = {};
  for (const [name, id] of settingIdsOf(model)) out[name] = values[id];
  return out;
}

/** Each model's settings as [name, id] pairs, in table order, made once (a sweep summarises thousands of rides). */
const settingIds = new WeakMap<ModelDescription, readonly (readonly [string, number])[]>();
function settingIdsOf(model: ModelDescription): readonly (readonly [string, number])[] {
  let ids = settingIds.get(model);
  if (!ids) settingIds.set(model, (ids = model.settings.map((s) => [s.name, settingId(s.name)] as const)));
  return ids;
}

export function summarize(plant: Plant, integrator: Integrator, context: RunContext = {}): RunSummary {
  const variant = plant.get('model_variant');
  return summarizeOutputs(plant.outputs, variant, integrator, { ...context, settings: modelSettings(plant, modelOfVariant(variant)) });
}

/** The summary from a plant's outputs (OUTPUTS order), e.g. a snapshot posted by the ride Worker. */
export function summarizeOutputs(
  outputs: ArrayLike<number>,
  model_variant: number,
  integrator: Integrator,
  context: RunContext & { settings?: Record<string, number> } = {},
): RunSummary {
  const r = (name: OutputName) => outputs[outputId(name)];
  const wh = (name: OutputName) => r(name) / J_PER_WH;
  const model = modelOfVariant(model_variant);
  const summary: RunSummary = {
    model: model.id,
    mode: DRIVE_MODES[r('drive_mode')],
    integrator,
    stop_reason: STATUS[r('status')],
    distance_mi: mToMi(r('distance_m')),
    distance_m: r('distance_m'),
    duration_min: r('time_s') / 60,
    duration_s: r('time_s'),
    mean_current_a: r('mean_current_a'),
    final_voltage_v: r('voltage_v'),
    final_current_a: r('current_a'),
    final_grade_rad: r('grade_rad'),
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
    marks: [...(context.marks ?? [])],
  };
  if (context.preset !== undefined) summary.preset = context.preset;
  if (context.route !== undefined) summary.route = context.route;
  if (context.settings !== undefined) summary.settings = context.settings;
  if (model.id === 'road') {
    Object.assign(summary.energy_wh, {
      drag: wh('drag_loss_j'),
      brakes: wh('brake_loss_j'),
      drivetrain: wh('drivetrain_loss_j'),
      motor_copper: wh('motor_copper_loss_j'),
      motor_iron: wh('motor_iron_loss_j'),
      controller: wh('controller_loss_j'),
      rectifier: wh('rectifier_loss_j'),
      converter: wh('converter_loss_j'),
      battery_internal: wh('battery_internal_loss_j'),
      walking: wh('walking_work_j'),
      regenerated: wh('regen_energy_j'),
    } satisfies RoadEnergyWh);
    summary.road = {
      final_soc: r('soc'),
      final_ocv_v: r('battery_ocv_v'),
      energy_left_wh: wh('energy_left_j'),
      min_voltage_v: r('min_voltage_v'),
      max_motor_temp_c: r('max_motor_temp_c'),
      stops_made: r('stops_made'),
      walks: { count: r('walk_count'), time_s: r('walk_time_s'), distance_m: r('walk_distance_m') },
    };
  }
  return summary;
}

/** What each stop reason means to a rider. */
const STOP_REASON_TEXT: Record<PlantStatus, string> = {
  running: 'still running (the call\'s time limit)',
  'voltage-low': 'battery voltage below the cut-off',
  'voltage-high': 'battery voltage above the upper limit',
  distance: 'route end (or the distance limit)',
  time: 'time limit',
  stalled: 'stalled: at rest with nothing to move the bike',
  'numeric-error': 'numeric error',
  walk: 'a climb too steep to ride, and the rider does not walk',
};
/** Below this the pack counts as empty (the road model's soc stops at 0). */
const EMPTY_SOC = 1e-6;

/** Why the ride stopped, in words; a road ride stalled on an empty pack says so. */
export function stopReasonText(summary: Pick<RunSummary, 'stop_reason' | 'road'>): string {
  if (summary.stop_reason === 'stalled' && summary.road && summary.road.final_soc < EMPTY_SOC) {
    return 'battery empty: the bike stalled';
  }
  return STOP_REASON_TEXT[summary.stop_reason];
}

/** Runs an already configured plant from reset to the end of the ride. */
export function runToEnd(plant: Plant, options: RunOptions = {}, context: RunContext = {}): RunResult {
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
  const model = modelOfVariant(plant.get('model_variant'));
  return {
    summary: summarize(plant, integrator, context),
    series: interval > 0 ? selectColumns(plant.series(), model.seriesColumns) : undefined,
  };
}

/** A fresh plant for these settings and this road, run to its end (the thesis scenarios' entry point). */
export function runRide(core: EbikeCore, settings: Settings, grade: GradeTable, options: RunOptions = {}): RunResult {
  return runModelRide(core, modelOfVariant(settings.model_variant ?? 0), settings, { grade }, options);
}

/** A fresh plant of this model on this road (grade, heading, surface, stops, end), run to its end. */
export function runModelRide(
  core: EbikeCore,
  model: ModelDescription,
  settings: Settings,
  road: RideRoad,
  options: RunOptions = {},
  context: RunContext = {},
): RunResult {
  const plant = model.create(core, settings);
  try {
    applyRoad(plant, road);
    return runToEnd(plant, options, context);
  } finally {
    plant.destroy();
  }
}
