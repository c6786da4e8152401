/**
 * Firmware in the loop: the ride scheduler and its Worker protocol with the prototype board
 * attached (native/board.c stepped with the plant by native/rig.c). Frames still never change
 * what is computed; keys sent as UART bytes switch the relays and shift the CVT as the board's
 * own firmware and actuator would; bad payloads are refused by name.
 */
import { describe, expect, it } from 'vitest';
import { BOARD_CONTROL_PERIOD_S, Board, BoardInputError, boardMapping, eb1Line, Rig, txText, type BoardKey, type BoardOptions } from '../src/sim/board.ts';
import { MODELS } from '../src/sim/models.ts';

/** These rides are the thesis's: their snapshots carry its nine columns. */
const SERIES_COLUMNS = MODELS.thesis.seriesColumns;
import { DRIVE_MODES, outputId, Plant, type Settings } from '../src/sim/plant.ts';
import { MAX_BOARD_RX_BYTES, RideScheduler, type RideSnapshot } from '../src/sim/scheduler.ts';
import { SchedulerSession, type Outgoing, type SimEvent } from '../src/sim/schedulerProtocol.ts';
import type { GradeTable } from '../src/sim/routes.ts';
import { core, expectSameBits, seeded } from './helpers.ts';

const FLAT: GradeTable = { distance_m: [0], angle_rad: [0] };
/** A short battery ride (40.5 V to the 40 V stop) so whole rides stay quick. */
const SHORT: Settings = { start_voltage_v: 40.5, rider_weight_n: 700 };
const I = outputId('current_a');
const MODE = outputId('drive_mode');
const GEAR = outputId('gear_ratio');
const OPEN = DRIVE_MODES.indexOf('open');
const BATTERY = DRIVE_MODES.indexOf('battery');
const REGEN = DRIVE_MODES.indexOf('regen');

/**
 * The ride by hand: a plant built as the scheduler builds it, a board at power-on whose relays
 * and actuator the plant takes at once, and the rig stepping them. Independent of scheduler.ts.
 */
class Reference {
  readonly plant = new Plant(core);
  readonly board: Board;
  readonly rig = new Rig(core);
  tx: number[] = [];
  constructor(settings: Settings, grade: GradeTable, options: BoardOptions = {}) {
    this.plant.setMany(settings);
    this.plant.setGradeTable(grade.distance_m, grade.angle_rad);
    this.plant.reset();
    this.plant.record(0);
    this.board = new Board(core, options);
    if (this.plant.get('drive_mode') !== this.board.plant_mode) this.plant.set('drive_mode', this.board.plant_mode);
    if (this.plant.get('gear_ratio') !== this.board.cvt_ratio) this.plant.set('gear_ratio', this.board.cvt_ratio);
    this.take();
  }
  take(): void {
    this.tx.push(...this.board.takeTx());
  }
  /** Short calls with the bytes taken after each, so the board's queue never overflows. */
  steps(n: number, dt_s: number): void {
    for (let done = 0; done < n; done += 10) {
      this.rig.advance(this.plant, this.board, dt_s, Math.min(10, n - done));
      this.take();
    }
  }
  dispose(): void {
    this.rig.dispose();
    this.board.dispose();
    this.plant.destroy();
  }
}

const collect = (snaps: RideSnapshot[]): number[] => snaps.flatMap((s) => Array.from(s.board?.tx ?? []));

