/**
 * The ride scheduler: frame rate and warp change when steps run, never what they
 * compute; controls, decimation and mid-ride inputs behave as the dashboard needs.
 */
import { describe, expect, it } from 'vitest';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { MODELS } from '../src/sim/models.ts';

/** These rides are the thesis's: their snapshots carry its nine columns. */
const SERIES_COLUMNS = MODELS.thesis.seriesColumns;
import { outputId, Plant, type Settings } from '../src/sim/plant.ts';
import { RouteFormatError, type GradeTable } from '../src/sim/routes.ts';
import { runRide, runToEnd, type RunOptions } from '../src/sim/run.ts';
import { SCENARIOS, findScenario } from '../src/sim/scenarios.ts';
import {
  DEFAULT_MAX_ROWS_PER_SNAPSHOT,
  RideScheduler,
  SchedulerInputError,
  type RideSnapshot,
  type SchedulerOptions,
} from '../src/sim/scheduler.ts';
import { core, expectSameBits, seeded } from './helpers.ts';

const COLS = SERIES_COLUMNS.length;
const T = SERIES_COLUMNS.indexOf('time_s');

function ride(id: string, overrides: Settings = {}): { settings: Settings; grade: GradeTable } {
  const scenario = findScenario(id)!;
  return { settings: { ...scenario.settings, ...overrides }, grade: loadLibraryRoute(scenario.routeId).grade };
}

/** The CLI's ride (runRide's body), keeping the plant's full outputs rather than only the summary. */
function cliOutputs(r: ReturnType<typeof ride>, options: RunOptions): Float64Array {
  const plant = new Plant(core);
  try {
    plant.setMany(r.settings);
    plant.setGradeTable(r.grade.distance_m, r.grade.angle_rad);
    runToEnd(plant, options);
    return plant.outputs.slice();
  } finally {
    plant.destroy();
  }
}

/** A plant built as runRide builds it, for stepping by hand alongside a scheduler. */
function referencePlant(r: ReturnType<typeof ride>): Plant {
  const plant = new Plant(core);
  plant.setMany(r.settings);
  plant.setGradeTable(r.grade.distance_m, r.grade.angle_rad);
  plant.reset();
  plant.record(0);
  return plant;
}

/** A frame clock: each call is one frame, it may change the warp and returns the frame's wall time. */
type FrameClock = (s: RideScheduler, frame: number) => number;

const CLOCKS: Record<string, () => FrameClock> = {
  '60 frames/s at 1000×': () => (s, k) => {
    if (k === 0) s.setWarp(1000);
    return 1 / 60;
  },
  'seeded jittery frames (4–54 ms), warp changing every 40 frames': () => {
    const rand = seeded(20120517);
    return (s, k) => {
      if (k % 40 === 0) s.setWarp(Math.min(1000, Math.max(1, Math.round(10 ** (3 * rand())))));
      return 0.004 + 0.05 * rand();
    };
  },
  'one huge frame': () => () => 1e9,
  '7 ms frames at 3× for a minute, then 60 frames/s at 1000×': () => (s, k) => {
    if (k === 0) s.setWarp(3);
    if (k === 8572) s.setWarp(1000);
    return k < 8572 ? 0.007 : 1 / 60;
  },
};

/** Plays to the end; returns every snapshot. */
function play(s: RideScheduler, clock: FrameClock, maxFrames = 1e6): RideSnapshot[] {
  const snaps: RideSnapshot[] = [];
  s.play();
  for (let k = 0; s.playing && k < maxFrames; k++) snaps.push(s.advance(clock(s, k)));
  return snaps;
}

const FIXED_CASES: { id: string; overrides: Settings; dt_s: number }[] = [
  { id: 'thesis-s1-manual-g1.2', overrides: {}, dt_s: 0.05 },
  { id: 'thesis-s3-regen', overrides: {}, dt_s: 0.25 },
  { id: 'thesis-s2-battery', overrides: { model_variant: 1 }, dt_s: 0.1 },
];

