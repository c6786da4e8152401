/**
 * The ride scheduler of the dashboard: plays one ride of the wasm plant against a
 * wall clock, PhET style. advance(wallDt_s) adds wallDt_s · warp to an accumulator
 * and takes as many fixed physics steps of dt_s as fit; the remainder waits for the
 * next frame. Every step has the same length whatever the frame rate or the warp,
 * so a ride played at any speed, in any slicing of frames, ends bit for bit where
 * runRide(…, { integrator: 'fixed', dt_s }) ends, and "to the end" is runRide's
 * adaptive integration.
 *
 * The scheduler only decides when and how many steps to take. Physics, events and
 * the validation of settings stay in the plant (native/plant.c): it splits steps at
 * events itself. Inputs changed mid-ride are queued and written to the plant at the
 * next step boundary, since a step is one plant call and nothing can enter it.
 *
 * With the firmware attached (setFirmware, or options.firmware), the prototype board runs in
 * the loop (boardCoupling.ts): fixed steps go through rig_advance, and each snapshot carries
 * the board's state and every protocol byte it sent since the last one.
 *
 * A ride is one model (models.ts; by default the one its model_variant setting names): its
 * series columns are the snapshots' columns, and its road (rideRoad.ts) is applied as the
 * CLI applies it. Changes made mid-ride are recorded as marks, in snapshots and the summary.
 *
 * Pure on purpose: no Worker, no DOM, no timers. The Worker adapter
 * (schedulerProtocol.ts, worker/simWorker.ts) drives it, and a batch explorer can
 * run thousands of them side by side, one plant each.
 */
import {
  BoardCoupling,
  checkFirmware,
  FIRMWARE_OWNED_SETTINGS,
  isFirmwareOwned,
  MAX_BOARD_RX_BYTES,
  type BoardSnapshot,
  type FirmwareOptions,
  type FirmwareStatus,
} from './boardCoupling.ts';
import type { ModelDescription } from './models.ts';
import { OUTPUTS, SETTINGS } from './plantLayout.generated.ts';
import { outputId, Plant, PlantInputError, type PlantStatus, type SeriesColumn, type SettingName, type Settings } from './plant.ts';
import { applyRoad, type RideRoad } from './rideRoad.ts';
import { checkRideSpec, roadField, settingEntries, type RideSpec } from './rideSpec.ts';
import { DEFAULT_DT_S, summarize, type Integrator, type RideMark, type RouteInfo, type RunSummary } from './run.ts';
import { SchedulerInputError } from './schedulerInputError.ts';
import { selectColumns } from './seriesColumns.ts';
import type { EbikeCore } from './wasm/ebikeCore.ts';

export {
  FIRMWARE_OWNED_SETTINGS,
  MAX_BOARD_RX_BYTES,
  MAX_BOARD_TX_BYTES_PER_SNAPSHOT,
  type BoardSnapshot,
  type FirmwareOptions,
  type FirmwareStatus,
} from './boardCoupling.ts';
export { SchedulerInputError } from './schedulerInputError.ts';
export type { RideSpec } from './rideSpec.ts';

export const WARP_MIN = 1;
export const WARP_MAX = 1000;
/** Enough for a smooth strip chart at 60 frames/s; bounded so 1000× costs the page what 1× does. */
export const DEFAULT_MAX_ROWS_PER_SNAPSHOT = 64;
export const DEFAULT_TO_END_INTERVAL_S = 1;
export const DEFAULT_TO_END_MAX_ROWS = 2048;
/**
 * Three 1/60 s frames should make one 0.05 s step although their float sum falls a
 * hair short; taking a step 1e-9 of a step early changes when it runs, never what it computes.
 */
const STEP_FIT_SLACK = 1e-9;
/** plant_advance_fixed counts steps in a C int; one huge frame can owe more. */
const MAX_STEPS_PER_PLANT_CALL = 2 ** 31 - 1;