describe('Board and Rig wrappers', () => {
  it('bytes in, bytes out, state by name; refusals name the field', () => {
    const b = new Board(core, { adc_bits: 10, start_gear: 2 });
    expect(txText(b.takeTx())).toMatch(/^\$EBV,2\*4F\r\n\$EBH,1,PIC16F877A ebike,10,50\*..\r\n\$EBL,0,/); // the EB2 offer, then the EB1 hello
    expect(b.takeTx()).toHaveLength(0);
    expect([b.gear, b.setpoint_adc, b.position_adc, b.adc_bits]).toEqual([2, 300, 300, 10]);
    // Split anywhere, a line still arrives whole; noise in between is dropped and counted.
    const bytes = new Uint8Array([...eb1Line('EBK,2'), 36, 0x45, 0x42, 0x5a, 10, ...eb1Line('EBK,%2A')]);
    for (const byte of bytes) b.rx(new Uint8Array([byte]));
    expect(b.keysPending).toBe(2);
    expect(b.rxBad_lines).toBe(1);
    const still = { battery_v: 48, battery_a: 1.5, wheel_speed_mps: 4 };
    b.step(still);
    expect(b.modeName).toBe('POWER');
    b.step(still, '3'); // a remote key is waiting, so this local one is not read
    b.step(still);
    expect(txText(b.takeTx()).match(/\$EBK,[^*]*/g)).toEqual(['$EBK,2,R', '$EBK,%2A,R']);
    expect(b.passes).toBe(3);
    b.setGains({ kp: 32, ki_milli: 2, kd: 4 });
    expect(b.gains).toEqual({ kp: 32, ki_milli: 2, kd: 4 });
    expect(() => b.setGains({ kp: 40000, ki_milli: 0, kd: 0 })).toThrow(expect.objectContaining({ field: 'kp' }));
    expect(() => b.step(still, 'A' as BoardKey)).toThrow(BoardInputError);
    expect(() => b.reset({ adc_bits: 12 as 8 })).toThrow(expect.objectContaining({ field: 'adc_bits' }));
    expect(() => new Board(core, { start_gear: 10 })).toThrow(expect.objectContaining({ field: 'start_gear' }));
    b.reset({ adc_bits: 8, start_gear: 9 });
    expect([b.gear, b.position_adc, b.cvt_ratio, b.gains.kp]).toEqual([9, 250, 4.6, 20]);
    b.dispose();
    expect(() => b.mode).toThrow(/after dispose/);
    const r = new Rig(core);
    for (let k = 0; k < 16; k++) r.pressKey('#');
    expect(() => r.pressKey('#')).toThrow(/queue is full/);
    r.dispose();
  });
});

describe('the mapping a mirrored board goes through (the digital twin)', () => {
  const map = boardMapping(core);

  it('relay levels: RB2–RB4 closed is battery, RB5–RB7 closed is regeneration, anything else open', () => {
    expect(map.plantModeForPortb(0xe3)).toBe(BATTERY);
    expect(map.plantModeForPortb(0x1f)).toBe(REGEN);
    for (const portb of [0xff, 0x03, 0xe7, 0x3f, 0x00]) expect(map.plantModeForPortb(portb), portb.toString(16)).toBe(OPEN);
  });

  it('pot reading: gear 1 is 1.2, gear 9 is 4.6, linear between and clamped; 10-bit readings are 4× the 8-bit ones', () => {
    // Gear k's set point is 50 + 25·(k − 1) on the 8-bit scale (native/firmware.h).
    for (let k = 1; k <= 9; ++k) expect(map.ratioForPosition(50 + 25 * (k - 1), 8)).toBeCloseTo(1.2 + (3.4 * (k - 1)) / 8, 12);
    expect(map.ratioForPosition(0, 8)).toBe(1.2);
    expect(map.ratioForPosition(255, 8)).toBe(4.6);
    expect(map.ratioForPosition(600, 10)).toBe(map.ratioForPosition(150, 8));
  });

  it('is what the in-page board itself reports at every state of a ride through the gears and modes', () => {
    const b = new Board(core, { adc_bits: 10 });
    const sensors = { battery_v: 48, battery_a: 1, wheel_speed_mps: 3 };
    for (const key of ['2', '1', '9', '3', '1', '1', '0'] as BoardKey[]) {
      b.step(sensors, key);
      for (let k = 0; k < 60; ++k) {
        b.step(sensors);
        expect(map.ratioForPosition(b.position_adc, 10)).toBe(b.cvt_ratio);
        expect(map.plantModeForPortb(b.portb)).toBe(b.plant_mode);
      }
    }
    b.dispose();
  });
});

