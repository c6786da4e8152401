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
 * the loop (native/rig.h): fixed steps go through rig_advance, the board's relays set the
 * plant's drive_mode and its CVT actuator's measured position the gear_ratio (user inputs
 * for those two are then ignored), and each snapshot carries the board's state and every
 * protocol byte it sent since the last one. Bytes from the page's transport reach its UART
 * through boardRx(). "To the end" then runs fixed rig steps, since the board needs every
 * 50 ms pass; frame slicing still never changes the result.
 *
 * Pure on purpose: no Worker, no DOM, no timers. The Worker adapter
 * (schedulerProtocol.ts, worker/simWorker.ts) drives it, and a batch explorer can
 * run thousands of them side by side, one plant each.
 */
import {
  Board,
  BOARD_CONTROL_PERIOD_S,
  BoardInputError,
  checkBoardOptions,
  Rig,
  type BoardAdcBits,
  type BoardOptions,
} from './board.ts';
import { OUTPUTS, SERIES_COLUMNS, SETTINGS } from './plantLayout.generated.ts';
import { outputId, Plant, PlantInputError, type PlantStatus, type SeriesColumn, type SettingName, type Settings } from './plant.ts';
import { checkGradeTable, type GradeTable } from './routes.ts';
import { DEFAULT_DT_S, summarize, type Integrator, type RunSummary } from './run.ts';
import type { EbikeCore } from './wasm/ebikeCore.ts';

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
/** Settings the board owns while it is attached: its relays and its CVT actuator set them. */
export const FIRMWARE_OWNED_SETTINGS = ['drive_mode', 'gear_ratio'] as const;
/** One boardRx command carries at most this many bytes (a UART at 115200 baud moves 11.5 kB/s). */
export const MAX_BOARD_RX_BYTES = 64 * 1024;
/** A snapshot carries at most this many bytes of board output; older whole lines beyond it are dropped (and counted). */
export const MAX_BOARD_TX_BYTES_PER_SNAPSHOT = 1024 * 1024;
/**
 * rig_advance calls cover at most this many board passes, and the board's queue (4096 bytes)
 * is drained after each: a pass sends at most about 150 bytes, so nothing overflows.
 */
const TX_PASSES_PER_RIG_CALL = 16;
/** "To the end" with the board stops once the bike stands stalled and the board has been still this long. */
const TO_END_QUIET_S = 2;
const FIRMWARE_NOTE =
  "firmware in the loop: drive_mode follows the board's relays and gear_ratio its CVT actuator's measured position; " +
  'inputs for these two are ignored. "To the end" runs fixed rig steps of dt_s (the board needs every 50 ms pass), ' +
  'not the adaptive integrator.';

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

/** setFirmware's argument (and the setFirmware command's fields). */
export interface FirmwareOptions {
  enabled: boolean;
  adc_bits?: BoardAdcBits;
  /** 1..9 */
  start_gear?: number;
}

/** The board attached, as the status reports it. */
export interface FirmwareStatus {
  enabled: true;
  adc_bits: BoardAdcBits;
  start_gear: number;
  /** Settings the board sets; inputs for them are ignored. */
  overrides: typeof FIRMWARE_OWNED_SETTINGS;
  note: string;
}

/** The board in a snapshot: its state after the last row, and what it sent. */
export interface BoardSnapshot {
  lcd: [string, string];
  /** fw_mode: 0 OFF, 1 POWER, 2 REGEN */
  mode: number;
  /** RB7..RB0; a relay is on while its bit is 0 */
  portb: number;
  /** fw_screen: 0 MAIN, 1 GEAR */
  screen: number;
  gear: number;
  setpoint_adc: number;
  position_adc: number;
  cvt_ratio: number;
  /** The plant drive_mode the relays make (0 battery, 1 regeneration, 3 open). */
  plant_mode: number;
  /** Every protocol byte the board sent since the last snapshot: whole EB1 lines (transferred). */
  tx: Uint8Array;
  /** Whole lines lost since the board was attached (its queue or a snapshot's cap overflowed). */
  tx_dropped_lines: number;
}

