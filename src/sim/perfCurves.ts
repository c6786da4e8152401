/**
 * Performance curves (issue 10, item 2), as riders know them from motor simulators: against
 * speed, at a chosen grade, throttle and wind, for one set-up of the road model:
 *
 *   battery power and current, motor and system efficiency, motor thrust (N) and wheel torque,
 *   the load line F_load = F_drag + F_roll + F_grade + F_bearings and its power F_load·v,
 *   the steady speed where the drive as set meets the load (v̇ = 0),
 *   and what holding each speed costs (the rider eases off or brakes, regeneration first).
 *
 * Every number comes from the C model's own right-hand side (native/road_steady.c through
 * road.c's eval_at), not from a TypeScript copy of the physics: a curve point at speed v is what
 * the simulation computes when the bike rides at v in that state. State: the set-up's start
 * state of charge and winding temperature (start_soc, motor_start_temp_c), the battery's RC pair
 * settled at R1·I_b (docs/perf-curves.md). SI throughout; grade as rise over run.
 */
import { Plant, PlantInputError, type Series, type Settings } from './plant.ts';
import { presetSettings, type PresetId } from './presets.ts';
import type { EbikeCore } from './wasm/ebikeCore.ts';

/** The fields of one curve point, in native/road_steady.h's order (checked against the wasm at load). */
export const STEADY_FIELDS = [
  'speed_mps', 'accel_mps2', 'load_force_n', 'load_power_w', 'drag_force_n', 'rolling_force_n', 'grade_force_n',
  'bearing_force_n', 'motor_thrust_n', 'wheel_torque_nm', 'motor_loss_force_n', 'rider_thrust_n', 'brake_force_n',
  'drive_force_n', 'drive_power_w', 'battery_current_a', 'battery_voltage_v', 'battery_power_w', 'motor_current_a',
  'motor_mech_power_w', 'motor_elec_power_w', 'motor_efficiency', 'system_efficiency', 'controller_duty',
  'current_limited', 'rider_power_w', 'gear_ratio', 'pedal_rpm', 'regen_power_w', 'copper_loss_w',
  'controller_loss_w', 'battery_loss_w', 'air_speed_mps', 'air_density_kgm3', 'grade_rad', 'soc', 'battery_rc_v',
  'motor_temp_c',
] as const;
export type SteadyField = (typeof STEADY_FIELDS)[number];
export type SteadyPoint = Record<SteadyField, number>;
export type SteadyCurve = Record<SteadyField, Float64Array>;

/** Most speeds in one curve. A speed costs about 60 µs in wasm here (drive and hold points), so
 * four set-ups at this limit take about 120 ms and stay under the 200 ms a main-thread task may. */
export const MAX_CURVE_POINTS = 500;
/** Most set-ups overlaid. */
export const MAX_SETUPS = 4;
/** Fastest speed a curve covers, m/s (the C side refuses above 100). */
export const MAX_CURVE_SPEED_MPS = 60;

export interface PerfSetup {
  /** Shown in legends. */
  label?: string;
  /** Applied first; settings override it. */
  preset?: PresetId;
  settings?: Settings;
  /** Rise over run, positive uphill (0.03 = 3 %). */
  grade: number;
  /** 0–1; absent: the settings' throttle. */
  throttle?: number;
  /** Headwind, m/s (negative: tailwind); absent: the settings' headwind_mps. */
  headwind_mps?: number;
}

export interface PerfCurveOptions {
  /** Evenly spaced speeds from v_min_mps to v_max_mps (defaults 0.5 and 15 m/s, 60 points)… */
  v_min_mps?: number;
  v_max_mps?: number;
  points?: number;
  /** …or these speeds (each in (0, MAX_CURVE_SPEED_MPS]). */
  speeds_mps?: readonly number[];
  /** Highest speed the steady-speed search looks at (default MAX_CURVE_SPEED_MPS). */
  steady_search_max_mps?: number;
}

export type SteadyStatus = 'found' | 'none' | 'above';

export interface PerfCurves {
  setup: PerfSetup;
  speed_mps: Float64Array;
  /** The drive as set (throttle, pedal assist, rider effort) at each speed. */
  drive: SteadyCurve;
  /** Holding each speed: target and limit = the speed, so the drive eases (or brakes) to the load. */
  hold: SteadyCurve;
  /** Per speed: 1 where the drive can hold it (the hold point's v̇ is 0), 0 where it falls short. */
  holdable: Uint8Array;
  /** Where the drive as set meets the load. 'none': the bike slows at every speed; 'above': it is still faster at the search limit. */
  steady: { status: SteadyStatus; speed_mps: number | null; point: SteadyPoint };
}

