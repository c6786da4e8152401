/**
 * Typed face of the prototype board (native/board.h: the PIC firmware, the CVT actuator it
 * positions, the board side of serial protocol EB1) and of the rig that steps it in the
 * loop with a plant (native/rig.h). Bytes go in with rx() and come out with takeTx(),
 * exactly what the UART would carry (docs/serial-protocol.md); the state getters are for
 * the scheduler and the page. Scratch buffers in wasm memory are allocated once per object.
 */
import { STATUS, type Plant, type PlantStatus } from './plant.ts';
import type { EbikeCore } from './wasm/ebikeCore.ts';

export const BOARD_KEYS = ['0', '1', '2', '3', '4', '5', '6', '7', '8', '9', '*', '#'] as const;
export type BoardKey = (typeof BOARD_KEYS)[number];
/** fw_mode: the mode the firmware is asked for (board.mode). */
export const FIRMWARE_MODES = ['OFF', 'POWER', 'REGEN'] as const;
export type FirmwareMode = (typeof FIRMWARE_MODES)[number];
/** fw_screen (board.screen). */
export const FIRMWARE_SCREENS = ['MAIN', 'GEAR'] as const;
export const BOARD_ADC_BITS = [8, 10] as const;
export type BoardAdcBits = (typeof BOARD_ADC_BITS)[number];
export const BOARD_GEARS = 9;
export const DEFAULT_BOARD_ADC_BITS: BoardAdcBits = 8;
export const DEFAULT_BOARD_START_GEAR = 3;
/** One pass of the firmware's main loop (FW_CONTROL_PERIOD_S). */
export const BOARD_CONTROL_PERIOD_S = 0.05;
/** Bytes the board queues for its UART (BOARD_TX_CAP); takeTx() drains them all. */
export const BOARD_TX_CAP = 4096;
/** CVT ratio at gear 1 and gear 9 (BOARD_RATIO_LOW/HIGH). */
export const BOARD_RATIO_LOW = 1.2;
export const BOARD_RATIO_HIGH = 4.6;

export interface BoardOptions {
  adc_bits?: BoardAdcBits;
  /** 1..9 */
  start_gear?: number;
}

/** What the board's sensors see in one pass. */
export interface BoardSensors {
  battery_v: number;
  /** > 0 discharging */
  battery_a: number;
  wheel_speed_mps: number;
}

export interface BoardGains {
  kp: number;
  /** ki × 1000, as the firmware holds it */
  ki_milli: number;
  kd: number;
}

/** A refused board argument; field names it. */
export class BoardInputError extends Error {
  override name = 'BoardInputError';
  constructor(
    readonly field: string,
    message: string,
  ) {
    super(message);
  }
}

/** Throws BoardInputError for a value board_reset would refuse; returns the options filled in. */
export function checkBoardOptions(o: BoardOptions = {}): Required<BoardOptions> {
  const adc_bits = o.adc_bits ?? DEFAULT_BOARD_ADC_BITS;
  const start_gear = o.start_gear ?? DEFAULT_BOARD_START_GEAR;
  if (!(BOARD_ADC_BITS as readonly unknown[]).includes(adc_bits)) {
    throw new BoardInputError('adc_bits', `adc_bits: ${JSON.stringify(adc_bits)} is not one of 8, 10`);
  }
  if (typeof start_gear !== 'number' || !Number.isInteger(start_gear) || start_gear < 1 || start_gear > BOARD_GEARS) {
    throw new BoardInputError('start_gear', `start_gear: ${JSON.stringify(start_gear)} is not a gear from 1 to ${BOARD_GEARS}`);
  }
  return { adc_bits, start_gear };
}

const decoder = new TextDecoder();

export class Board {
  readonly core: EbikeCore;
  /** The C board in wasm memory (for rig_advance). */
  readonly ptr: number;
  private scratch: number;
  private opts: Required<BoardOptions>;

  /** A board at power-on: its reset lines (H, L, L, M, G) wait in takeTx(). */
  constructor(core: EbikeCore, options: BoardOptions = {}) {
    this.core = core;
    this.opts = checkBoardOptions(options);
    const x = core.exports;
    this.ptr = x.board_create();
    this.scratch = x.malloc(BOARD_TX_CAP);
    if (!this.ptr || !this.scratch) throw new Error('board_create failed: out of wasm memory');
    this.reset();
  }

  static create(core: EbikeCore, options: BoardOptions = {}): Board {
    return new Board(core, options);
  }

