/**
 * Typed TypeScript face of the C plant (native/plant.c, figures 4.15/4.16).
 * Settings and outputs are addressed by the unit-carrying names of native/plant.h;
 * outputs are read through a Float64Array over wasm memory, so stepping and
 * reading allocate nothing.
 */
import type { EbikeCore } from './wasm/ebikeCore.ts';
import { OUTPUTS, SERIES_COLUMNS, SETTINGS } from './plantLayout.generated.ts';

export type SettingName = (typeof SETTINGS)[number]['name'];
export type OutputName = (typeof OUTPUTS)[number];
export type SeriesColumn = (typeof SERIES_COLUMNS)[number];
export type Settings = Partial<Record<SettingName, number>>;

/** drive_mode values in order; 'open' (3) is the board's relays all open: no current (native/plant.h). */
export const DRIVE_MODES = ['battery', 'regen', 'manual', 'open'] as const;
export type DriveMode = (typeof DRIVE_MODES)[number];
export const MODEL_VARIANTS = ['thesis', 'corrected', 'road'] as const;
export type ModelVariant = (typeof MODEL_VARIANTS)[number];

export const STATUS = ['running', 'voltage-low', 'voltage-high', 'distance', 'time', 'stalled', 'numeric-error', 'walk'] as const;
export type PlantStatus = (typeof STATUS)[number];

const settingIndex = new Map<string, number>(SETTINGS.map((s, i) => [s.name, i]));
const outputIndex = new Map<string, number>(OUTPUTS.map((o, i) => [o, i]));

export const settingId = (name: SettingName): number => settingIndex.get(name)!;
export const outputId = (name: OutputName): number => outputIndex.get(name)!;
export const settingInfo = (name: SettingName) => SETTINGS[settingId(name)];

/** A refused setting or grade table; the message names the field and the range. */
export class PlantInputError extends Error {
  override name = 'PlantInputError';
}

export interface Series {
  columns: readonly SeriesColumn[];
  rows: number;
  /** Row-major copy: value of column c in row r is data[r * columns.length + c]. */
  data: Float64Array;
}

/** plant_motor_point's answer: torque after no-load losses, both powers, and the efficiency of whichever way power flows. */
export interface MotorPoint {
  torque_nm: number;
  mech_power_w: number;
  elec_power_w: number;
  efficiency: number;
}

export class Plant {
  readonly core: EbikeCore;
  /** The C plant in wasm memory, for native functions that take it (rig_advance, board.ts). */
  readonly ptr: number;
  private outView: Float64Array;
  /**
   * The plant's settings array read in place (plant_settings: PLANT_NSETTINGS doubles in id
   * order), so reading one costs no wasm call: a sweep reads every setting twice a ride.
   */
  private setView: Float64Array;

  constructor(core: EbikeCore, settings: Settings = {}) {
    this.core = core;
    this.ptr = core.exports.plant_create();
    if (!this.ptr) throw new Error('plant_create failed: out of wasm memory');
    this.outView = this.core.f64(core.exports.plant_outputs(this.ptr), OUTPUTS.length);
    this.setView = this.core.f64(core.exports.plant_settings(this.ptr), SETTINGS.length);
    this.setMany(settings);
    this.reset();
  }

  /** Takes effect at the next step; a refused value leaves the old one in place. */
  set(name: SettingName, value: number): void {
    const id = settingIndex.get(name);
    if (id === undefined) throw new PlantInputError(`unknown setting "${name}"`);
    if (this.core.exports.plant_set(this.ptr, id, value) !== 0) throw new PlantInputError(this.error());
  }