export class PerfCurveError extends Error {
  override name = 'PerfCurveError';
  constructor(
    readonly field: string,
    message: string,
  ) {
    super(message);
  }
}

const checkedCores = new WeakSet<EbikeCore>();

function checkLayout(core: EbikeCore): void {
  if (checkedCores.has(core)) return;
  const x = core.exports;
  const names = Array.from({ length: x.plant_steady_count() }, (_, k) => core.cString(x.plant_steady_name(k)));
  if (names.join(',') !== STEADY_FIELDS.join(',')) {
    throw new Error(`perfCurves: the wasm's steady fields (${names.join(', ')}) are not STEADY_FIELDS; rebuild with npm run build:wasm`);
  }
  checkedCores.add(core);
}

function finiteIn(field: string, v: unknown, lo: number, hi: number, what: string): number {
  if (typeof v !== 'number' || !Number.isFinite(v) || v < lo || v > hi) {
    throw new PerfCurveError(field, `${field}: ${JSON.stringify(v)} is not ${what} (${lo} to ${hi})`);
  }
  return v;
}

export function curveSpeeds(options: PerfCurveOptions = {}): Float64Array {
  if (options.speeds_mps !== undefined) {
    const list = options.speeds_mps;
    if (!Array.isArray(list) || list.length === 0 || list.length > MAX_CURVE_POINTS) {
      throw new PerfCurveError('speeds_mps', `speeds_mps must list 1 to ${MAX_CURVE_POINTS} speeds`);
    }
    return Float64Array.from(list, (v, k) => {
      finiteIn(`speeds_mps[${k}]`, v, 0, MAX_CURVE_SPEED_MPS, 'a speed in m/s');
      if (!(v > 0)) throw new PerfCurveError(`speeds_mps[${k}]`, `speeds_mps[${k}]: a curve starts above 0 m/s`);
      return v;
    });
  }
  const lo = finiteIn('v_min_mps', options.v_min_mps ?? 0.5, 0, MAX_CURVE_SPEED_MPS, 'a speed in m/s');
  const hi = finiteIn('v_max_mps', options.v_max_mps ?? 15, 0, MAX_CURVE_SPEED_MPS, 'a speed in m/s');
  const n = finiteIn('points', options.points ?? 60, 2, MAX_CURVE_POINTS, 'a number of points');
  if (!Number.isInteger(n)) throw new PerfCurveError('points', `points: ${n} is not a whole number`);
  if (!(lo > 0) || !(hi > lo)) throw new PerfCurveError('v_min_mps', `speeds: need 0 < v_min_mps (${lo}) < v_max_mps (${hi})`);
  return Float64Array.from({ length: n }, (_, k) => (k === n - 1 ? hi : lo + ((hi - lo) * k) / (n - 1)));
}

function toPoint(values: Float64Array): SteadyPoint {
  const p = Object.create(null) as SteadyPoint;
  STEADY_FIELDS.forEach((name, k) => (p[name] = values[k]));
  return p;
}

/** The set-up's settings as the curve plant takes them: road model, preset, overrides, throttle, wind. */
export function setupSettings(setup: PerfSetup): Settings {
  const s: Settings = { ...(setup.preset ? presetSettings(setup.preset) : {}), ...(setup.settings ?? {}), model_variant: 2 };
  if (setup.throttle !== undefined) s.throttle = finiteIn('throttle', setup.throttle, 0, 1, 'a throttle');
  if (setup.headwind_mps !== undefined) s.headwind_mps = finiteIn('headwind_mps', setup.headwind_mps, -30, 30, 'a headwind in m/s');
  return s;
}

/** A road-model plant for the set-up on a constant grade, at its start state. The caller destroys it. */
export function setupPlant(core: EbikeCore, setup: PerfSetup): Plant {
  const grade = finiteIn('grade', setup.grade, -1, 1, 'a grade as rise over run');
  const plant = new Plant(core, { model_variant: 2 });
  try {
    plant.setMany(setupSettings(setup));
    plant.setGradeTable([0], [Math.atan(grade)]);
    plant.reset();
    return plant;
  } catch (e) {
    plant.destroy();
    throw e;
  }
}