describe('fixed integrator: frames and warp never change the result', () => {
  for (const c of FIXED_CASES) {
    for (const [clockName, makeClock] of Object.entries(CLOCKS)) {
      it(`${c.id} (dt ${c.dt_s} s), ${clockName}: bit-identical to runRide fixed`, () => {
        const r = ride(c.id, c.overrides);
        const s = new RideScheduler(core, r, { dt_s: c.dt_s });
        const snaps = play(s, makeClock());
        expect(s.status).not.toBe('running');
        expectSameBits(s.outputs, cliOutputs(r, { integrator: 'fixed', dt_s: c.dt_s }));
        expect(s.summary('fixed')).toEqual(runRide(core, r.settings, r.grade, { integrator: 'fixed', dt_s: c.dt_s }).summary);
        // The last snapshot holds the final state, row and readouts alike.
        const last = snaps.filter((x) => x.rows > 0).at(-1)!;
        expectSameBits(last.outputs, s.outputs);
        for (let k = 0; k < COLS; k++) {
          expect(last.data[(last.rows - 1) * COLS + k]).toBe(s.outputs[outputId(SERIES_COLUMNS[k])]);
        }
        s.destroy();
      });
    }
  }
});

describe('"to the end" is the adaptive ride of runRide', () => {
  for (const scenario of SCENARIOS) {
    for (const model_variant of [0, 1]) {
      it(`${scenario.id}, variant ${model_variant}: bit-identical, and its series is the CLI's recorded series`, () => {
        const r = ride(scenario.id, { model_variant });
        const cli = runRide(core, r.settings, r.grade, { integrator: 'adaptive' });

        const bare = new RideScheduler(core, r, { toEndInterval_s: 0 });
        const last = bare.runToEnd();
        expectSameBits(bare.outputs, cliOutputs(r, { integrator: 'adaptive' }));
        expect(bare.summary('adaptive')).toEqual(cli.summary);
        expect(last.rows).toBe(1);
        expect(last.data[T]).toBe(bare.time_s);
        bare.destroy();

        // With rows (the dashboard's default), the run is the CLI's with --csv-interval-s 1.
        const s = new RideScheduler(core, r, { toEndInterval_s: 1, toEndMaxRows: 1e6 });
        const snap = s.runToEnd();
        const recorded = runRide(core, r.settings, r.grade, { integrator: 'adaptive', record_interval_s: 1 });
        expectSameBits(s.outputs, cliOutputs(r, { integrator: 'adaptive', record_interval_s: 1 }));
        expect(snap.rows).toBe(recorded.series!.rows);
        expect(snap.data).toEqual(recorded.series!.data);
        expect(snap.integrator).toBe('adaptive');
        expect(snap.playing).toBe(false);
        // Recording changes no state; the dense output only costs a few counted evaluations.
        const { rhs_evals: _a, ...withRows } = s.summary('adaptive');
        const { rhs_evals: _b, ...without } = cli.summary;
        expect(withRows).toEqual(without);
        s.destroy();
      });
    }
  }
});

