/**
 * The Worker's side of the protocol, driven as the Worker drives it: commands in,
 * events and transferables out, and never an exception.
 */
import { describe, expect, it } from 'vitest';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { MODELS } from '../src/sim/models.ts';
import { OUTPUTS } from '../src/sim/plantLayout.generated.ts';

/** These rides are the thesis's: their snapshots carry its nine columns. */
const SERIES_COLUMNS = MODELS.thesis.seriesColumns;
import { Plant } from '../src/sim/plant.ts';
import { runToEnd } from '../src/sim/run.ts';
import { findScenario } from '../src/sim/scenarios.ts';
import {
  SchedulerSession,
  type ErrorEvent,
  type Outgoing,
  type SimEvent,
  type SnapshotEvent,
  type StatusEvent,
} from '../src/sim/schedulerProtocol.ts';
import { core } from './helpers.ts';

const scenario = findScenario('thesis-s1-manual-g1.2')!;
const grade = loadLibraryRoute(scenario.routeId).grade;

const only = <T extends SimEvent['type']>(out: Outgoing, type: T) =>
  out.events.filter((e) => e.type === type) as Extract<SimEvent, { type: T }>[];

function loaded(dt_s = 0.05): SchedulerSession {
  const session = new SchedulerSession(core);
  const out = session.handle({ type: 'load', id: 1, settings: scenario.settings, grade, options: { dt_s } });
  expect(only(out, 'error')).toEqual([]);
  return session;
}