  /**
   * Several settings as one change (plant_set_many): all or nothing, the cross-field rules judged on
   * the new combination, and the model sees it once, so no stop rule fires on a half-changed bike.
   */
  setMany(settings: Settings): void {
    const entries = Object.entries(settings);
    const ids = entries.map(([name]) => {
      const id = settingIndex.get(name);
      if (id === undefined) throw new PlantInputError(`unknown setting "${name}"`);
      return id;
    });
    const n = ids.length;
    if (n === 0) return;
    const x = this.core.exports;
    // Values first (8-byte aligned as malloc returns), the int ids after them.
    const ptr = x.malloc(n * 12);
    if (!ptr) throw new Error('plant_set_many: out of wasm memory');
    try {
      this.core.f64(ptr, n).set(entries.map(([, v]) => v as number));
      new Int32Array(this.core.memory, ptr + n * 8, n).set(ids);
      if (x.plant_set_many(this.ptr, ptr + n * 8, ptr, n) !== 0) throw new PlantInputError(this.error());
    } finally {
      x.free(ptr);
    }
  }

  get(name: SettingName): number {
    return this.settingValues[settingId(name)];
  }

  /**
   * Every setting, in SETTINGS order, as the plant holds it now (also what rig_advance set):
   * a view over wasm memory, valid until the next call that may grow it. Read only.
   */
  get settingValues(): ArrayLike<number> {
    // Growing wasm memory detaches the old buffer, which empties every view over it.
    if (this.setView.length === 0) this.setView = this.core.f64(this.core.exports.plant_settings(this.ptr), SETTINGS.length);
    return this.setView;
  }

  /** Road angle θ (rad) against distance (m), piecewise linear; a repeated distance makes a step. */
  setGradeTable(distance_m: ArrayLike<number>, angle_rad: ArrayLike<number>): void {
    this.withTable('grade table', distance_m, angle_rad, 'angles', (xp, yp, n) => this.core.exports.plant_set_grade_table(this.ptr, xp, yp, n));
  }

  /** Road model: heading of travel (rad, compass: 0 north, π/2 east) against distance, for the map's wind. */
  setHeadingTable(distance_m: ArrayLike<number>, heading_rad: ArrayLike<number>): void {
    this.withTable('heading table', distance_m, heading_rad, 'headings', (xp, yp, n) => this.core.exports.plant_set_heading_table(this.ptr, xp, yp, n));
  }

  /** Road model: rolling coefficient crr[k] from distance_m[k] on; before the first, the setting crr. */
  setSurfaceTable(distance_m: ArrayLike<number>, crr: ArrayLike<number>): void {
    this.withTable('surface table', distance_m, crr, 'coefficients', (xp, yp, n) => this.core.exports.plant_set_surface_table(this.ptr, xp, yp, n));
  }

  /** Road model: stop signs at these distances (m, increasing). */
  setStops(distance_m: ArrayLike<number>): void {
    this.withTable('stops', distance_m, distance_m, 'distances', (xp, _yp, n) => this.core.exports.plant_set_stops(this.ptr, xp, n));
  }

  /** Road model: the pack's open-circuit voltage at a state of charge with the present settings. */
  batteryOcv(soc: number): number {
    return this.core.exports.plant_battery_ocv(this.ptr, soc);
  }

  /** Road model: the motor at a wheel speed and motor current, at its present winding temperature. */
  motorPoint(omega_radps: number, current_a: number): MotorPoint {
    const x = this.core.exports;
    const out = x.malloc(4 * 8);
    try {
      x.plant_motor_point(this.ptr, omega_radps, current_a, out);
      const [torque_nm, mech_power_w, elec_power_w, efficiency] = this.core.f64(out, 4);
      return { torque_nm, mech_power_w, elec_power_w, efficiency };
    } finally {
      x.free(out);
    }
  }

  /**
   * Road model: every element at speed_mps with the present settings, road and state, riding
   * forward (native/road_steady.h; fields in plant_steady_name order, see perfCurves.ts).
   * flags: 1 hold the speed, 2 the RC pair at its present voltage instead of settled.
   */
  steadyPoint(speed_mps: number, flags = 0): Float64Array {
    return this.withSteadyOut((out) => {
      if (this.core.exports.plant_steady_point(this.ptr, speed_mps, flags, out) !== 0) throw new PlantInputError(this.error());
      return 0;
    }).values;
  }

