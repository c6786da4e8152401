/**
 * The status line: a stall the ride can leave (the board's relays open, the bike standing while
 * the ride's clock runs) is "Standing", never "Ride ended"; only a terminal status ends the ride.
 * The inputs are a real scheduler's status, as schedulerProtocol.ts posts it.
 */
import { describe, expect, it } from 'vitest';
import { eb1Line } from '../src/sim/board.ts';
import { STATUS, type Settings } from '../src/sim/plant.ts';
import { RideScheduler } from '../src/sim/scheduler.ts';
import type { GradeTable } from '../src/sim/routes.ts';
import { isTerminalStatus, rideStatusText, stepNote, type RideStatusInput } from '../src/ui/rideStatusText.ts';
import { core } from './helpers.ts';

const FLAT: GradeTable = { distance_m: [0], angle_rad: [0] };
/** A short battery ride (40.5 V to the 40 V stop). */
const SHORT: Settings = { start_voltage_v: 40.5, rider_weight_n: 700 };

/** What the worker's status event carries (SchedulerSession.pushStatus). */
const statusOf = (s: RideScheduler): RideStatusInput => ({
  plantStatus: s.status,
  playing: s.playing,
  warp: s.warp,
  time_s: s.time_s,
  settings: s.settings(),
  ...(s.firmware ? { firmware: s.firmware } : {}),
});

describe('the status line', () => {
  it('with the board attached, its open relays make the bike stand, not the ride end; key 2 sets it riding', () => {
    const s = new RideScheduler(core, { settings: SHORT, grade: FLAT }, { firmware: { enabled: true } });
    // Connected, before Play: the relays are open at power-on.
    expect(s.status).toBe('stalled');
    expect(rideStatusText(statusOf(s))).toBe("Standing at 0:00.00: the board's relays have the drive off (press 2, Pwr, on the board's keypad for power, and Play).");
    s.setWarp(100);
    s.play();
    s.advance(0.5); // 50 s of ride at 100×
    expect(s.time_s).toBeGreaterThan(40); // the clock runs while the bike stands
    expect(s.status).toBe('stalled');
    const playing = rideStatusText(statusOf(s))!;
    expect(playing).toBe("Standing: the board's relays have the drive off (press 2, Pwr, on the board's keypad for power); the ride's clock runs on at 100×.");
    expect(playing).not.toMatch(/ended/);
    s.boardRx(eb1Line('EBK,2'));
    s.advance(0.01);
    expect(s.status).toBe('running');
    expect(rideStatusText(statusOf(s))).toBe('Riding at 100× …');
    // Key 0 opens the relays again: the bike coasts down and stands, and the ride has not ended.
    s.boardRx(eb1Line('EBK,0'));
    for (let k = 0; k < 400 && s.status === 'running'; k++) s.advance(0.05);
    expect(s.status).toBe('stalled');
    expect(rideStatusText(statusOf(s))).toMatch(/^Standing: the board's relays have the drive off/);
    s.destroy();
  });

  it('a terminal end says what ended the ride and when', () => {
    const s = new RideScheduler(core, { settings: { ...SHORT, drive_mode: 0 }, grade: FLAT });
    s.runToEnd();
    expect(s.status).toBe('voltage-low');
    const t = s.time_s;
    const m = Math.floor(t / 60);
    const sec = (t - 60 * m).toFixed(2).padStart(5, '0');
    expect(rideStatusText(statusOf(s))).toBe(`Ride ended at ${m}:${sec} (min:s): the battery voltage fell to its lower limit.`);
    expect(stepNote({ ...statusOf(s), dt_s: 0.05 })).toBe(rideStatusText(statusOf(s)));
    s.destroy();
  });

  it('without the board a stall asks for a changed input; only terminal statuses end a ride', () => {
    const stalled: RideStatusInput = { plantStatus: 'stalled', playing: false, warp: 10, time_s: 75 };
    // Nothing said of the model or its settings: at rest with nothing driving it (src/ui/atRest.ts; tests/atRestWords.test.ts words real rides).
    expect(rideStatusText(stalled)).toBe('Standing at 1:15.00: nothing drives the bike, and static friction holds it at rest. Change an input (rider power, throttle, drive mode, route) and press Play.');
    expect(rideStatusText({ ...stalled, model: 'road', settings: { drive_mode: 0, throttle: 0, rider_power_w: 0 } })).toMatch(/^Held at 1:15\.00: nothing asks the bike to move/);
    expect(rideStatusText({ ...stalled, model: 'road', settings: { drive_mode: 0, throttle: 1, rider_power_w: 0 }, soc: 0 })).toMatch(/^Stalled at 1:15\.00: the battery is empty: the drive has nothing to give\./);
    expect(STATUS.filter(isTerminalStatus)).toEqual(['voltage-low', 'voltage-high', 'distance', 'time', 'numeric-error', 'walk']);
    for (const plantStatus of STATUS) {
      const line = rideStatusText({ plantStatus, playing: true, warp: 10, time_s: 75 })!;
      expect(line.startsWith('Ride ended')).toBe(isTerminalStatus(plantStatus));
    }
    expect(rideStatusText({ plantStatus: 'running', playing: false, warp: 10, time_s: 0 })).toBeUndefined();
    expect(rideStatusText({ plantStatus: 'running', playing: false, warp: 10, time_s: 75 })).toBe('Paused at 1:15.00 (min:s).');
  });
});