export interface SchedulerOptions {
  /** The fixed physics step. */
  dt_s?: number;
  /** Rows per snapshot from advance() and step(), whatever the warp. */
  maxRowsPerSnapshot?: number;
  /** Wall time one advance() may count; more is dropped (a tab back from the background). Default: no limit. */
  maxWallDt_s?: number;
  /**
   * runToEnd() records a row this often (sim time) from the adaptive integrator's dense
   * output (0: only the final state). Recording leaves every state as it is; only the
   * rhs_evals counter grows by the extra evaluations the dense output needs.
   */
  toEndInterval_s?: number;
  /** ...and thins them to at most this many, evenly, keeping the last. */
  toEndMaxRows?: number;
  /** The prototype board in the loop from the start (see setFirmware). */
  firmware?: FirmwareOptions;
}

/** What the page needs for one frame; flat typed arrays, so a Worker can transfer them. */
export interface RideSnapshot {
  columns: readonly SeriesColumn[];
  rows: number;
  /** Row-major, rows × columns.length: states since the last snapshot, evenly spaced in sim time, the last one the latest. */
  data: Float64Array;
  /** Every output (OUTPUTS order) after the last row: readouts and the energy ledger. */
  outputs: Float64Array;
  /** The series starts over here (a load or a reset): the page clears its plots. */
  restart: boolean;
  /** Which integrator produced the rows. */
  integrator: Integrator;
  playing: boolean;
  warp: number;
  status: PlantStatus;
  accumulator_s: number;
  /** Present while the firmware is attached. */
  board?: BoardSnapshot;
  /** Changes applied since the last snapshot (all of them are in the summary). */
  marks: RideMark[];
}

function positive(field: string, value: number | undefined, fallback: number, infiniteOk = false): number {
  const v = value ?? fallback;
  if (typeof v !== 'number' || !(v > 0) || (v === Infinity && !infiniteOk)) {
    throw new SchedulerInputError(field, `${field}: ${String(v)} is not a positive finite number`);
  }
  return v;
}

function wholeCount(field: string, value: number | undefined, fallback: number): number {
  const v = positive(field, value, fallback);
  if (!Number.isInteger(v)) throw new SchedulerInputError(field, `${field}: ${v} is not a whole number`);
  return v;
}

const SETTING_NAMES = new Set<string>(SETTINGS.map((s) => s.name));

/**
 * Settings written as one change (plant_set_many): a preset, a mode with its stop rules, whatever
 * one setInputs queued. All or nothing; a refusal names the field the plant's message starts with.
 */
function setOrExplain(plant: Plant, entries: readonly (readonly [SettingName, number])[]): void {
  if (entries.length === 0) return;
  try {
    plant.setMany(Object.fromEntries(entries));
  } catch (e) {
    if (e instanceof PlantInputError) {
      const named = /^([a-z0-9_]+):/.exec(e.message)?.[1];
      throw new SchedulerInputError(named && SETTING_NAMES.has(named) ? named : entries[0][0], e.message);
    }
    throw e;
  }
}

/** At most maxRows of the rows (cols values each), evenly spaced, always keeping the first and the last. */
function thinRows(data: Float64Array, rows: number, maxRows: number, cols: number): { rows: number; data: Float64Array } {
  if (rows <= maxRows) return { rows, data: data.slice(0, rows * cols) };
  const out = new Float64Array(maxRows * cols);
  for (let k = 0; k < maxRows; k++) {
    const r = maxRows === 1 ? rows - 1 : Math.round((k * (rows - 1)) / (maxRows - 1));
    out.set(data.subarray(r * cols, (r + 1) * cols), k * cols);
  }
  return { rows: maxRows, data: out };
}

export class RideScheduler {
  readonly core: EbikeCore;
  readonly dt_s: number;
  readonly maxRowsPerSnapshot: number;
  readonly maxWallDt_s: number;
  readonly toEndInterval_s: number;
  readonly toEndMaxRows: number;
  readonly model: ModelDescription;
  /** The snapshots' columns: the model's series columns. */
  readonly columns: readonly SeriesColumn[];