/** The curves of one set-up (see the header). Throws PerfCurveError or PlantInputError naming a bad field. */
export function perfCurves(core: EbikeCore, setup: PerfSetup, options: PerfCurveOptions = {}): PerfCurves {
  checkLayout(core);
  const speeds = curveSpeeds(options);
  const vSearch = finiteIn('steady_search_max_mps', options.steady_search_max_mps ?? MAX_CURVE_SPEED_MPS, 0.1, MAX_CURVE_SPEED_MPS, 'a speed in m/s');
  const plant = setupPlant(core, setup);
  try {
    return curvesOn(plant, setup, speeds, vSearch);
  } finally {
    plant.destroy();
  }
}

/** The curves on a plant already set up (and in the state to evaluate at), e.g. mid-ride. */
export function curvesOn(plant: Plant, setup: PerfSetup, speeds: Float64Array, vSearch = MAX_CURVE_SPEED_MPS, flags = 0): PerfCurves {
  checkLayout(plant.core);
  const n = speeds.length;
  const newCurve = () => {
    const c = Object.create(null) as SteadyCurve;
    for (const f of STEADY_FIELDS) c[f] = new Float64Array(n);
    return c;
  };
  const drive = newCurve();
  const hold = newCurve();
  const holdable = new Uint8Array(n);
  for (let k = 0; k < n; k++) {
    const d = plant.steadyPoint(speeds[k], flags);
    const h = plant.steadyPoint(speeds[k], flags | 1);
    STEADY_FIELDS.forEach((f, j) => {
      drive[f][k] = d[j];
      hold[f][k] = h[j];
    });
    // The hold point balances exactly (v̇ = 0 to rounding) unless the drive falls short.
    holdable[k] = Math.abs(h[1]) <= 1e-9 ? 1 : 0;
  }
  const { code, values } = plant.steadySpeed(vSearch, flags);
  const status: SteadyStatus = code === 1 ? 'found' : code === 2 ? 'above' : 'none';
  return { setup, speed_mps: speeds, drive, hold, holdable, steady: { status, speed_mps: status === 'found' ? values[0] : null, point: toPoint(values) } };
}

/** Up to MAX_SETUPS set-ups on the same speeds, for overlays. */
export function perfCurveSets(core: EbikeCore, setups: readonly PerfSetup[], options: PerfCurveOptions = {}): PerfCurves[] {
  if (!Array.isArray(setups) || setups.length === 0 || setups.length > MAX_SETUPS) {
    throw new PerfCurveError('setups', `give 1 to ${MAX_SETUPS} set-ups to overlay (got ${Array.isArray(setups) ? setups.length : typeof setups})`);
  }
  return setups.map((s) => perfCurves(core, s, options));
}

/** A ride's operating points, to draw on the curves: one per recorded row where the bike moves. */
export interface OperatingPoints {
  speed_mps: Float64Array;
  battery_power_w: Float64Array;
  battery_current_a: Float64Array;
  /** Rise over run at each point, so a view can keep the points near the curve's grade. */
  grade: Float64Array;
  time_s: Float64Array;
}

/** Rows below this speed are left out: a standstill has no place on a curve against speed. */
export const OPERATING_MIN_SPEED_MPS = 0.1;

export function operatingPoints(series: Series): OperatingPoints {
  const col = (name: string) => {
    const k = series.columns.indexOf(name as (typeof series.columns)[number]);
    if (k < 0) throw new PerfCurveError('series', `the ride's series has no column ${name}`);
    return k;
  };
  const cs = series.columns.length;
  // (The series' motor_power_w is the motor's electromagnetic power, before its no-load loss, so
  // it is not the curves' motor_thrust_n · v: battery power and current are what both share.)
  const [cv, cu, ci, cg, ct] = ['speed_mps', 'voltage_v', 'current_a', 'grade_rad', 'time_s'].map(col);
  const rows: number[] = [];
  for (let r = 0; r < series.rows; r++) if (series.data[r * cs + cv] >= OPERATING_MIN_SPEED_MPS) rows.push(r);
  const pick = (f: (base: number) => number) => Float64Array.from(rows, (r) => f(r * cs));
  return {
    speed_mps: pick((b) => series.data[b + cv]),
    battery_power_w: pick((b) => series.data[b + cu] * series.data[b + ci]),
    battery_current_a: pick((b) => series.data[b + ci]),
    grade: pick((b) => Math.tan(series.data[b + cg])),
    time_s: pick((b) => series.data[b + ct]),
  };
}

export { PlantInputError };