  /** Road model: the lowest speed up to v_max_mps where drive meets load (1 found, 0 none, 2 faster than v_max_mps), with its point. */
  steadySpeed(v_max_mps: number, flags = 0): { code: number; values: Float64Array } {
    return this.withSteadyOut((out) => {
      const code = this.core.exports.plant_steady_speed(this.ptr, v_max_mps, flags, out);
      if (code < 0) throw new PlantInputError(this.error());
      return code;
    });
  }

  private withSteadyOut(call: (out: number) => number): { code: number; values: Float64Array } {
    const x = this.core.exports;
    const n = x.plant_steady_count();
    const out = x.malloc(n * 8);
    try {
      const code = call(out);
      return { code, values: this.core.f64(out, n).slice() };
    } finally {
      x.free(out);
    }
  }

  /** Copies two equal-length arrays into wasm memory for one table call; a refusal carries the plant's message. */
  private withTable(
    what: string,
    x: ArrayLike<number>,
    y: ArrayLike<number>,
    yName: string,
    call: (xp: number, yp: number, n: number) => number,
  ): void {
    const n = x.length;
    if (y.length !== n) throw new PlantInputError(`${what}: ${n} distances but ${y.length} ${yName}`);
    const e = this.core.exports;
    const bytes = Math.max(1, n) * 8;
    const xp = e.malloc(bytes);
    const yp = e.malloc(bytes);
    try {
      this.core.f64(xp, n).set(Array.from(x));
      this.core.f64(yp, n).set(Array.from(y));
      if (call(xp, yp, n) !== 0) throw new PlantInputError(this.error());
    } finally {
      e.free(xp);
      e.free(yp);
    }
  }

  reset(): void {
    this.core.exports.plant_reset(this.ptr);
  }

  /** One fixed step (the plant splits it internally at events and grade breakpoints). */
  stepFixed(dt_s: number): PlantStatus {
    return STATUS[this.core.exports.plant_step_fixed(this.ptr, dt_s)];
  }

  advanceFixed(dt_s: number, steps: number): PlantStatus {
    return STATUS[this.core.exports.plant_advance_fixed(this.ptr, dt_s, steps)];
  }

  /** Error-controlled integration until t_end_s or the run's end. */
  advanceAdaptive(t_end_s = Number.MAX_VALUE): PlantStatus {
    return STATUS[this.core.exports.plant_advance_adaptive(this.ptr, t_end_s)];
  }

  /** Record a row every interval_s (0 = off) from the dense output, plus the final state. */
  record(interval_s: number): void {
    if (this.core.exports.plant_record(this.ptr, interval_s) !== 0) throw new PlantInputError(this.error());
  }

  series(): Series {
    const x = this.core.exports;
    const rows = x.plant_series_rows(this.ptr);
    const cols = SERIES_COLUMNS.length;
    const ptr = x.plant_series(this.ptr);
    const data = rows > 0 ? this.core.f64(ptr, rows * cols).slice() : new Float64Array(0);
    return { columns: SERIES_COLUMNS, rows, data };
  }

  get status(): PlantStatus {
    return STATUS[this.core.exports.plant_status_of(this.ptr)];
  }

  /** Every output, in OUTPUTS order; the same array object until wasm memory grows. */
  get outputs(): Float64Array {
    // The array moves when wasm memory grows, and when model_variant switches models (each has its own).
    const ptr = this.core.exports.plant_outputs(this.ptr);
    if (this.outView.buffer !== this.core.memory || this.outView.byteOffset !== ptr) {
      this.outView = this.core.f64(ptr, OUTPUTS.length);
    }
    return this.outView;
  }

  read(name: OutputName): number {
    return this.outputs[outputIndex.get(name)!];
  }

  error(): string {
    return this.core.cString(this.core.exports.plant_error(this.ptr));
  }

  destroy(): void {
    this.core.exports.plant_destroy(this.ptr);
  }
}