  private plant: Plant;
  /** Validates inputs with the plant's own rules without touching the ride. */
  private readonly checker: Plant;
  /** Every setting as loaded, so reset() rebuilds the start exactly as runRide does. */
  private readonly startSettings: Settings;
  private readonly road: RideRoad;
  private readonly route: RouteInfo | undefined;
  private readonly startPreset: string | undefined;
  private preset: string | undefined;
  private pending = new Map<SettingName, number>();
  /** A preset chosen since the last step, and the inputs it queued (marked as one change). */
  private pendingPreset: { id: string; names: Set<string> } | undefined;
  private marks: RideMark[] = [];
  private marksSent = 0;
  private readonly cols: number;
  private readonly seriesOutputIds: number[];
  private rowBuffer: Float64Array;
  private _playing = false;
  private _warp = 1;
  private _accumulator_s = 0;
  private restartPending = true;
  private fw: BoardCoupling | undefined;

  constructor(core: EbikeCore, ride: RideSpec, options: SchedulerOptions = {}) {
    this.core = core;
    this.dt_s = positive('dt_s', options.dt_s, DEFAULT_DT_S);
    this.maxRowsPerSnapshot = wholeCount('maxRowsPerSnapshot', options.maxRowsPerSnapshot, DEFAULT_MAX_ROWS_PER_SNAPSHOT);
    this.maxWallDt_s = positive('maxWallDt_s', options.maxWallDt_s, Infinity, true);
    this.toEndInterval_s =
      options.toEndInterval_s === 0 ? 0 : positive('toEndInterval_s', options.toEndInterval_s, DEFAULT_TO_END_INTERVAL_S);
    this.toEndMaxRows = wholeCount('toEndMaxRows', options.toEndMaxRows, DEFAULT_TO_END_MAX_ROWS);
    const checked = checkRideSpec(ride);
    this.road = checked.road;
    const entries = checked.settings;
    this.model = checked.model;
    this.columns = this.model.seriesColumns;
    this.cols = this.columns.length;
    this.seriesOutputIds = this.columns.map((c) => outputId(c));
    this.startPreset = this.preset = checked.preset;
    this.route = checked.route;
    this.checker = this.model.create(core);
    let plant: Plant | undefined;
    try {
      plant = this.model.create(core);
      setOrExplain(plant, entries.filter(([name]) => name !== 'model_variant'));
      this.startSettings = Object.fromEntries(SETTINGS.map((s) => [s.name, plant!.get(s.name)]));
      plant.destroy();
      plant = undefined;
      this.plant = this.freshPlant();
    } catch (e) {
      plant?.destroy();
      this.checker.destroy();
      throw e;
    }
    this.rowBuffer = new Float64Array(this.maxRowsPerSnapshot * this.cols);
    if (options.firmware !== undefined) {
      try {
        this.attach(options.firmware);
      } catch (e) {
        this.destroy();
        throw e;
      }
    }
  }

  /** The same construction as runModelRide, so a ride from here is the CLI's ride. */
  private freshPlant(): Plant {
    const plant = this.model.create(this.core, this.startSettings);
    try {
      applyRoad(plant, this.road);
      plant.reset();
      plant.record(0);
      return plant;
    } catch (e) {
      plant.destroy();
      if (e instanceof PlantInputError) throw new SchedulerInputError(roadField(e.message), e.message);
      throw e;
    }
  }

  get playing(): boolean {
    return this._playing;
  }

  get warp(): number {
    return this._warp;
  }

  /** Sim time owed to the plant but shorter than a step. */
  get accumulator_s(): number {
    return this._accumulator_s;
  }

  get status(): PlantStatus {
    return this.plant.status;
  }

  get running(): boolean {
    return this.plant.status === 'running';
  }

  /** Steps still change something: running, or (board attached) standing stalled while the board may act. */
  private get live(): boolean {
    const st = this.plant.status;
    return st === 'running' || (this.fw !== undefined && st === 'stalled');
  }

  private readonly isLive = (): boolean => this.live;

  /** The board attached, or undefined. */
  get firmware(): FirmwareStatus | undefined {
    return this.fw?.status;
  }

  /** The attached board itself (tests and tools; the scheduler owns it). */
  get board() {
    return this.fw?.board;
  }

