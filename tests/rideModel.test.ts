/**
 * The ride scheduler and the run summary with a model description: the model's columns,
 * mid-ride changes as marks, the road (heading, surface, stops, end) applied as the CLI
 * applies it, and the summary recording what the run used.
 */
import { describe, expect, it } from 'vitest';
import { socForRestVoltage } from '../src/sim/battery.ts';
import { MODELS } from '../src/sim/models.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { SERIES_COLUMNS } from '../src/sim/plantLayout.generated.ts';
import { presetSettings } from '../src/sim/presets.ts';
import { roadOfPoints, type RideRoad } from '../src/sim/rideRoad.ts';
import { cumulativeDistance_m } from '../src/sim/routeImport/geodesy.ts';
import { runModelRide, runRide, stopReasonText, summarizeOutputs } from '../src/sim/run.ts';
import { findScenario } from '../src/sim/scenarios.ts';
import { RideScheduler, SchedulerInputError } from '../src/sim/scheduler.ts';
import { SchedulerSession } from '../src/sim/schedulerProtocol.ts';
import { selectColumns } from '../src/sim/seriesColumns.ts';
import { core, expectSameBits } from './helpers.ts';

const s1 = findScenario('thesis-s1-battery-70')!;
const flat = loadLibraryRoute('thesis-s1-flat').grade;

describe('selectColumns', () => {
  it('picks columns by name from a row-major series', () => {
    const series = { columns: ['time_s', 'distance_m', 'speed_mps'] as const, rows: 2, data: Float64Array.from([0, 1, 2, 10, 11, 12]) };
    const out = selectColumns(series, ['speed_mps', 'time_s']);
    expect(out.columns).toEqual(['speed_mps', 'time_s']);
    expect(Array.from(out.data)).toEqual([2, 0, 12, 10]);
    expect(() => selectColumns(series, ['soc'])).toThrow(/series column "soc" is not recorded/);
  });
});

describe('marks: changes made mid-ride', () => {
  it('a changed input is marked where it took effect, once; an unchanged one is not', () => {
    const s = new RideScheduler(core, { settings: s1.settings, grade: flat });
    try {
      s.advance(0); // nothing
      for (let k = 0; k < 10; k++) s.step();
      const t = s.time_s;
      const x = s.outputs[SERIES_COLUMNS.indexOf('distance_m')];
      s.setInputs({ gear_ratio: 2.2, drive_mode: s1.settings.drive_mode! });
      const snap = s.step();
      expect(snap.marks).toEqual([{ time_s: t, distance_m: x, name: 'gear_ratio', from: 1.4, to: 2.2 }]);
      expect(s.step().marks).toEqual([]);
      s.setInputs({ gear_ratio: 2.2 });
      s.step();
      expect(s.summary().marks).toHaveLength(1);
      s.reset();
      expect(s.summary().marks).toEqual([]);
    } finally {
      s.destroy();
    }
  });

  it('the model is the load\'s: another model_variant mid-ride is refused by name', () => {
    const s = new RideScheduler(core, { settings: s1.settings, grade: flat });
    try {
      expect(() => s.setInputs({ model_variant: 2 })).toThrow(SchedulerInputError);
      expect(() => s.setInputs({ model_variant: 2 })).toThrow(/model_variant: this ride is the thesis model/);
      expect(s.pendingInputs()).toEqual({});
    } finally {
      s.destroy();
    }
  });

  it('the Worker protocol carries marks and the model and preset in status', () => {
    const session = new SchedulerSession(core);
    try {
      const loaded = session.handle({ type: 'load', settings: s1.settings, grade: flat, model: 'corrected', route: { name: 'flat' } });
      const status = loaded.events.find((e) => e.type === 'status');
      expect(status).toMatchObject({ model: 'corrected', settings: { model_variant: 1 } });
      session.handle({ type: 'setInputs', inputs: { gear_ratio: 3 } });
      const step = session.handle({ type: 'step' }).events.find((e) => e.type === 'snapshot');
      expect(step).toMatchObject({ marks: [{ name: 'gear_ratio', from: 1.4, to: 3 }] });
      const bad = session.handle({ type: 'load', settings: {}, grade: flat, model: 'fancy' as never });
      expect(bad.events).toMatchObject([{ type: 'error', field: 'model', message: expect.stringMatching(/model: "fancy" is not one of/) }]);
    } finally {
      session.destroy();
    }
  });
});

