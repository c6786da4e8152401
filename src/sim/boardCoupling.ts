/**
 * The prototype board in the loop with a plant (native/rig.h), as the ride scheduler uses it:
 * the board and its rig, stepping through rig_advance, and the protocol bytes the board sent
 * that no snapshot has carried yet. The board's relays set the plant's drive_mode and its CVT
 * actuator's measured position the gear_ratio; inputs for those two are then ignored.
 */
import { Board, BOARD_CONTROL_PERIOD_S, BoardInputError, checkBoardOptions, Rig, type BoardAdcBits, type BoardOptions } from './board.ts';
import { PlantInputError, type Plant, type SettingName } from './plant.ts';
import { SchedulerInputError } from './schedulerInputError.ts';
import type { EbikeCore } from './wasm/ebikeCore.ts';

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
/** As the scheduler's: a step 1e-9 of a step early changes when it runs, never what it computes. */
const STEP_FIT_SLACK = 1e-9;
const NEWLINE = 10;
export const FIRMWARE_NOTE =
  "firmware in the loop: drive_mode follows the board's relays and gear_ratio its CVT actuator's measured position; " +
  'inputs for these two are ignored. "To the end" runs fixed rig steps of dt_s (the board needs every 50 ms pass), ' +
  'not the adaptive integrator.';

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

const owned = new Set<string>(FIRMWARE_OWNED_SETTINGS);
export const isFirmwareOwned = (name: string): boolean => owned.has(name);

/** Values arrive from postMessage untyped. */
export function checkFirmware(o: unknown): { enabled: boolean; options: Required<BoardOptions> } {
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

function countLines(bytes: Uint8Array): number {
  let n = 0;
  for (const b of bytes) n += b === NEWLINE ? 1 : 0;
  return n;
}

function setOrExplain(plant: Plant, name: SettingName, value: number): void {
  try {
    plant.set(name, value);
  } catch (e) {
    if (e instanceof PlantInputError) throw new SchedulerInputError(name, e.message);
    throw e;
  }
}

/** Bytes sent and not yet carried: they outlive a re-attach, so a new board's lines follow the old one's. */
export interface UnsentTx {
  tx: Uint8Array[];
  txBytes: number;
}

export class BoardCoupling {
  readonly board: Board;
  readonly rig: Rig;
  readonly options: Required<BoardOptions>;
  private tx: Uint8Array[];
  private txBytes: number;
  /** Lines dropped from tx for the snapshot cap, plus the board's own drops before its last reset. */
  private dropped = 0;

  constructor(core: EbikeCore, options: Required<BoardOptions>, unsent: UnsentTx = { tx: [], txBytes: 0 }) {
    this.board = new Board(core, options);
    this.rig = new Rig(core);
    this.options = options;
    this.tx = unsent.tx;
    this.txBytes = unsent.txBytes;
  }

  get status(): FirmwareStatus {
    return { enabled: true, ...this.options, overrides: FIRMWARE_OWNED_SETTINGS, note: FIRMWARE_NOTE };
  }

  /** Everything sent and not carried yet, for the board attached next; this one is then disposed. */
  detach(): UnsentTx {
    this.drainTx();
    const unsent = { tx: this.tx, txBytes: this.txBytes };
    this.dispose();
    return unsent;
  }

  rx(bytes: Uint8Array): void {
    if (!(bytes instanceof Uint8Array)) {
      throw new SchedulerInputError('bytes', `bytes: must be a Uint8Array (got ${bytes === null ? 'null' : typeof bytes})`);
    }
    if (bytes.length > MAX_BOARD_RX_BYTES) {
      throw new SchedulerInputError('bytes', `bytes: ${bytes.length} bytes is more than ${MAX_BOARD_RX_BYTES} in one command`);
    }
    this.board.rx(bytes);
    this.drainTx();
  }

  /** The board's relays and actuator into the plant now (attach, reset); as a pass writes them, only when changed. */
  toPlant(plant: Plant): void {
    const b = this.board;
    if (plant.get('drive_mode') !== b.plant_mode) setOrExplain(plant, 'drive_mode', b.plant_mode);
    if (plant.get('gear_ratio') !== b.cvt_ratio) setOrExplain(plant, 'gear_ratio', b.cvt_ratio);
  }

  /** A power-on reset of board and rig; what the board sent before it still goes out. */
  reset(plant: Plant): void {
    this.drainTx();
    this.dropped += this.board.txDropped_lines;
    this.board.reset();
    this.rig.reset();
    this.toPlant(plant);
    this.drainTx();
  }

  /** Steps per rig_advance call, so the board's queue is drained before it can overflow. */
  chunkSteps(dt_s: number): number {
    return Math.max(1, Math.floor((TX_PASSES_PER_RIG_CALL * BOARD_CONTROL_PERIOD_S) / dt_s + STEP_FIT_SLACK));
  }

  /** steps fixed steps through the rig while live() holds, draining the board's output as they go. */
  steps(plant: Plant, dt_s: number, steps: number, live: () => boolean): void {
    const chunk = this.chunkSteps(dt_s);
    for (let left = steps; left > 0 && live(); left -= chunk) {
      this.rig.advance(plant, this.board, dt_s, Math.min(left, chunk));
      this.drainTx();
    }
  }

  /**
   * Fixed rig steps until the plant's run ends, or the bike stands stalled with nothing left
   * for the board to do (no key waiting, no dead time, the actuator at its set point, its
   * state unchanged for TO_END_QUIET_S): then only the clock would move, forever.
   */
  runToEnd(plant: Plant, dt_s: number, live: () => boolean): void {
    const chunk = this.chunkSteps(dt_s);
    let quietKey = '';
    let quietSince_s = -1;
    while (live()) {
      this.steps(plant, dt_s, chunk, live);
      const b = this.board;
      const still =
        plant.status === 'stalled' && b.keysPending === 0 && this.rig.keysPending === 0 && !b.waiting && b.position_adc === b.setpoint_adc;
      if (!still) {
        quietSince_s = -1;
        continue;
      }
      const key = `${b.mode}|${b.portb}|${b.screen}|${b.gear}|${b.position_adc}`;
      if (key !== quietKey || quietSince_s < 0) {
        quietKey = key;
        quietSince_s = this.rig.time_s;
      } else if (this.rig.time_s - quietSince_s >= TO_END_QUIET_S) {
        break;
      }
    }
  }

  drainTx(): void {
    const bytes = this.board.takeTx();
    if (bytes.length === 0) return;
    this.tx.push(bytes);
    this.txBytes += bytes.length;
    // Each piece is whole lines (takeTx drains the board's whole queue), so dropping pieces keeps lines whole.
    while (this.txBytes > MAX_BOARD_TX_BYTES_PER_SNAPSHOT && this.tx.length > 1) {
      const old = this.tx.shift()!;
      this.txBytes -= old.length;
      this.dropped += countLines(old);
    }
  }

  /** The board's state now, and every byte it sent since the last snapshot. */
  snapshot(): BoardSnapshot {
    this.drainTx();
    const tx = new Uint8Array(this.txBytes);
    let at = 0;
    for (const piece of this.tx) {
      tx.set(piece, at);
      at += piece.length;
    }
    this.tx = [];
    this.txBytes = 0;
    const b = this.board;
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
      tx_dropped_lines: this.dropped + b.txDropped_lines,
    };
  }

  dispose(): void {
    this.rig.dispose();
    this.board.dispose();
  }
}