describe('the scheduler with the board attached', () => {
  it('reports the board: power-on lines, state, and which settings it owns', () => {
    const s = new RideScheduler(core, { settings: SHORT, grade: FLAT }, { firmware: { enabled: true } });
    const first = s.current();
    expect(first.restart).toBe(true);
    expect(txText(first.board!.tx).split('\r\n').map((l) => l.slice(0, 4))).toEqual(['$EBV', '$EBH', '$EBL', '$EBL', '$EBM', '$EBG', '']);
    expect(first.board).toMatchObject({ lcd: ['1Gear 2Pwr 3Reg ', 'OFF   G3 y 100  '], mode: 0, portb: 0xff, screen: 0, gear: 3 });
    expect(first.board).toMatchObject({ setpoint_adc: 100, position_adc: 100, plant_mode: OPEN, tx_dropped_lines: 0 });
    expect(first.board!.cvt_ratio).toBeCloseTo(1.2 + (50 / 200) * 3.4, 12);
    // The plant took the board's open relays and its ratio at once.
    expect(first.outputs[MODE]).toBe(OPEN);
    expect(first.outputs[GEAR]).toBe(first.board!.cvt_ratio);
    expect(s.firmware).toMatchObject({ enabled: true, adc_bits: 8, start_gear: 3, overrides: ['drive_mode', 'gear_ratio'] });
    expect(s.firmware!.note).toMatch(/ignored/);
    expect(s.firmware!.note).toMatch(/fixed rig steps/);
    // A second snapshot carries only what was sent since.
    expect(s.flush().board!.tx).toHaveLength(0);
    s.destroy();
  });

  it('keys as UART bytes: OFF draws exactly 0 A; "2" closes the power relays and the battery current turns positive; "3" waits out the dead time', () => {
    const s = new RideScheduler(core, { settings: SHORT, grade: FLAT }, { firmware: { enabled: true } });
    for (let k = 0; k < 40; k++) {
      const snap = s.step();
      expect(snap.outputs[I]).toBe(0);
      expect(snap.status).toBe('stalled');
    }
    // The clock runs while the bike stands (the board's telemetry with it).
    expect(s.time_s).toBeCloseTo(40 * 0.05, 9);
    s.boardRx(eb1Line('EBK,2'));
    expect(s.outputs[I]).toBe(0); // read at the next pass, not before
    const on = s.step();
    // Off → power needs no dead time (nothing to open first): the next pass closes RB2–RB4.
    expect(on.board).toMatchObject({ mode: 1, portb: 0xe3, plant_mode: BATTERY });
    expect(on.outputs[MODE]).toBe(BATTERY);
    expect(on.outputs[I]).toBeGreaterThan(0);
    expect(txText(on.board!.tx)).toContain('$EBK,2,R*2C\r\n');
    expect(txText(on.board!.tx)).toContain('$EBM,POWER,E3,MAIN,0*58\r\n');
    for (let k = 0; k < 200; k++) s.step();
    expect(s.outputs[outputId('speed_mps')]).toBeGreaterThan(0);
    // Power → regeneration: all six relays open for 4 passes (200 ms), no current flows, then RB5–RB7 close.
    s.boardRx(eb1Line('EBK,3'));
    const currents: number[] = [];
    const modes: number[] = [];
    for (let k = 0; k < 6; k++) {
      const snap = s.step();
      currents.push(snap.outputs[I]);
      modes.push(snap.outputs[MODE]);
    }
    expect(modes).toEqual([OPEN, OPEN, OPEN, OPEN, REGEN, REGEN]);
    expect(currents.slice(0, 4)).toEqual([0, 0, 0, 0]);
    expect(currents[4]).not.toBe(0);
    s.destroy();
  });

  it('a gear key shifts gear_ratio gradually, at the actuator’s pace, to the gear-5 ratio', () => {
    const s = new RideScheduler(core, { settings: { ...SHORT, pedal_torque_nm: 15 }, grade: FLAT }, { firmware: { enabled: true } });
    s.boardRx(new Uint8Array([...eb1Line('EBK,1'), ...eb1Line('EBK,5')]));
    const ratios: number[] = [];
    for (let k = 0; k < 80; k++) ratios.push(s.step().outputs[GEAR]);
    const r3 = 1.2 + (50 / 200) * 3.4;
    const r5 = 1.2 + (100 / 200) * 3.4;
    const between = ratios.filter((r) => r > r3 + 1e-9 && r < r5 - 1e-9).length;
    expect(between).toBeGreaterThanOrEqual(5); // several steps on the way, not a jump
    expect(ratios[0]).toBe(r3); // the first pass only opens the gear screen
    const within = ratios.findIndex((r) => Math.abs(r - r5) <= 3.4 / 200 + 1e-12);
    expect(within * BOARD_CONTROL_PERIOD_S).toBeGreaterThan(0.3);
    expect(within * BOARD_CONTROL_PERIOD_S).toBeLessThan(2.5);
    expect(ratios.at(-1)!).toBeCloseTo(r5, 12);
    expect(s.settings().gear_ratio).toBe(ratios.at(-1));
    s.destroy();
  });

  it('user inputs for drive_mode and gear_ratio are ignored while attached; others still apply', () => {
    const s = new RideScheduler(core, { settings: SHORT, grade: FLAT }, { firmware: { enabled: true } });
    s.setInputs({ drive_mode: 1, gear_ratio: 4, pedal_torque_nm: 12 });
    expect(s.pendingInputs()).toEqual({ pedal_torque_nm: 12 });
    s.step();
    expect(s.settings()).toMatchObject({ drive_mode: OPEN, pedal_torque_nm: 12 });
    expect(s.settings().gear_ratio).toBeCloseTo(2.05, 12);
    // Detached, the plant keeps what the board set until the user changes it.
    const snap = s.setFirmware({ enabled: false });
    expect(snap.board).toBeUndefined();
    expect(s.firmware).toBeUndefined();
    expect(s.settings().drive_mode).toBe(OPEN);
    s.setInputs({ drive_mode: 0 });
    s.step();
    expect(s.settings().drive_mode).toBe(0);
    s.destroy();
  });

  const CLOCKS: Record<string, (s: RideScheduler, k: number) => number> = {
    '60 frames/s at 100×': (s, k) => {
      if (k === 0) s.setWarp(100);
      return 1 / 60;
    },
    'seeded jittery frames, warp changing': (() => {
      const rand = seeded(6174);
      return (s: RideScheduler, k: number) => {
        if (k % 30 === 0) s.setWarp(Math.max(1, Math.round(10 ** (3 * rand()))));
        return 0.004 + 0.05 * rand();
      };
    })(),
    'one huge frame': () => 1e6,
  };

  for (const [name, clock] of Object.entries(CLOCKS)) {
    it(`frames never change the result (${name}): bit-identical to the rig stepped by hand, and the same bytes`, () => {
      const dt_s = 0.05;
      const options = { adc_bits: 10 as const, start_gear: 4 };
      const keys = new Uint8Array([...eb1Line('EBK,2'), ...eb1Line('EBK,1'), ...eb1Line('EBK,7')]);
      const s = new RideScheduler(core, { settings: SHORT, grade: FLAT }, { dt_s, firmware: { enabled: true, ...options } });
      const snaps = [s.current()];
      s.boardRx(keys);
      s.play();
      for (let k = 0; s.playing && k < 1e6; k++) snaps.push(s.advance(clock(s, k)));
      snaps.push(s.flush());
      expect(s.status).toBe('voltage-low');

      const ref = new Reference(SHORT, FLAT, options);
      ref.board.rx(keys);
      while (ref.plant.status === 'running' || ref.plant.status === 'stalled') ref.steps(1000, dt_s);
      ref.take();
      expectSameBits(s.outputs, ref.plant.outputs);
      expect(s.board!.lcdRows()).toEqual(ref.board.lcdRows());
      expect(s.board!.position_adc).toBe(ref.board.position_adc);
      expect(s.board!.gear).toBe(7);
      expect(s.rigTime_s).toBe(ref.rig.time_s);
      // Every byte, in order, whatever the frames: no snapshot lost or doubled any.
      expect(collect(snaps)).toEqual(ref.tx);
      expect(snaps.at(-1)!.board!.tx_dropped_lines).toBe(0);
      const last = snaps.filter((x) => x.rows > 0).at(-1)!;
      expectSameBits(last.outputs, s.outputs);
      ref.dispose();
      s.destroy();
    });
  }

  it('to the end: fixed rig steps to the plant’s stop, bit-identical to stepping by hand, rows thinned as usual', () => {
    const s = new RideScheduler(core, { settings: SHORT, grade: FLAT }, { firmware: { enabled: true }, toEndInterval_s: 1, toEndMaxRows: 100 });
    s.boardRx(eb1Line('EBK,2'));
    const snap = s.runToEnd();
    expect(snap.integrator).toBe('fixed');
    expect(snap.status).toBe('voltage-low');
    expect(snap.rows).toBe(100);
    const T = SERIES_COLUMNS.indexOf('time_s');
    expect(snap.data[(snap.rows - 1) * SERIES_COLUMNS.length + T]).toBe(s.time_s);
    const ref = new Reference(SHORT, FLAT);
    ref.board.rx(eb1Line('EBK,2'));
    ref.plant.record(1);
    while (ref.plant.status === 'running' || ref.plant.status === 'stalled') ref.steps(1000, s.dt_s);
    ref.take();
    expectSameBits(s.outputs, ref.plant.outputs);
    expect(Array.from(snap.board!.tx)).toEqual(ref.tx);
    ref.dispose();
    s.destroy();
  });

  it('to the end with the relays open and the bike standing: stops once the board has been still for 2 s', () => {
    const s = new RideScheduler(core, { settings: SHORT, grade: FLAT }, { firmware: { enabled: true } });
    const snap = s.runToEnd();
    expect(snap.status).toBe('stalled');
    expect(s.rigTime_s!).toBeGreaterThanOrEqual(2);
    expect(s.rigTime_s!).toBeLessThan(4);
    expect(snap.outputs[I]).toBe(0);
    s.destroy();
  });

  it('reset re-resets the board: power-on lines again, relays open, clock at 0', () => {
    const s = new RideScheduler(core, { settings: SHORT, grade: FLAT }, { firmware: { enabled: true } });
    s.boardRx(eb1Line('EBK,2'));
    for (let k = 0; k < 30; k++) s.step();
    expect(s.board!.mode).toBe(1);
    const snap = s.reset();
    expect(snap.restart).toBe(true);
    expect(snap.board).toMatchObject({ mode: 0, portb: 0xff, plant_mode: OPEN });
    expect(snap.outputs[MODE]).toBe(OPEN);
    const text = txText(snap.board!.tx);
    // What was sent before the reset still arrives, then the power-on lines.
    expect(text.lastIndexOf('$EBH,1,PIC16F877A ebike,8,50*61')).toBeGreaterThan(text.indexOf('$EBK,2,R'));
    expect(s.rigTime_s).toBe(0);
    s.destroy();
  });
});