  /** Sim time of the rig's clock while the board is attached (it runs on while the bike stands). */
  get rigTime_s(): number | undefined {
    return this.fw?.rig.time_s;
  }

  get time_s(): number {
    return this.plant.read('time_s');
  }

  /** Live view of every output (OUTPUTS order); copy it to keep it. */
  get outputs(): Float64Array {
    return this.plant.outputs;
  }

  /** The plant's last message (a numeric error names its cause). */
  get plantError(): string {
    return this.plant.error();
  }

  /** The preset in force (the load's, or the last one chosen mid-ride). */
  get presetId(): string | undefined {
    return this.preset;
  }

  /** Settings the plant is using now (queued inputs not yet included). */
  settings(): Record<SettingName, number> {
    return Object.fromEntries(SETTINGS.map((s) => [s.name, this.plant.get(s.name)])) as Record<SettingName, number>;
  }

  /** Inputs waiting for the next step. */
  pendingInputs(): Settings {
    return Object.fromEntries(this.pending);
  }

  /** Every change made so far in this ride. */
  rideMarks(): readonly RideMark[] {
    return this.marks;
  }

  summary(integrator: Integrator = 'fixed'): RunSummary {
    return summarize(this.plant, integrator, {
      ...(this.preset !== undefined ? { preset: this.preset } : {}),
      ...(this.route !== undefined ? { route: this.route } : {}),
      marks: this.marks,
    });
  }

  /**
   * Playing an ended ride does nothing: there is no next step to take. A stalled ride
   * (at rest, nothing changing) plays, since a queued input may set it moving.
   */
  play(): void {
    this._playing = this.live || this.plant.status === 'stalled';
  }

  pause(): void {
    this._playing = false;
  }

  setWarp(warp: number): void {
    if (typeof warp !== 'number' || Number.isNaN(warp)) {
      throw new SchedulerInputError('warp', `warp: ${JSON.stringify(warp)} is not a number`);
    }
    if (!(warp >= WARP_MIN && warp <= WARP_MAX)) {
      throw new SchedulerInputError('warp', `warp: ${warp} is outside the allowed range ${WARP_MIN} to ${WARP_MAX}`);
    }
    this._warp = warp;
  }

  /**
   * Queues setting changes for the next step. All or nothing: a refused value (the
   * plant's own check, so the message names the field and its range) queues none.
   * With preset, the inputs are that preset's settings and are marked as one change.
   * The model is the load's: a different model_variant is refused (load a new ride).
   */
  setInputs(inputs: Settings, preset?: string): void {
    const entries = settingEntries(inputs);
    if (preset !== undefined && typeof preset !== 'string') {
      throw new SchedulerInputError('preset', `preset: ${JSON.stringify(preset)} is not a name`);
    }
    for (const [name, value] of entries) {
      if (name === 'model_variant' && value !== this.model.variant) {
        throw new SchedulerInputError(
          'model_variant',
          `model_variant: this ride is the ${this.model.id} model (${this.model.variant}); load a new ride to change the model`,
        );
      }
    }
    // Judged as the plant will take them: with everything it holds and everything queued, as one change.
    setOrExplain(this.checker, Object.entries({ ...this.settings(), ...this.pendingInputs(), ...Object.fromEntries(entries) }) as [SettingName, number][]);
    // With the board attached its relays and actuator own these two (the status says so).
    const taken = entries.filter(([name]) => !(this.fw && isFirmwareOwned(name)));
    for (const [name, value] of taken) this.pending.set(name, value);
    if (preset !== undefined) this.pendingPreset = { id: preset, names: new Set(taken.map(([name]) => name)) };
  }

  /**
   * Attaches the prototype board (a power-on reset with these options: relays open, the
   * actuator at the start gear), re-attaches it with new options, or detaches it. The plant
   * takes the board's drive_mode and gear_ratio at once; once detached it keeps the last ones.
   * Returns a snapshot without rows carrying the board's power-on lines.
   */
  setFirmware(options: FirmwareOptions): RideSnapshot {
    this.attach(options);
    return this.snapshot(0, 'fixed');
  }