describe('the summary records what the run used', () => {
  it('thesis: every setting it reads, the route, no road block; its nine ledger terms unchanged', () => {
    const r = runModelRide(core, MODELS.thesis, s1.settings, { grade: flat }, {}, { route: { id: 'thesis-s1-flat', name: 'flat' } });
    expect(Object.keys(r.summary.settings!)).toEqual(MODELS.thesis.settings.map((s) => s.name));
    expect(r.summary.settings!.rider_weight_n).toBe(700);
    expect(r.summary.route).toEqual({ id: 'thesis-s1-flat', name: 'flat' });
    expect(r.summary.road).toBeUndefined();
    expect(Object.keys(r.summary.energy_wh)).toHaveLength(9);
    // The entry point the thesis tests and docs/validation.md use gives the same ride.
    const old = runRide(core, s1.settings, flat).summary;
    expect(old.distance_m).toBe(r.summary.distance_m);
    expect(old.energy_wh).toEqual(r.summary.energy_wh);
  });

  it('summarizeOutputs of a snapshot names the model and carries the context', () => {
    const s = new RideScheduler(core, { settings: s1.settings, grade: flat, model: 'thesis', preset: 'x' });
    try {
      const snap = s.current();
      const sum = summarizeOutputs(snap.outputs, 0, 'fixed', { marks: [] });
      expect(sum.model).toBe('thesis');
      expect(sum.settings).toBeUndefined();
      expect(s.summary().preset).toBe('x');
    } finally {
      s.destroy();
    }
  });
});

/** The road model end to end, once the wasm carries it (model_variant 2 answers errors before). */
function roadModelBuilt(): boolean {
  try {
    const p = MODELS.road.create(core);
    try {
      p.setGradeTable([0], [0]);
      p.set('max_time_s', 1);
      return p.advanceFixed(0.05, 40) !== 'numeric-error' && p.read('time_s') > 0;
    } finally {
      p.destroy();
    }
  } catch {
    return false;
  }
}

/** A straight flat line from (lat0, lon0) heading due north (+1) or due south (−1), n points 100 m apart. */
function line(sign: 1 | -1, n = 41): RideRoad {
  const lat = Array.from({ length: n }, (_, k) => 41.5 + sign * k * 0.0009);
  const lon = lat.map(() => -81.6);
  const d = cumulativeDistance_m(lat, lon);
  const points = lat.map((la, k) => ({ lat_deg: la, lon_deg: lon[k], elevation_m: 200, distance_m: d[k] }));
  return roadOfPoints(points, { distance_m: [0], angle_rad: [0] });
}