/** A ride: plant settings by name (docs/parameters.md) and the road. */
export interface RideSpec {
  settings: Settings;
  grade: GradeTable;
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
}

/** A refused command or input; field names what was wrong (a setting, "warp", "grade", …). */
export class SchedulerInputError extends Error {
  override name = 'SchedulerInputError';
  constructor(
    readonly field: string,
    message: string,
  ) {
    super(message);
  }
}

const COLS = SERIES_COLUMNS.length;
const seriesOutputIds = SERIES_COLUMNS.map((c) => outputId(c));
const settingNames = new Set<string>(SETTINGS.map((s) => s.name));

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

function finiteArray(field: string, value: unknown): number[] {
  if (!Array.isArray(value)) throw new SchedulerInputError(field, `${field} must be an array of numbers`);
  value.forEach((v, i) => {
    if (typeof v !== 'number' || !Number.isFinite(v)) {
      throw new SchedulerInputError(field, `${field}[${i}] is not a finite number (${JSON.stringify(v)})`);
    }
  });
  return value as number[];
}

/** Values arrive from postMessage untyped; the plant would coerce a string, so refuse it here. */
function settingEntries(settings: unknown): [SettingName, number][] {
  if (typeof settings !== 'object' || settings === null || Array.isArray(settings)) {
    throw new SchedulerInputError('settings', 'settings must be an object of setting names and numbers');
  }
  return Object.entries(settings).map(([name, value]) => {
    if (!settingNames.has(name)) throw new SchedulerInputError(name, `unknown setting "${name}"`);
    if (typeof value !== 'number') {
      throw new SchedulerInputError(name, `${name}: ${JSON.stringify(value)} is not a number`);
    }
    return [name as SettingName, value];
  });
}

/** Values arrive from postMessage untyped. */
function checkFirmware(o: unknown): { enabled: boolean; options: Required<BoardOptions> } {
  if (typeof o !== 'object' || o === null || Array.isArray(o)) {
    throw new SchedulerInputError('firmware', 'firmware must be an object { enabled, adc_bits?, start_gear? }');
  }
  const f = o as Partial<FirmwareOptions>;
  if (typeof f.enabled !== 'boolean') {
    throw new SchedulerInputError('enabled', `enabled: ${JSON.stringify(f.enabled)} is not true or false`);
  }
  try {
    return { enabled: f.enabled, options: checkBoardOptions({ adc_bits: f.adc_bits, start_gear: f.start_gear }) };
  } catch (e) {
    if (e instanceof BoardInputError) throw new SchedulerInputError(e.field, e.message);
    throw e;
  }
}

const owned = new Set<string>(FIRMWARE_OWNED_SETTINGS);
const NEWLINE = 10;

function countLines(bytes: Uint8Array): number {
  let n = 0;
  for (const b of bytes) n += b === NEWLINE ? 1 : 0;
  return n;
}

/** The board, its rig, and the bytes it sent that no snapshot has carried yet. */
interface Attached {
  board: Board;
  rig: Rig;
  options: Required<BoardOptions>;
  tx: Uint8Array[];
  txBytes: number;
  /** Lines dropped from tx for the snapshot cap, plus the board's own drops before its last reset. */
  dropped: number;
}

function setOrExplain(plant: Plant, name: SettingName, value: number): void {
  try {
    plant.set(name, value);
  } catch (e) {
    if (e instanceof PlantInputError) throw new SchedulerInputError(name, e.message);
    throw e;
  }
}