  /** Power-on reset, with new options or the last ones. */
  reset(options?: BoardOptions): void {
    if (options) this.opts = checkBoardOptions(options);
    if (this.core.exports.board_reset(this.live(), this.opts.adc_bits, this.opts.start_gear) !== 0) {
      throw new Error('board_reset refused checked options');
    }
  }

  /** 1 (EB1) or 2 (EB2): the framing the board sends, set by the last Q (docs/serial-protocol.md). */
  get protocolVersion(): number {
    return this.core.exports.board_protocol_version(this.live());
  }

  get options(): Required<BoardOptions> {
    return { ...this.opts };
  }

  /** Bytes from the UART: any amount, any garbage (the receiver never stops). */
  rx(bytes: Uint8Array): void {
    const x = this.core.exports;
    const b = this.live();
    for (let at = 0; at < bytes.length; at += BOARD_TX_CAP) {
      const chunk = bytes.subarray(at, Math.min(bytes.length, at + BOARD_TX_CAP));
      new Uint8Array(this.core.memory, this.scratch, chunk.length).set(chunk);
      x.board_rx(b, this.scratch, chunk.length);
    }
  }

  /** Every byte the board queued since the last take: whole lines, oldest first. */
  takeTx(): Uint8Array {
    const n = this.core.exports.board_tx_take(this.live(), this.scratch, BOARD_TX_CAP);
    return new Uint8Array(this.core.memory, this.scratch, n).slice();
  }

  get txPending_bytes(): number {
    return this.core.exports.board_tx_pending(this.live());
  }

  /** Whole lines the board's queue dropped since reset because nobody took them. */
  get txDropped_lines(): number {
    return this.core.exports.board_tx_dropped_lines(this.live()) >>> 0;
  }

  /** One 50 ms pass; key is a press on the board's own keypad. */
  step(sensors: BoardSensors, key?: BoardKey): void {
    const code = key === undefined ? 0 : keyCode(key);
    this.core.exports.board_step_values(this.live(), sensors.battery_v, sensors.battery_a, sensors.wheel_speed_mps, code);
  }

  lcdRows(): [string, string] {
    const x = this.core.exports;
    return [this.core.cString(x.board_lcd_row(this.live(), 0)), this.core.cString(x.board_lcd_row(this.live(), 1))];
  }

  /** fw_mode: 0 OFF, 1 POWER, 2 REGEN (the mode asked for; the relays may still be waiting). */
  get mode(): number {
    return this.core.exports.board_mode(this.live());
  }
  get modeName(): FirmwareMode {
    return FIRMWARE_MODES[this.mode];
  }
  /** RB7..RB0 levels; a relay is on while its bit is 0. */
  get portb(): number {
    return this.core.exports.board_portb(this.live());
  }
  /** fw_screen: 0 MAIN, 1 GEAR. */
  get screen(): number {
    return this.core.exports.board_screen(this.live());
  }
  get gear(): number {
    return this.core.exports.board_gear(this.live());
  }
  /** The PID's set point, adc_bits wide. */
  get setpoint_adc(): number {
    return this.core.exports.board_setpoint_adc(this.live());
  }
  /** The actuator pot as the ADC reads it now, adc_bits wide. */
  get position_adc(): number {
    return this.core.exports.board_position_adc(this.live());
  }
  /** The CVT ratio the measured position makes (what the bike's gear_ratio follows). */
  get cvt_ratio(): number {
    return this.core.exports.board_cvt_ratio(this.live());
  }
  /** The plant drive_mode the relays make: 0 battery, 1 regeneration, 3 open circuit. */
  get plant_mode(): number {
    return this.core.exports.board_plant_mode(this.live());
  }
  /** True while the relay dead time runs. */
  get waiting(): boolean {
    return this.core.exports.board_wait(this.live()) !== 0;
  }
  get adc_bits(): BoardAdcBits {
    return this.core.exports.board_adc_bits(this.live()) as BoardAdcBits;
  }
  /** Passes since reset; the board clock is passes × 50 ms. */
  get passes(): number {
    return this.core.exports.board_passes(this.live()) >>> 0;
  }
  get keysPending(): number {
    return this.core.exports.board_keys_pending(this.live());
  }
  /** Lines the board dropped on receive (T's rx_bad). */
  get rxBad_lines(): number {
    return this.core.exports.board_rx_bad(this.live()) >>> 0;
  }
  get rxOk_lines(): number {
    return this.core.exports.board_rx_lines_ok(this.live()) >>> 0;
  }

  get gains(): BoardGains {
    const x = this.core.exports;
    const b = this.live();
    return { kp: x.board_gain_kp(b), ki_milli: x.board_gain_ki_milli(b), kd: x.board_gain_kd(b) };
  }