  private attach(options: FirmwareOptions): void {
    const { enabled, options: board } = checkFirmware(options);
    // Bytes the old board sent that no snapshot carried yet still go out, before the new board's.
    const unsent = this.fw ? this.fw.detach() : { tx: [], txBytes: 0 };
    this.fw = undefined;
    if (enabled) {
      this.fw = new BoardCoupling(this.core, board, unsent);
      for (const name of FIRMWARE_OWNED_SETTINGS) this.pending.delete(name);
      this.fw.toPlant(this.plant);
      this.fw.drainTx();
    }
  }

  /** Bytes from the page's transport to the board's UART (any garbage; the board's receiver never stops). */
  boardRx(bytes: Uint8Array): void {
    if (!(bytes instanceof Uint8Array)) {
      throw new SchedulerInputError('bytes', `bytes: must be a Uint8Array (got ${bytes === null ? 'null' : typeof bytes})`);
    }
    if (bytes.length > MAX_BOARD_RX_BYTES) {
      throw new SchedulerInputError('bytes', `bytes: ${bytes.length} bytes is more than ${MAX_BOARD_RX_BYTES} in one command`);
    }
    if (!this.fw) throw new SchedulerInputError('enabled', 'boardRx: no board attached (setFirmware({ enabled: true }) first)');
    this.fw.rx(bytes);
  }

  /** One frame of wall time. Returns the rows of the steps it took (none while paused). */
  advance(wallDt_s: number): RideSnapshot {
    if (typeof wallDt_s !== 'number' || !(wallDt_s >= 0) || wallDt_s === Infinity) {
      throw new SchedulerInputError('wallDt_s', `wallDt_s: ${String(wallDt_s)} is not a finite time ≥ 0`);
    }
    if (!this._playing) return this.snapshot(0, 'fixed');
    this._accumulator_s += Math.min(wallDt_s, this.maxWallDt_s) * this._warp;
    const steps = Math.floor(this._accumulator_s / this.dt_s + STEP_FIT_SLACK);
    this._accumulator_s = Math.max(0, this._accumulator_s - steps * this.dt_s);
    return this.takeSteps(steps);
  }

  /** Exactly one physics step; pauses first, as a step button does. */
  step(): RideSnapshot {
    this._playing = false;
    return this.takeSteps(1);
  }

  /** Back to t = 0 with the settings (and preset) as loaded; queued inputs and marks are dropped, the warp kept. */
  reset(): RideSnapshot {
    const plant = this.freshPlant();
    this.plant.destroy();
    this.plant = plant;
    // What the board sent before its reset still goes out; then a power-on reset.
    this.fw?.reset(this.plant);
    this.pending.clear();
    this.pendingPreset = undefined;
    this.preset = this.startPreset;
    this.marks = [];
    this.marksSent = 0;
    this._playing = false;
    this._accumulator_s = 0;
    this.restartPending = true;
    return this.snapshot(1, 'fixed');
  }

  /**
   * The rest of the ride with the adaptive integrator, in one plant call: splitting it
   * would clip steps and change the result. From t = 0 this is runRide's adaptive ride.
   */
  runToEnd(): RideSnapshot {
    this._playing = false;
    this._accumulator_s = 0;
    this.applyPending();
    if (this.fw) {
      if (this.toEndInterval_s > 0) this.plant.record(this.toEndInterval_s);
      this.fw.runToEnd(this.plant, this.dt_s, this.isLive);
      return this.toEndSnapshot('fixed');
    }
    if (this.toEndInterval_s > 0) this.plant.record(this.toEndInterval_s);
    this.plant.advanceAdaptive();
    return this.toEndSnapshot('adaptive');
  }

  /** A snapshot without rows and without a step: the readouts now and (board attached) what the board sent. */
  flush(): RideSnapshot {
    return this.snapshot(0, 'fixed');
  }

  /** The present state as one row, e.g. right after construction. */
  current(): RideSnapshot {
    return this.snapshot(1, 'fixed');
  }

  destroy(): void {
    this.fw?.dispose();
    this.fw = undefined;
    this.plant.destroy();
    this.checker.destroy();
  }