const only = <T extends SimEvent['type']>(out: Outgoing, type: T) =>
  out.events.filter((e) => e.type === type) as Extract<SimEvent, { type: T }>[];

describe('the Worker protocol with the board', () => {
  function loaded(): SchedulerSession {
    const session = new SchedulerSession(core);
    expect(only(session.handle({ type: 'load', id: 1, settings: SHORT, grade: FLAT }), 'error')).toEqual([]);
    return session;
  }

  it('setFirmware attaches, boardRx carries bytes, snapshots carry board (tx listed for transfer), the status says what it owns', () => {
    const session = loaded();
    const on = session.handle({ type: 'setFirmware', id: 2, enabled: true, adc_bits: 10, start_gear: 5 });
    const [snap] = only(on, 'snapshot');
    const [status] = only(on, 'status');
    expect(snap.board!.setpoint_adc).toBe(600);
    expect(txText(snap.board!.tx)).toMatch(/^\$EBV,2\*4F\r\n\$EBH,1,PIC16F877A ebike,10,50\*/);
    expect(on.transfer).toContain(snap.board!.tx.buffer);
    expect(status).toMatchObject({ replyTo: 2, firmware: { enabled: true, adc_bits: 10, start_gear: 5 } });
    const rx = session.handle({ type: 'boardRx', id: 3, bytes: eb1Line('EBQ') });
    expect(only(rx, 'status')[0].replyTo).toBe(3);
    // Q is answered at once: H, both rows, M, G.
    expect(txText(only(rx, 'snapshot')[0].board!.tx).match(/\$EB[A-Z]/g)).toEqual(['$EBV', '$EBH', '$EBL', '$EBL', '$EBM', '$EBG']);
    session.handle({ type: 'boardRx', bytes: eb1Line('EBK,2') });
    const step = session.handle({ type: 'step', id: 4 });
    expect(only(step, 'snapshot')[0].board!.mode).toBe(1);
    expect(only(step, 'snapshot')[0].outputs[I]).toBeGreaterThan(0);
    // A new load keeps the board attached (reset with the same options).
    const reload = session.handle({ type: 'load', id: 5, settings: SHORT, grade: FLAT });
    expect(only(reload, 'snapshot')[0].board).toMatchObject({ mode: 0, setpoint_adc: 600 });
    expect(only(reload, 'status')[0].firmware).toMatchObject({ adc_bits: 10 });
    const off = session.handle({ type: 'setFirmware', id: 6, enabled: false });
    expect(only(off, 'snapshot')[0].board).toBeUndefined();
    expect(only(off, 'status')[0].firmware).toBeUndefined();
    session.destroy();
  });

  it('bad payloads are error events naming the field, and the ride goes on', () => {
    const session = loaded();
    const noBoard = session.handle({ type: 'boardRx', id: 1, bytes: eb1Line('EBQ') });
    expect(only(noBoard, 'error')).toMatchObject([{ command: 'boardRx', replyTo: 1, field: 'enabled', message: expect.stringMatching(/no board attached/) }]);
    session.handle({ type: 'setFirmware', enabled: true });
    const cases: [unknown, string, RegExp][] = [
      ['$EBQ*56\r\n', 'bytes', /must be a Uint8Array/],
      [[36, 69, 66], 'bytes', /must be a Uint8Array/],
      [null, 'bytes', /must be a Uint8Array \(got null\)/],
      [new Uint16Array(4), 'bytes', /must be a Uint8Array/],
      [new Uint8Array(MAX_BOARD_RX_BYTES + 1), 'bytes', /65537 bytes is more than 65536/],
    ];
    for (const [bytes, field, message] of cases) {
      const out = session.handle({ type: 'boardRx', id: 9, bytes: bytes as Uint8Array });
      expect(only(out, 'error')).toMatchObject([{ command: 'boardRx', replyTo: 9, field, message: expect.stringMatching(message) }]);
    }
    // Exactly 64 KiB of noise is fine: the board drops and counts it, and never stops.
    const noise = new Uint8Array(MAX_BOARD_RX_BYTES).map((_, i) => (i * 2654435761) >>> 24);
    expect(only(session.handle({ type: 'boardRx', bytes: noise }), 'error')).toEqual([]);
    const fw: [Record<string, unknown>, string][] = [
      [{ enabled: 'yes' }, 'enabled'],
      [{ enabled: true, adc_bits: 12 }, 'adc_bits'],
      [{ enabled: true, start_gear: 0 }, 'start_gear'],
      [{ enabled: true, start_gear: 2.5 }, 'start_gear'],
    ];
    for (const [body, field] of fw) {
      const out = session.handle({ type: 'setFirmware', id: 7, ...body } as never);
      expect(only(out, 'error')).toMatchObject([{ command: 'setFirmware', replyTo: 7, field }]);
    }
    // Still attached as before, still stepping.
    const step = session.handle({ type: 'step' });
    expect(only(step, 'snapshot')[0].board!.position_adc).toBe(100);
    session.handle({ type: 'boardRx', bytes: eb1Line('EBK,2') });
    for (let k = 0; k < 2; k++) session.handle({ type: 'step' });
    const t = only(session.handle({ type: 'step' }), 'snapshot')[0];
    expect(t.board!.mode).toBe(1);
    session.destroy();
  });
});