describe.skipIf(!roadModelBuilt())('road model through the model description (skipped until the wasm has it)', () => {
  const proto = presetSettings('prototype');

  it('the scheduler carries all road columns and a fixed ride is bit for bit runModelRide', () => {
    const road: RideRoad = { ...line(1), stops_m: [1500, 3000] };
    const s = new RideScheduler(core, { settings: proto, ...road, model: 'road', preset: 'prototype' });
    try {
      expect(s.columns).toEqual(SERIES_COLUMNS);
      s.setWarp(1000);
      s.play();
      let snap = s.advance(0);
      for (let k = 0; s.playing && k < 1e5; k++) snap = s.advance(1 / 60);
      expect(snap.columns).toEqual(SERIES_COLUMNS);
      const cli = runModelRide(core, MODELS.road, proto, road, { integrator: 'fixed' }, { preset: 'prototype' });
      expect(s.summary('fixed')).toEqual(cli.summary);
      expect(cli.summary.stop_reason).toBe('distance');
      expect(cli.summary.road!.stops_made).toBe(2);
      expect(cli.summary.distance_m).toBeCloseTo(road.length_m!, 6);
    } finally {
      s.destroy();
    }
  });

  it('wind over the map is taken against the heading: due north into a north wind is a plain headwind', () => {
    const wind = { ...proto, wind_speed_mps: 5, wind_from_deg: 0 };
    const north = runModelRide(core, MODELS.road, wind, line(1)).summary;
    const south = runModelRide(core, MODELS.road, wind, line(-1)).summary;
    const head = runModelRide(core, MODELS.road, { ...proto, headwind_mps: 5 }, line(1)).summary;
    expect(north.duration_s).toBeGreaterThan(south.duration_s);
    expect(north.duration_s).toBeCloseTo(head.duration_s, 6);
    expect(north.energy_wh.drag!).toBeGreaterThan(south.energy_wh.drag!);
  });

  it('a rougher surface from the route costs rolling energy over exactly its stretch', () => {
    const road = line(1);
    const smooth = runModelRide(core, MODELS.road, proto, road).summary;
    const gravel = runModelRide(core, MODELS.road, proto, { ...road, surface: { distance_m: [2000], crr: [0.02] } }).summary;
    expect(gravel.energy_wh.rolling_loss).toBeGreaterThan(smooth.energy_wh.rolling_loss);
    expect(Math.abs(gravel.energy_balance_rel_error)).toBeLessThan(1e-9);
  });

  it('a preset chosen mid-ride is one mark; the summary names the new preset', () => {
    const s = new RideScheduler(core, { settings: proto, ...line(1), model: 'road', preset: 'prototype' });
    try {
      for (let k = 0; k < 20; k++) s.step();
      s.setInputs(presetSettings('hub-750w-52v'), 'hub-750w-52v');
      const snap = s.step();
      expect(snap.marks).toEqual([expect.objectContaining({ name: 'preset', from: 'prototype', to: 'hub-750w-52v' })]);
      expect(s.summary().preset).toBe('hub-750w-52v');
      expect(s.settings().battery_series_cells).toBe(14);
    } finally {
      s.destroy();
    }
  });

  it('a bad road table is refused naming it', () => {
    const base = { settings: proto, ...line(1), model: 'road' as const };
    expect(() => new RideScheduler(core, { ...base, surface: { distance_m: [0], crr: [0.9] } })).toThrow(
      expect.objectContaining({ field: 'surface', message: expect.stringMatching(/surface table: point 0 has crr 0.9/) }),
    );
    expect(() => new RideScheduler(core, { ...base, stops_m: [5, 1] })).toThrow(expect.objectContaining({ field: 'stops_m' }));
    expect(() => new RideScheduler(core, { ...base, stops_m: [1, 'x' as never] })).toThrow(expect.objectContaining({ field: 'stops_m' }));
  });

  it('a ride that empties the pack says so: stalled on an empty battery, not just stalled', () => {
    const r = runModelRide(core, MODELS.road, { ...proto, battery_capacity_ah: 0.05, stop_below_on: 0 }, line(1)).summary;
    expect(r.stop_reason).toBe('stalled');
    expect(r.road!.final_soc).toBeLessThan(1e-6);
    expect(stopReasonText(r)).toBe('battery empty: the bike stalled');
    expect(stopReasonText({ stop_reason: 'distance' })).toMatch(/route end/);
  });

  it('a rest voltage maps to the state of charge whose open-circuit voltage it is', () => {
    const p = MODELS.road.create(core, proto);
    try {
      for (const v of [47, 49, 50.5, 51.4]) expect(p.batteryOcv(socForRestVoltage(p, v))).toBeCloseTo(v, 9);
      expect(socForRestVoltage(p, p.batteryOcv(1))).toBeCloseTo(1, 9);
      expect(() => socForRestVoltage(p, 60)).toThrow(/60 V is outside this pack's open-circuit range/);
    } finally {
      p.destroy();
    }
  });

  it('reset rebuilds the road ride exactly', () => {
    const s = new RideScheduler(core, { settings: proto, ...line(1), model: 'road' });
    try {
      for (let k = 0; k < 200; k++) s.step();
      const first = s.outputs.slice();
      s.reset();
      for (let k = 0; k < 200; k++) s.step();
      expectSameBits(s.outputs.slice(), first);
    } finally {
      s.destroy();
    }
  });
});