  /** After "to the end": the recorded rows, thinned, or (no recording) the final state. */
  private toEndSnapshot(integrator: Integrator): RideSnapshot {
    if (this.toEndInterval_s === 0) return this.snapshot(1, integrator);
    const series = selectColumns(this.plant.series(), this.columns);
    this.plant.record(0);
    const thinned = thinRows(series.data, series.rows, this.toEndMaxRows, this.cols);
    return this.makeSnapshot(thinned.rows, thinned.data, integrator);
  }

  private applyPending(): void {
    if (this.pending.size === 0) return;
    const queued = [...this.pending].filter(([name]) => !(this.fw && isFirmwareOwned(name)));
    const preset = this.pendingPreset;
    this.pending.clear();
    this.pendingPreset = undefined;
    const time_s = this.plant.read('time_s');
    const distance_m = this.plant.read('distance_m');
    if (preset && preset.id !== this.preset) {
      this.marks.push({ time_s, distance_m, name: 'preset', from: this.preset ?? '', to: preset.id });
      this.preset = preset.id;
    }
    // Any write re-classifies the plant's modes and restarts its step cache, so a control that
    // re-sends an unchanged value is skipped and the ride stays bit-identical to the CLI's.
    const changed = queued.filter(([name, value]) => !Object.is(this.plant.get(name), value));
    const from = changed.map(([name]) => this.plant.get(name));
    // One write for them all: a stop rule never sees half of the old bike with half of the new.
    setOrExplain(this.plant, changed);
    changed.forEach(([name, value], k) => {
      if (!preset?.names.has(name)) this.marks.push({ time_s, distance_m, name, from: from[k], to: value });
    });
  }

  /**
   * Rows land at the ends of near-equal chunks of steps (sizes differ by at most one),
   * so they are evenly spaced in sim time and the last is the state after the last step.
   */
  private takeSteps(steps: number): RideSnapshot {
    if (steps === 0) return this.snapshot(0, 'fixed');
    this.applyPending();
    if (!this.live) return this.endRide();
    const rows = Math.min(steps, this.maxRowsPerSnapshot);
    let done = 0;
    let written = 0;
    for (let r = 1; r <= rows; r++) {
      const target = Math.floor((r * steps) / rows);
      if (this.fw) this.fw.steps(this.plant, this.dt_s, target - done, this.isLive);
      else {
        for (let left = target - done; left > 0 && this.running; left -= MAX_STEPS_PER_PLANT_CALL) {
          this.plant.advanceFixed(this.dt_s, Math.min(left, MAX_STEPS_PER_PLANT_CALL));
        }
      }
      done = target;
      this.writeRow(written++);
      if (!this.live) break;
    }
    if (!this.live) {
      this._playing = false;
      this._accumulator_s = 0;
    }
    return this.makeSnapshot(written, this.rowBuffer.slice(0, written * this.cols), 'fixed');
  }

  private endRide(): RideSnapshot {
    this._playing = false;
    this._accumulator_s = 0;
    return this.snapshot(0, 'fixed');
  }

  private writeRow(row: number): void {
    const out = this.plant.outputs;
    const n = this.cols;
    for (let c = 0; c < n; c++) this.rowBuffer[row * n + c] = out[this.seriesOutputIds[c]];
  }

  private snapshot(rows: 0 | 1, integrator: Integrator): RideSnapshot {
    if (rows === 1) this.writeRow(0);
    return this.makeSnapshot(rows, this.rowBuffer.slice(0, rows * this.cols), integrator);
  }

  private makeSnapshot(rows: number, data: Float64Array, integrator: Integrator): RideSnapshot {
    const restart = this.restartPending;
    this.restartPending = false;
    const marks = this.marks.slice(this.marksSent);
    this.marksSent = this.marks.length;
    return {
      columns: this.columns,
      rows,
      data,
      outputs: this.plant.outputs.slice(0, OUTPUTS.length),
      restart,
      integrator,
      playing: this._playing,
      warp: this._warp,
      status: this.plant.status,
      accumulator_s: this._accumulator_s,
      ...(this.fw ? { board: this.fw.snapshot() } : {}),
      marks,
    };
  }
}