describe('scheduler protocol', () => {
  it('load replies with a restart snapshot (buffers listed for transfer) and a status', () => {
    const session = new SchedulerSession(core);
    const out = session.handle({ type: 'load', id: 7, settings: scenario.settings, grade });
    const [snap] = only(out, 'snapshot') as SnapshotEvent[];
    const [status] = only(out, 'status') as StatusEvent[];
    expect(snap.restart).toBe(true);
    expect(snap.rows).toBe(1);
    expect(snap.columns).toEqual(SERIES_COLUMNS);
    expect(snap.data).toHaveLength(SERIES_COLUMNS.length);
    expect(snap.outputs).toHaveLength(OUTPUTS.length);
    expect(out.transfer).toEqual([snap.data.buffer, snap.outputs.buffer]);
    expect(status).toMatchObject({ replyTo: 7, playing: false, warp: 1, time_s: 0, plantStatus: 'running', pendingInputs: {} });
    expect(status.settings.gear_ratio).toBe(1.2);
    session.destroy();
  });

  it('refused input becomes an error event naming the field, with the reply id, and the session goes on', () => {
    const session = loaded();
    const bad = session.handle({ type: 'setInputs', id: 3, inputs: { drive_mode: 4 } });
    expect(bad.events).toEqual([
      { type: 'error', command: 'setInputs', replyTo: 3, field: 'drive_mode', message: 'drive_mode: 4 is outside the allowed range 0 to 3' },
    ] satisfies ErrorEvent[]);
    const warp = session.handle({ type: 'setWarp', id: 4, warp: 5000 });
    expect(only(warp, 'error')).toMatchObject([{ field: 'warp', replyTo: 4, message: 'warp: 5000 is outside the allowed range 1 to 1000' }]);
    const grade2 = session.handle({ type: 'load', id: 5, settings: {}, grade: { distance_m: [0, 5, 1], angle_rad: [0, 0, 0] } });
    expect(only(grade2, 'error')).toMatchObject([{ command: 'load', field: 'grade', message: expect.stringMatching(/distance decreases/) }]);
    const setting = session.handle({ type: 'load', id: 6, settings: { gear_ratio: 99 }, grade });
    expect(only(setting, 'error')).toMatchObject([{ field: 'gear_ratio', message: expect.stringMatching(/^gear_ratio: 99 is outside/) }]);
    // The ride loaded first is still there and still steps.
    const step = session.handle({ type: 'step', id: 8 });
    expect(only(step, 'snapshot')[0].rows).toBe(1);
    expect(only(step, 'status')[0]).toMatchObject({ replyTo: 8, time_s: 0.05 });
    session.destroy();
  });

  it('commands before load, unknown commands and junk are error events, not exceptions', () => {
    const session = new SchedulerSession(core);
    expect(only(session.handle({ type: 'play', id: 1 }), 'error')).toMatchObject([{ command: 'play', replyTo: 1, message: expect.stringMatching(/no ride loaded/) }]);
    expect(only(session.handle({ type: 'fly' }), 'error')).toMatchObject([{ command: 'message', message: expect.stringMatching(/"fly"/) }]);
    expect(only(session.handle(null), 'error')).toHaveLength(1);
    expect(only(session.handle('play'), 'error')).toHaveLength(1);
    const s = loaded();
    expect(only(s.handle({ type: 'tick', id: 2, wallDt_s: -1 }), 'error')).toMatchObject([{ command: 'tick', field: 'wallDt_s', replyTo: 2 }]);
    expect(only(s.handle({ type: 'setInputs', inputs: 'fast' as never }), 'error')).toMatchObject([{ field: 'settings' }]);
    s.destroy();
  });

  it('a ride played by ticks ends bit-identical to runRide fixed, reporting the end unasked', () => {
    const dt_s = 0.05;
    const session = loaded(dt_s);
    session.handle({ type: 'setWarp', warp: 1000 });
    expect(only(session.handle({ type: 'play', id: 2 }), 'status')[0].playing).toBe(true);
    let last: SnapshotEvent | undefined;
    let ended: StatusEvent | undefined;
    let seq = -1;
    for (let k = 0; k < 100000 && !ended; k++) {
      const out = session.handle({ type: 'tick', id: 100 + k, wallDt_s: 1 / 60 });
      const [snap] = only(out, 'snapshot');
      expect(snap.replyTo).toBe(100 + k);
      expect(snap.seq).toBeGreaterThan(seq);
      seq = snap.seq;
      expect(snap.rows).toBeLessThanOrEqual(64);
      if (snap.rows > 0) last = snap;
      ended = only(out, 'status').find((s) => !s.playing);
    }
    expect(ended).toMatchObject({ plantStatus: 'voltage-high', playing: false });
    const plant = new Plant(core);
    plant.setMany(scenario.settings);
    plant.setGradeTable(grade.distance_m, grade.angle_rad);
    runToEnd(plant, { integrator: 'fixed', dt_s });
    expect(Array.from(last!.outputs)).toEqual(Array.from(plant.outputs));
    plant.destroy();
    // Once ended, ticks report nothing new.
    expect(only(session.handle({ type: 'tick', wallDt_s: 1 / 60 }), 'status')).toEqual([]);
    session.destroy();
  });

  it('runToEnd, reset and setInputs reply with status; reset restarts the series', () => {
    const session = loaded();
    const toEnd = session.handle({ type: 'runToEnd', id: 1 });
    expect(only(toEnd, 'snapshot')[0]).toMatchObject({ integrator: 'adaptive', restart: false });
    expect(only(toEnd, 'status')[0]).toMatchObject({ replyTo: 1, plantStatus: 'voltage-high' });
    const reset = session.handle({ type: 'reset', id: 2 });
    expect(only(reset, 'snapshot')[0]).toMatchObject({ restart: true, rows: 1 });
    expect(only(reset, 'status')[0]).toMatchObject({ replyTo: 2, time_s: 0, plantStatus: 'running' });
    const inputs = session.handle({ type: 'setInputs', id: 3, inputs: { pedal_torque_nm: 25 } });
    expect(only(inputs, 'status')[0]).toMatchObject({ replyTo: 3, pendingInputs: { pedal_torque_nm: 25 } });
    expect(only(inputs, 'status')[0].settings.pedal_torque_nm).toBe(20);
    session.destroy();
  });
});