describe('accumulator', () => {
  const r = ride('thesis-s1-battery-70');
  const dt = 0.05;

  it('takes the whole steps that fit and keeps the remainder for the next frame', () => {
    const s = new RideScheduler(core, r, { dt_s: dt });
    const ref = referencePlant(r);
    const expectSteps = (snap: RideSnapshot, steps: number) => {
      expect(snap.rows).toBe(Math.min(steps, DEFAULT_MAX_ROWS_PER_SNAPSHOT));
      if (steps > 0) ref.advanceFixed(dt, steps);
      expectSameBits(s.outputs, ref.outputs);
    };
    s.play();
    expectSteps(s.advance(0.07), 1);
    expect(s.accumulator_s).toBeCloseTo(0.02, 12);
    expectSteps(s.advance(0.03), 1);
    expect(s.accumulator_s).toBeLessThan(1e-12);
    for (let k = 0; k < 4; k++) expectSteps(s.advance(0.01), 0);
    expect(s.accumulator_s).toBeCloseTo(0.04, 12);
    expectSteps(s.advance(0.01), 1);
    // Three 60 Hz frames are one 0.05 s step even where their float sum falls short.
    expectSteps(s.advance(1 / 60), 0);
    expectSteps(s.advance(1 / 60), 0);
    expectSteps(s.advance(1 / 60), 1);
    s.setWarp(10);
    expectSteps(s.advance(0.012), 2);
    expect(s.accumulator_s).toBeCloseTo(0.02, 12);
    expectSteps(s.advance(0), 0);
    expect(s.accumulator_s).toBeCloseTo(0.02, 12);
    ref.destroy();
    s.destroy();
  });

  it('counts at most maxWallDt_s of one frame', () => {
    const s = new RideScheduler(core, r, { dt_s: dt, maxWallDt_s: 0.1 });
    const ref = referencePlant(r);
    s.play();
    s.advance(60);
    ref.advanceFixed(dt, 2);
    expectSameBits(s.outputs, ref.outputs);
    ref.destroy();
    s.destroy();
  });

  it('refuses a negative or non-finite frame time, naming wallDt_s', () => {
    const s = new RideScheduler(core, r);
    s.play();
    for (const bad of [-0.01, NaN, Infinity]) {
      expect(() => s.advance(bad)).toThrow(expect.objectContaining({ field: 'wallDt_s', message: expect.stringMatching(/wallDt_s/) }));
    }
    expect(s.time_s).toBe(0);
    s.destroy();
  });
});

describe('controls', () => {
  const r = ride('thesis-s1-battery-70');
  const dt = 0.05;

  it('warp: 1 to 1000 accepted, anything else refused with the range and the old warp kept', () => {
    const s = new RideScheduler(core, r);
    expect(s.warp).toBe(1);
    s.setWarp(1000);
    expect(s.warp).toBe(1000);
    s.setWarp(1);
    expect(s.warp).toBe(1);
    s.setWarp(37.5);
    for (const bad of [0, 0.5, 1000.001, 1e6, -5, Infinity]) {
      expect(() => s.setWarp(bad)).toThrow(new SchedulerInputError('warp', `warp: ${bad} is outside the allowed range 1 to 1000`));
    }
    expect(() => s.setWarp(NaN)).toThrow(/warp: .* is not a number/);
    expect(() => s.setWarp('10' as unknown as number)).toThrow(/warp: "10" is not a number/);
    expect(s.warp).toBe(37.5);
    s.destroy();
  });

  it('pause stops sim time, and playing again does not catch up the paused wall time', () => {
    const s = new RideScheduler(core, r, { dt_s: dt });
    const ref = referencePlant(r);
    s.play();
    s.advance(0.5);
    ref.advanceFixed(dt, 10);
    s.pause();
    const acc = s.accumulator_s;
    for (let k = 0; k < 10; k++) expect(s.advance(100).rows).toBe(0);
    expectSameBits(s.outputs, ref.outputs);
    expect(s.accumulator_s).toBe(acc);
    s.play();
    expect(s.advance(dt).rows).toBe(1);
    ref.advanceFixed(dt, 1);
    expectSameBits(s.outputs, ref.outputs);
    ref.destroy();
    s.destroy();
  });

  it('single step advances exactly one dt and pauses', () => {
    const s = new RideScheduler(core, r, { dt_s: dt });
    const ref = referencePlant(r);
    for (let k = 1; k <= 3; k++) {
      const snap = s.step();
      ref.advanceFixed(dt, 1);
      expect(snap.rows).toBe(1);
      expectSameBits(s.outputs, ref.outputs);
      expect(snap.data[T]).toBe(ref.read('time_s'));
    }
    expect(s.time_s).toBeCloseTo(3 * dt, 12);
    s.play();
    s.step();
    expect(s.playing).toBe(false);
    ref.advanceFixed(dt, 1);
    expectSameBits(s.outputs, ref.outputs);
    ref.destroy();
    s.destroy();
  });

  it('reset restores the start: settings as loaded, t = 0, inputs dropped, and the same ride after', () => {
    const s = new RideScheduler(core, r, { dt_s: dt });
    const start = s.settings();
    const atStart = s.outputs.slice();
    s.setWarp(1000);
    s.play();
    for (let k = 0; k < 100; k++) s.advance(1 / 60);
    s.setInputs({ drive_mode: 1, gear_ratio: 2.2, cb_f: 500 });
    s.advance(1 / 60);
    expect(s.settings().gear_ratio).toBe(2.2);
    s.setInputs({ pedal_torque_nm: 30 });
    const snap = s.reset();
    expect(snap.restart).toBe(true);
    expect(snap.rows).toBe(1);
    expect(snap.data[T]).toBe(0);
    expect(s.settings()).toEqual(start);
    expect(s.pendingInputs()).toEqual({});
    expect(s.playing).toBe(false);
    expect(s.accumulator_s).toBe(0);
    expect(s.warp).toBe(1000);
    expectSameBits(s.outputs, atStart);
    play(s, () => 1 / 60);
    expectSameBits(s.outputs, cliOutputs(r, { integrator: 'fixed', dt_s: dt }));
    s.reset();
    s.runToEnd();
    expectSameBits(s.outputs, cliOutputs(r, { integrator: 'adaptive', record_interval_s: 1 }));
    s.destroy();
  });

  it('an ended ride does not play and steps no further', () => {
    const s = new RideScheduler(core, ride('thesis-s1-manual-g1.2'), { dt_s: 0.5 });
    s.runToEnd();
    const end = s.outputs.slice();
    s.play();
    expect(s.playing).toBe(false);
    expect(s.step().rows).toBe(0);
    expectSameBits(s.outputs, end);
    s.destroy();
  });
});