/** At most maxRows of the rows, evenly spaced, always keeping the first and the last. */
function thinRows(data: Float64Array, rows: number, maxRows: number): { rows: number; data: Float64Array } {
  if (rows <= maxRows) return { rows, data: data.slice(0, rows * COLS) };
  const out = new Float64Array(maxRows * COLS);
  for (let k = 0; k < maxRows; k++) {
    const r = maxRows === 1 ? rows - 1 : Math.round((k * (rows - 1)) / (maxRows - 1));
    out.set(data.subarray(r * COLS, (r + 1) * COLS), k * COLS);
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

  private plant: Plant;
  /** Validates inputs with the plant's own rules without touching the ride. */
  private readonly checker: Plant;
  /** Every setting as loaded, so reset() rebuilds the start exactly as runRide does. */
  private readonly startSettings: Settings;
  private readonly grade: GradeTable;
  private pending = new Map<SettingName, number>();
  private rowBuffer: Float64Array;
  private _playing = false;
  private _warp = 1;
  private _accumulator_s = 0;
  private restartPending = true;
  private fw: Attached | undefined;

  constructor(core: EbikeCore, ride: RideSpec, options: SchedulerOptions = {}) {
    this.core = core;
    this.dt_s = positive('dt_s', options.dt_s, DEFAULT_DT_S);
    this.maxRowsPerSnapshot = wholeCount('maxRowsPerSnapshot', options.maxRowsPerSnapshot, DEFAULT_MAX_ROWS_PER_SNAPSHOT);
    this.maxWallDt_s = positive('maxWallDt_s', options.maxWallDt_s, Infinity, true);
    this.toEndInterval_s =
      options.toEndInterval_s === 0 ? 0 : positive('toEndInterval_s', options.toEndInterval_s, DEFAULT_TO_END_INTERVAL_S);
    this.toEndMaxRows = wholeCount('toEndMaxRows', options.toEndMaxRows, DEFAULT_TO_END_MAX_ROWS);
    if (typeof ride !== 'object' || ride === null || typeof ride.grade !== 'object' || ride.grade === null) {
      throw new SchedulerInputError('grade', 'a ride needs settings and a grade table { distance_m, angle_rad }');
    }
    this.grade = {
      distance_m: finiteArray('grade.distance_m', ride.grade.distance_m).slice(),
      angle_rad: finiteArray('grade.angle_rad', ride.grade.angle_rad).slice(),
    };
    checkGradeTable(this.grade, 'grade');
    const entries = settingEntries(ride.settings);
    this.checker = new Plant(core);
    let plant: Plant | undefined;
    try {
      plant = new Plant(core);
      for (const [name, value] of entries) setOrExplain(plant, name, value);
      this.startSettings = Object.fromEntries(SETTINGS.map((s) => [s.name, plant!.get(s.name)]));
      plant.destroy();
      plant = undefined;
      this.plant = this.freshPlant();
    } catch (e) {
      plant?.destroy();
      this.checker.destroy();
      throw e;
    }
    this.rowBuffer = new Float64Array(this.maxRowsPerSnapshot * COLS);
    if (options.firmware !== undefined) {
      try {
        this.attach(options.firmware);
      } catch (e) {
        this.destroy();
        throw e;
      }
    }
  }

  /** The same construction as runRide, so a ride from here is the CLI's ride. */
  private freshPlant(): Plant {
    const plant = new Plant(this.core);
    try {
      plant.setMany(this.startSettings);
      plant.setGradeTable(this.grade.distance_m, this.grade.angle_rad);
      plant.reset();
      plant.record(0);
      return plant;
    } catch (e) {
      plant.destroy();
      if (e instanceof PlantInputError) throw new SchedulerInputError('grade', e.message);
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

  /** The board attached, or undefined. */
  get firmware(): FirmwareStatus | undefined {
    if (!this.fw) return undefined;
    return { enabled: true, ...this.fw.options, overrides: FIRMWARE_OWNED_SETTINGS, note: FIRMWARE_NOTE };
  }

  /** The attached board itself (tests and tools; the scheduler owns it). */
  get board(): Board | undefined {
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

  /** Settings the plant is using now (queued inputs not yet included). */
  settings(): Record<SettingName, number> {
    return Object.fromEntries(SETTINGS.map((s) => [s.name, this.plant.get(s.name)])) as Record<SettingName, number>;
  }

  /** Inputs waiting for the next step. */
  pendingInputs(): Settings {
    return Object.fromEntries(this.pending);
  }

  summary(integrator: Integrator = 'fixed'): RunSummary {
    return summarize(this.plant, integrator);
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
   */
  setInputs(inputs: Settings): void {
    const entries = settingEntries(inputs);
    for (const [name, value] of entries) setOrExplain(this.checker, name, value);
    // With the board attached its relays and actuator own these two (the status says so).
    for (const [name, value] of entries) if (!(this.fw && owned.has(name))) this.pending.set(name, value);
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
    this.drainTx();
    const unsent = this.fw ? { tx: this.fw.tx, txBytes: this.fw.txBytes } : { tx: [], txBytes: 0 };
    if (this.fw) {
      this.fw.rig.dispose();
      this.fw.board.dispose();
      this.fw = undefined;
    }
    if (enabled) {
      const b = new Board(this.core, board);
      this.fw = { board: b, rig: new Rig(this.core), options: board, ...unsent, dropped: 0 };
      for (const name of FIRMWARE_OWNED_SETTINGS) this.pending.delete(name);
      this.boardToPlant();
      this.drainTx();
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
    this.fw.board.rx(bytes);
    this.drainTx();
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

  /** Back to t = 0 with the settings as loaded; queued inputs are dropped, the warp kept. */
  reset(): RideSnapshot {
    const plant = this.freshPlant();
    this.plant.destroy();
    this.plant = plant;
    if (this.fw) {
      // What the board sent before its reset still goes out; then a power-on reset.
      this.drainTx();
      this.fw.dropped += this.fw.board.txDropped_lines;
      this.fw.board.reset();
      this.fw.rig.reset();
      this.boardToPlant();
      this.drainTx();
    }
    this.pending.clear();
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
    if (this.fw) return this.runToEndWithBoard();
    if (this.toEndInterval_s === 0) {
      this.plant.advanceAdaptive();
      return this.snapshot(1, 'adaptive');
    }
    this.plant.record(this.toEndInterval_s);
    this.plant.advanceAdaptive();
    const series = this.plant.series();
    this.plant.record(0);
    const thinned = thinRows(series.data, series.rows, this.toEndMaxRows);
    return this.makeSnapshot(thinned.rows, thinned.data, 'adaptive');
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
    this.fw?.rig.dispose();
    this.fw?.board.dispose();
    this.fw = undefined;
    this.plant.destroy();
    this.checker.destroy();
  }

  /**
   * Fixed rig steps until the plant's run ends, or the bike stands stalled with nothing left
   * for the board to do (no key waiting, no dead time, the actuator at its set point, its
   * state unchanged for TO_END_QUIET_S): then only the clock would move, forever.
   */
  private runToEndWithBoard(): RideSnapshot {
    const fw = this.fw!;
    if (this.toEndInterval_s > 0) this.plant.record(this.toEndInterval_s);
    const chunk = this.rigChunkSteps();
    let quietKey = '';
    let quietSince_s = -1;
    while (this.live) {
      this.rigSteps(chunk);
      const b = fw.board;
      const still =
        this.plant.status === 'stalled' &&
        b.keysPending === 0 &&
        fw.rig.keysPending === 0 &&
        !b.waiting &&
        b.position_adc === b.setpoint_adc;
      if (!still) {
        quietSince_s = -1;
        continue;
      }
      const key = `${b.mode}|${b.portb}|${b.screen}|${b.gear}|${b.position_adc}`;
      if (key !== quietKey || quietSince_s < 0) {
        quietKey = key;
        quietSince_s = fw.rig.time_s;
      } else if (fw.rig.time_s - quietSince_s >= TO_END_QUIET_S) {
        break;
      }
    }
    if (this.toEndInterval_s === 0) return this.snapshot(1, 'fixed');
    const series = this.plant.series();
    this.plant.record(0);
    const thinned = thinRows(series.data, series.rows, this.toEndMaxRows);
    return this.makeSnapshot(thinned.rows, thinned.data, 'fixed');
  }

  /** Steps per rig_advance call, so the board's queue is drained before it can overflow. */
  private rigChunkSteps(): number {
    return Math.max(1, Math.floor((TX_PASSES_PER_RIG_CALL * BOARD_CONTROL_PERIOD_S) / this.dt_s + STEP_FIT_SLACK));
  }

  /** steps fixed steps through the rig, draining the board's output as they go. */
  private rigSteps(steps: number): void {
    const fw = this.fw!;
    const chunk = this.rigChunkSteps();
    for (let left = steps; left > 0 && this.live; left -= chunk) {
      fw.rig.advance(this.plant, fw.board, this.dt_s, Math.min(left, chunk));
      this.drainTx();
    }
  }

  /** The board's relays and actuator into the plant now (attach, reset); as a pass writes them, only when changed. */
  private boardToPlant(): void {
    const b = this.fw!.board;
    if (this.plant.get('drive_mode') !== b.plant_mode) setOrExplain(this.plant, 'drive_mode', b.plant_mode);
    if (this.plant.get('gear_ratio') !== b.cvt_ratio) setOrExplain(this.plant, 'gear_ratio', b.cvt_ratio);
  }

  private drainTx(): void {
    const fw = this.fw;
    if (!fw) return;
    const bytes = fw.board.takeTx();
    if (bytes.length === 0) return;
    fw.tx.push(bytes);
    fw.txBytes += bytes.length;
    // Each piece is whole lines (takeTx drains the board's whole queue), so dropping pieces keeps lines whole.
    while (fw.txBytes > MAX_BOARD_TX_BYTES_PER_SNAPSHOT && fw.tx.length > 1) {
      const old = fw.tx.shift()!;
      fw.txBytes -= old.length;
      fw.dropped += countLines(old);
    }
  }

  private boardSnapshot(): BoardSnapshot | undefined {
    const fw = this.fw;
    if (!fw) return undefined;
    this.drainTx();
    const tx = new Uint8Array(fw.txBytes);
    let at = 0;
    for (const piece of fw.tx) {
      tx.set(piece, at);
      at += piece.length;
    }
    fw.tx = [];
    fw.txBytes = 0;
    const b = fw.board;
    return {
      lcd: b.lcdRows(),
      mode: b.mode,
      portb: b.portb,
      screen: b.screen,
      gear: b.gear,
      setpoint_adc: b.setpoint_adc,
      position_adc: b.position_adc,
      cvt_ratio: b.cvt_ratio,
      plant_mode: b.plant_mode,
      tx,
      tx_dropped_lines: fw.dropped + b.txDropped_lines,
    };
  }

  private applyPending(): void {
    if (this.pending.size === 0) return;
    const queued = [...this.pending].filter(([name]) => !(this.fw && owned.has(name)));
    this.pending.clear();
    // Any write re-classifies the plant's modes and restarts its step cache, so a control that
    // re-sends an unchanged value is skipped and the ride stays bit-identical to the CLI's.
    for (const [name, value] of queued) if (!Object.is(this.plant.get(name), value)) setOrExplain(this.plant, name, value);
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
      if (this.fw) this.rigSteps(target - done);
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
    return this.makeSnapshot(written, this.rowBuffer.slice(0, written * COLS), 'fixed');
  }

  private endRide(): RideSnapshot {
    this._playing = false;
    this._accumulator_s = 0;
    return this.snapshot(0, 'fixed');
  }

  private writeRow(row: number): void {
    const out = this.plant.outputs;
    for (let c = 0; c < COLS; c++) this.rowBuffer[row * COLS + c] = out[seriesOutputIds[c]];
  }

  private snapshot(rows: 0 | 1, integrator: Integrator): RideSnapshot {
    if (rows === 1) this.writeRow(0);
    return this.makeSnapshot(rows, this.rowBuffer.slice(0, rows * COLS), integrator);
  }

  private makeSnapshot(rows: number, data: Float64Array, integrator: Integrator): RideSnapshot {
    const restart = this.restartPending;
    this.restartPending = false;
    return {
      columns: SERIES_COLUMNS,
      rows,
      data,
      outputs: this.plant.outputs.slice(0, OUTPUTS.length),
      restart,
      integrator,
      playing: this._playing,
      warp: this._warp,
      status: this.plant.status,
      accumulator_s: this._accumulator_s,
      ...(this.fw ? { board: this.boardSnapshot() } : {}),
    };
  }
}