  /** Appendix C's gains from the next pass (as a P line would set them, without the G answer). */
  setGains(g: BoardGains): void {
    for (const field of ['kp', 'ki_milli', 'kd'] as const) {
      const v = g[field];
      if (typeof v !== 'number' || !Number.isInteger(v) || v < -32768 || v > 32767) {
        throw new BoardInputError(field, `${field}: ${JSON.stringify(v)} is not an integer from -32768 to 32767`);
      }
    }
    this.core.exports.board_set_gains(this.live(), g.kp, g.ki_milli, g.kd);
  }

  dispose(): void {
    if (!this.scratch) return;
    const x = this.core.exports;
    x.board_destroy(this.ptr);
    x.free(this.scratch);
    this.scratch = 0;
  }

  private live(): number {
    if (!this.scratch) throw new Error('Board used after dispose()');
    return this.ptr;
  }
}

function keyCode(key: string): number {
  if (!(BOARD_KEYS as readonly string[]).includes(key)) {
    throw new BoardInputError('key', `key: ${JSON.stringify(key)} is not one of ${BOARD_KEYS.join(' ')}`);
  }
  return key.charCodeAt(0);
}

/** A line as the board's parser wants it: "$" body "*" XOR checksum "\r\n" (for tests and tools). */
/**
 * native/board.h's two mappings as functions of what a board reports over EB1 (its pot
 * reading and PORTB), for mirroring a real board with the plant (the digital twin): the
 * very C that the in-page board's cvt_ratio and plant_mode run.
 */
export interface BoardMapping {
  /** The CVT ratio the actuator's pot reading means. */
  ratioForPosition(position_adc: number, adc_bits: BoardAdcBits): number;
  /** The plant drive mode (DRIVE_MODES index) the relay levels make. */
  plantModeForPortb(portb: number): number;
}

export function boardMapping(core: EbikeCore): BoardMapping {
  const x = core.exports;
  return {
    ratioForPosition: (position_adc, adc_bits) => x.board_ratio_for_position(position_adc | 0, adc_bits),
    plantModeForPortb: (portb) => x.board_plant_mode_for_portb(portb & 0xff),
  };
}

export function eb1Line(body: string): Uint8Array {
  let ck = 0;
  for (let i = 0; i < body.length; i++) ck ^= body.charCodeAt(i);
  return new TextEncoder().encode(`$${body}*${ck.toString(16).toUpperCase().padStart(2, '0')}\r\n`);
}

/** The bytes as text (they are ASCII lines). */
export const txText = (bytes: Uint8Array): string => decoder.decode(bytes);

/**
 * The rig: steps a plant and a board together in fixed steps (native/rig.h). Every pass,
 * the board's relays set the plant's drive_mode and its actuator's measured position the
 * gear_ratio; while the bike stands stalled its clock still runs. Splitting a ride into
 * advance() calls of any sizes gives the same result bit for bit.
 */
export class Rig {
  readonly core: EbikeCore;
  readonly ptr: number;
  private alive = true;

  constructor(core: EbikeCore) {
    this.core = core;
    this.ptr = core.exports.rig_create();
    if (!this.ptr) throw new Error('rig_create failed: out of wasm memory');
  }

  /** Clock to 0, no keys queued. */
  reset(): void {
    this.core.exports.rig_reset(this.live());
  }

  /** A press on the board's own keypad, read by a later pass (source L in its echo). */
  pressKey(key: BoardKey): void {
    if (this.core.exports.rig_press_key(this.live(), keyCode(key)) !== 0) {
      throw new BoardInputError('key', 'key: the keypad queue is full (16 presses not yet read)');
    }
  }

  get keysPending(): number {
    return this.core.exports.rig_keys_pending(this.live());
  }

  /** steps fixed steps of dt_s; stops early when the plant's run ends. */
  advance(plant: Plant, board: Board, dt_s: number, steps: number): PlantStatus {
    return STATUS[this.core.exports.rig_advance(this.live(), plant.ptr, board.ptr, dt_s, steps)];
  }

  get time_s(): number {
    return this.core.exports.rig_time_s(this.live());
  }
  get passes(): number {
    return this.core.exports.rig_passes(this.live());
  }
  get steps(): number {
    return this.core.exports.rig_steps(this.live());
  }

  dispose(): void {
    if (!this.alive) return;
    this.core.exports.rig_destroy(this.ptr);
    this.alive = false;
  }

  private live(): number {
    if (!this.alive) throw new Error('Rig used after dispose()');
    return this.ptr;
  }
}