describe('decimation', () => {
  /** Rows of one snapshot: within bounds, in order, evenly spaced, the last one the latest state. */
  function checkSnapshot(snap: RideSnapshot, prevTime_s: number, dt_s: number, maxRows: number): void {
    const steps = Math.round((snap.outputs[outputId('time_s')] - prevTime_s) / dt_s);
    expect(snap.rows).toBeLessThanOrEqual(maxRows);
    expect(snap.rows).toBeLessThanOrEqual(Math.max(steps, snap.status === 'running' ? 0 : 1));
    if (snap.rows === 0) return;
    const times = [prevTime_s];
    for (let k = 0; k < snap.rows; k++) times.push(snap.data[k * COLS + T]);
    const gaps = times.slice(1).map((t, k) => t - times[k]);
    expect(Math.min(...gaps)).toBeGreaterThan(0);
    // Chunks of steps differ by at most one; the chunk the ride ends in may be shorter.
    const whole = snap.status === 'running' ? gaps : gaps.slice(0, -1);
    if (whole.length > 1) expect(Math.max(...whole) - Math.min(...whole)).toBeLessThan(dt_s * (1 + 1e-6));
    for (let c = 0; c < COLS; c++) {
      expect(snap.data[(snap.rows - 1) * COLS + c]).toBe(snap.outputs[outputId(SERIES_COLUMNS[c])]);
    }
  }

  it('holds at 1000× with 60 Hz and jittery frames: at most N rows, evenly spaced, never dropping the latest', () => {
    const dt = 0.05;
    for (const maxRowsPerSnapshot of [DEFAULT_MAX_ROWS_PER_SNAPSHOT, 7]) {
      const s = new RideScheduler(core, ride('thesis-s3-regen'), { dt_s: dt, maxRowsPerSnapshot });
      const rand = seeded(7);
      s.setWarp(1000);
      s.play();
      let t = 0;
      let frames = 0;
      let totalRows = 0;
      while (s.playing) {
        const snap = s.advance(frames % 2 ? 1 / 60 : 0.2 * rand());
        checkSnapshot(snap, t, dt, maxRowsPerSnapshot);
        totalRows += snap.rows;
        t = s.time_s;
        frames++;
      }
      expect(s.status).toBe('voltage-low');
      expect(totalRows).toBeLessThanOrEqual(frames * maxRowsPerSnapshot);
      s.destroy();
    }
  });

  it('at 1× gives at most one row per step; long frames give at most N rows, the last at the end of the ride', () => {
    const dt = 0.05;
    const s = new RideScheduler(core, ride('thesis-s3-regen'), { dt_s: dt, maxRowsPerSnapshot: 8 });
    s.play();
    let t = 0;
    for (let k = 0; k < 600; k++) {
      const snap = s.advance(1 / 60);
      checkSnapshot(snap, t, dt, 1);
      t = s.time_s;
    }
    const big = s.advance(3000);
    checkSnapshot(big, t, dt, 8);
    expect(big.rows).toBe(8);
    expect(big.status).toBe('running');
    t = s.time_s;
    // Far past the end (2e10 steps, more than one plant call can count): the ride's final state ends it.
    const huge = s.advance(1e9);
    checkSnapshot(huge, t, dt, 8);
    expect(huge.status).toBe('voltage-low');
    expect(huge.data[(huge.rows - 1) * COLS + T]).toBe(s.time_s);
    expect(s.time_s).toBeGreaterThan(6000);
    s.destroy();
  });

  it('"to the end" thins its dense-output rows evenly to the bound and keeps the final row', () => {
    const s = new RideScheduler(core, ride('thesis-s1-battery-70'), { toEndInterval_s: 1, toEndMaxRows: 50 });
    const snap = s.runToEnd();
    expect(snap.rows).toBe(50);
    const times = Array.from({ length: snap.rows }, (_, k) => snap.data[k * COLS + T]);
    expect(times[0]).toBe(0);
    expect(times.at(-1)).toBe(s.time_s);
    const gaps = times.slice(1, -1).map((x, k) => x - times[k]);
    expect(Math.max(...gaps) - Math.min(...gaps)).toBeLessThanOrEqual(1 + 1e-9);
    s.destroy();
  });
});

describe('inputs mid-ride', () => {
  it('battery → regen on a descent: the current goes from clamped at 0 to charging at the next step, not before', () => {
    const dt = 0.25;
    const r = ride('thesis-s3-battery');
    const s = new RideScheduler(core, r, { dt_s: dt });
    const ref = referencePlant(r);
    let steps = 0;
    const descending = () => s.outputs[outputId('grade_rad')] < 0 && s.outputs[outputId('current_clamped')] === 1;
    while (!descending() && steps < 100000) {
      s.step();
      steps++;
    }
    expect(descending()).toBe(true);
    ref.advanceFixed(dt, steps);
    expectSameBits(s.outputs, ref.outputs);
    expect(s.outputs[outputId('current_a')]).toBe(0);

    s.setInputs({ drive_mode: 1 });
    expect(s.pendingInputs()).toEqual({ drive_mode: 1 });
    expect(s.settings().drive_mode).toBe(0);
    expect(s.outputs[outputId('current_a')]).toBe(0);
    expect(s.outputs[outputId('drive_mode')]).toBe(0);

    const snap = s.step();
    expect(s.pendingInputs()).toEqual({});
    expect(s.outputs[outputId('drive_mode')]).toBe(1);
    expect(s.outputs[outputId('current_a')]).toBeLessThan(0);
    expect(snap.data[SERIES_COLUMNS.indexOf('current_a')]).toBeLessThan(0);
    // Exactly what a plant does with the setting written between the two steps.
    ref.set('drive_mode', 1);
    ref.advanceFixed(dt, 1);
    expectSameBits(s.outputs, ref.outputs);
    ref.destroy();
    s.destroy();
  });

  it('gear, pedal torque, rider weight and any setting queued while playing apply before the next frame’s first step', () => {
    const dt = 0.25;
    const r = ride('thesis-s2-regen');
    const s = new RideScheduler(core, r, { dt_s: dt });
    const ref = referencePlant(r);
    s.play();
    for (let k = 0; k < 40; k++) s.advance(0.75);
    ref.advanceFixed(dt, 120);
    const inputs = { gear_ratio: 2, pedal_torque_nm: 12, rider_weight_n: 900, rolling_coeff: 0.006 };
    s.setInputs(inputs);
    s.setInputs({ gear_ratio: 2.5 }); // the later value of a field wins
    expect(s.pendingInputs()).toEqual({ ...inputs, gear_ratio: 2.5 });
    expect(s.advance(0.75).rows).toBe(3);
    ref.setMany({ ...inputs, gear_ratio: 2.5 });
    ref.advanceFixed(dt, 3);
    expectSameBits(s.outputs, ref.outputs);
    expect(s.settings()).toMatchObject({ ...inputs, gear_ratio: 2.5 });
    ref.destroy();
    s.destroy();
  });

  it('a bad input is refused with a message naming the field, queues nothing, and the ride goes on unchanged', () => {
    const dt = 0.05;
    const r = ride('thesis-s1-manual-g1.2');
    const s = new RideScheduler(core, r, { dt_s: dt });
    s.setWarp(1000);
    s.play();
    for (let k = 0; k < 20; k++) s.advance(1 / 60);
    const refusals: [Settings, string, RegExp][] = [
      [{ drive_mode: 4 }, 'drive_mode', /^drive_mode: 4 is outside the allowed range 0 to 3$/],
      [{ gear_ratio: 2, drive_mode: 1.5 }, 'drive_mode', /drive_mode: 1.5 is not one of the whole-number choices/],
      [{ rider_weight_n: NaN }, 'rider_weight_n', /rider_weight_n: .* is not a finite number/],
      [{ pedal_torque_nm: -1 }, 'pedal_torque_nm', /pedal_torque_nm: -1 N·m is outside the allowed range 0 to 200/],
      [{ gear_ratio: '2' as unknown as number }, 'gear_ratio', /gear_ratio: "2" is not a number/],
      [{ turbo: 1 } as Settings, 'turbo', /unknown setting "turbo"/],
    ];
    for (const [inputs, field, message] of refusals) {
      let caught: unknown;
      try {
        s.setInputs(inputs);
      } catch (e) {
        caught = e;
      }
      expect(caught).toBeInstanceOf(SchedulerInputError);
      expect((caught as SchedulerInputError).field).toBe(field);
      expect((caught as Error).message).toMatch(message);
      expect(s.pendingInputs()).toEqual({});
    }
    expect(() => s.setInputs(null as unknown as Settings)).toThrow(expect.objectContaining({ field: 'settings' }));
    expect(s.playing).toBe(true);
    play(s, () => 1 / 60);
    expectSameBits(s.outputs, cliOutputs(r, { integrator: 'fixed', dt_s: dt }));
    s.destroy();
  });

  it('a bad ride or option is refused at construction, naming the field', () => {
    const r = ride('thesis-s1-battery-70');
    const attempt = (settings: Settings, grade: GradeTable, options: SchedulerOptions = {}) => () =>
      new RideScheduler(core, { settings, grade }, options);
    expect(attempt({ ...r.settings, gear_ratio: 9 }, r.grade)).toThrow(
      expect.objectContaining({ field: 'gear_ratio', message: expect.stringMatching(/^gear_ratio: 9 is outside the allowed range 1.2 to 4.6$/) }),
    );
    expect(attempt(r.settings, { distance_m: [0, 10, 5], angle_rad: [0, 0, 0] })).toThrow(RouteFormatError);
    expect(attempt(r.settings, { distance_m: [0, 10], angle_rad: [0, 'steep' as unknown as number] })).toThrow(
      expect.objectContaining({ field: 'grade.angle_rad' }),
    );
    expect(attempt(r.settings, r.grade, { dt_s: 0 })).toThrow(expect.objectContaining({ field: 'dt_s' }));
    expect(attempt(r.settings, r.grade, { maxRowsPerSnapshot: 2.5 })).toThrow(expect.objectContaining({ field: 'maxRowsPerSnapshot' }));
  });
});
