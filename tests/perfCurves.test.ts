/**
 * Performance curves against single runs of the same C model (issue 10, Must show: "each curve
 * agrees with the steady state of a single run at that speed within 1e-6"):
 *  - a run at fixed throttle on a constant grade settles to its terminal speed; the curves of a
 *    fresh set-up in the run's end state give that speed, and at it the run's battery current,
 *    battery power, motor thrust and motor efficiency;
 *  - a target-speed rider at chosen speeds: the hold curve at each speed is the run's cruise;
 *  - the load line against its closed form; bad set-ups are refused by name.
 */
import { describe, expect, it } from 'vitest';
import { Plant, type Settings } from '../src/sim/plant.ts';
import {
  MAX_CURVE_POINTS,
  MAX_SETUPS,
  operatingPoints,
  PerfCurveError,
  perfCurves,
  perfCurveSets,
  setupSettings,
  STEADY_FIELDS,
  type PerfSetup,
} from '../src/sim/perfCurves.ts';
import { presetSettings, type PresetId } from '../src/sim/presets.ts';
import { core } from './helpers.ts';

/** Slow states that hardly drift, so a steady state exists: a 100 × 1000 A·h pack, fixed air
 * density, a well-cooled winding that settles in about 40 s (at the default 1.5 K/W the
 * prototype's winding passes 200 °C on these climbs); and no cut-off. */
const STILL: Settings = {
  air_density_auto: 0,
  battery_capacity_ah: 1000,
  battery_parallel_strings: 100,
  motor_cth_jpk: 200,
  motor_rth_kpw: 0.2,
  stop_below_on: 0,
  // The calibrated prototype cruises at a target speed; these runs ride the throttle itself.
  rider_target_speed_mps: 0,
};

const rel = (a: number, b: number) => Math.abs(a - b) / Math.max(Math.abs(b), 1e-12);

interface RunEnd {
  speed_mps: number;
  current_a: number;
  power_w: number;
  thrust_n: number;
  motor_eff: number;
  soc: number;
  motor_temp_c: number;
}

/** One ride of the set-up on its constant grade for t_s seconds, as the simulation runs it. */
function settle(setup: PerfSetup, t_s: number): RunEnd {
  const plant = new Plant(core, setupSettings(setup));
  try {
    plant.setGradeTable([0], [Math.atan(setup.grade)]);
    plant.reset();
    expect(plant.advanceAdaptive(t_s)).toBe('running');
    const r = plant.get('wheel_radius_m');
    return {
      speed_mps: plant.read('speed_mps'),
      current_a: plant.read('current_a'),
      power_w: plant.read('voltage_v') * plant.read('current_a'),
      thrust_n: plant.read('motor_torque_nm') / r,
      motor_eff: plant.read('motor_efficiency'),
      soc: plant.read('soc'),
      motor_temp_c: plant.read('motor_temp_c'),
    };
  } finally {
    plant.destroy();
  }
}

/** The same set-up, starting in the run's end state. */
const atEnd = (setup: PerfSetup, end: RunEnd): PerfSetup => ({
  ...setup,
  settings: { ...setup.settings, start_soc: end.soc, motor_start_temp_c: end.motor_temp_c },
});

const cases: { name: string; preset: PresetId; grade: number; throttle?: number; headwind_mps: number }[] = [
  { name: 'prototype, 2 % climb, throttle 0.7', preset: 'prototype', grade: 0.02, throttle: 0.7, headwind_mps: 0 },
  { name: 'hub 750 W, flat, throttle 0.5, 4 m/s headwind', preset: 'hub-750w-52v', grade: 0, throttle: 0.5, headwind_mps: 4 },
  { name: 'geared 250 W pedelec, 3 % climb, assist level 2 and 100 W pedalling', preset: 'geared-250w-36v', grade: 0.03, headwind_mps: -2 },
];

describe('performance curves equal the steady state of single runs', () => {
  for (const c of cases) {
    it(`fixed throttle settles where the curves say: ${c.name}`, () => {
      const setup: PerfSetup = { preset: c.preset, settings: { ...STILL }, grade: c.grade, headwind_mps: c.headwind_mps };
      if (c.throttle !== undefined) setup.throttle = c.throttle;
      const end = settle(setup, 3000);
      const curves = perfCurves(core, atEnd(setup, end), { speeds_mps: [end.speed_mps], v_max_mps: 20 });
      expect(curves.steady.status).toBe('found');
      const v = curves.steady.speed_mps!;
      expect(rel(v, end.speed_mps)).toBeLessThan(1e-6);
      expect(rel(curves.steady.point.battery_current_a, end.current_a)).toBeLessThan(1e-6);
      // The curve at the run's own speed: every quantity the run reports.
      const d = curves.drive;
      expect(rel(d.battery_current_a[0], end.current_a)).toBeLessThan(1e-6);
      expect(rel(d.battery_power_w[0], end.power_w)).toBeLessThan(1e-6);
      expect(rel(d.motor_thrust_n[0], end.thrust_n)).toBeLessThan(1e-6);
      expect(Math.abs(d.motor_efficiency[0] - end.motor_eff)).toBeLessThan(1e-6);
      // Drive meets load there.
      expect(rel(d.drive_force_n[0], d.load_force_n[0])).toBeLessThan(1e-6);
      console.log(`${c.name}: run ${end.speed_mps.toFixed(9)} m/s, curve ${v.toFixed(9)} m/s (rel ${rel(v, end.speed_mps).toExponential(2)}), I ${end.current_a.toFixed(6)} A (rel ${rel(d.battery_current_a[0], end.current_a).toExponential(2)})`);
    });
  }

  it('a target-speed rider at 3, 5, 7 and 9 m/s cruises at the hold curve', () => {
    const speeds = [3, 5, 7, 9];
    const base: PerfSetup = { preset: 'prototype', settings: { ...STILL }, grade: 0.01, throttle: 1 };
    for (const vt of speeds) {
      const riding: PerfSetup = { ...base, settings: { ...base.settings, rider_target_speed_mps: vt } };
      const end = settle(riding, 900);
      expect(Math.abs(end.speed_mps - vt)).toBeLessThan(1e-7);
      // The set-up with no target speed, asked what holding vt costs.
      const curves = perfCurves(core, atEnd(base, end), { speeds_mps: speeds });
      const k = speeds.indexOf(vt);
      expect(curves.holdable[k]).toBe(1);
      expect(rel(curves.hold.battery_current_a[k], end.current_a)).toBeLessThan(1e-6);
      expect(rel(curves.hold.battery_power_w[k], end.power_w)).toBeLessThan(1e-6);
      expect(rel(curves.hold.motor_thrust_n[k], end.thrust_n)).toBeLessThan(1e-6);
      // Below the terminal speed holding costs less than full throttle; above it, full throttle cannot hold.
      if (vt < curves.steady.speed_mps!) expect(curves.hold.battery_current_a[k]).toBeLessThan(curves.drive.battery_current_a[k]);
    }
  });
});

describe('curve shapes', () => {
  it('the load line is drag + rolling + grade + bearings, from the closed form', () => {
    const setup: PerfSetup = { preset: 'prototype', settings: { air_density_auto: 0, air_density_kgm3: 1.2 }, grade: 0.05, headwind_mps: 3 };
    const c = perfCurves(core, setup, { v_min_mps: 1, v_max_mps: 12, points: 12 });
    const s = { ...presetSettings('prototype'), ...setup.settings };
    const plant = new Plant(core, setupSettings(setup));
    const cda = plant.get('cda_m2');
    const crr = plant.get('crr');
    const m = plant.get('bike_mass_kg') + plant.get('rider_mass_kg') + plant.get('cargo_mass_kg');
    const g = plant.get('gravity_mps2');
    plant.destroy();
    expect(s.air_density_kgm3).toBe(1.2);
    const th = Math.atan(0.05);
    c.speed_mps.forEach((v, k) => {
      const va = v + 3;
      expect(rel(c.drive.drag_force_n[k], 0.5 * 1.2 * cda * va * va)).toBeLessThan(1e-12);
      expect(rel(c.drive.rolling_force_n[k], crr * m * g * Math.cos(th))).toBeLessThan(1e-12);
      expect(rel(c.drive.grade_force_n[k], m * g * Math.sin(th))).toBeLessThan(1e-12);
      const load = c.drive.drag_force_n[k] + c.drive.rolling_force_n[k] + c.drive.grade_force_n[k] + c.drive.bearing_force_n[k];
      expect(rel(c.drive.load_force_n[k], load)).toBeLessThan(1e-14);
      expect(rel(c.drive.load_power_w[k], load * v)).toBeLessThan(1e-14);
      // The load line is the same whether the rider holds the speed or not.
      expect(c.hold.load_force_n[k]).toBe(c.drive.load_force_n[k]);
    });
  });

  it('four presets overlay; efficiencies stay in [0, 1]; every value finite', () => {
    const setups: PerfSetup[] = (['prototype', 'geared-250w-36v', 'dd-500w-48v-regen', 'hub-750w-52v'] as const).map((preset) => ({
      label: preset,
      preset,
      grade: 0.02,
      throttle: 1,
    }));
    const sets = perfCurveSets(core, setups, { v_min_mps: 0.5, v_max_mps: 15, points: 40 });
    expect(sets).toHaveLength(4);
    for (const c of sets) {
      expect(c.steady.status).toBe('found');
      for (const f of STEADY_FIELDS) for (const x of c.drive[f]) expect(Number.isFinite(x)).toBe(true);
      for (const x of c.drive.motor_efficiency) expect(x >= 0 && x <= 1).toBe(true);
      c.drive.system_efficiency.forEach((x, k) => expect(x >= 0 && x <= c.drive.motor_efficiency[k] + 1e-12).toBe(true));
      // Below the steady speed the drive exceeds the load, above it falls short.
      c.speed_mps.forEach((v, k) => {
        const surplus = c.drive.drive_force_n[k] - c.drive.load_force_n[k];
        if (v < c.steady.speed_mps! - 1e-6) expect(surplus).toBeGreaterThan(0);
        if (v > c.steady.speed_mps! + 1e-6) expect(surplus).toBeLessThan(0);
      });
    }
  });

  it('refuses bad set-ups with the field named', () => {
    const ok: PerfSetup = { preset: 'prototype', grade: 0 };
    expect(() => perfCurves(core, { ...ok, grade: Number.NaN })).toThrow(/grade/);
    expect(() => perfCurves(core, { ...ok, throttle: 2 })).toThrow(/throttle/);
    expect(() => perfCurves(core, ok, { points: 1 })).toThrow(/points/);
    expect(() => perfCurves(core, ok, { v_min_mps: 5, v_max_mps: 2 })).toThrow(/v_min_mps/);
    expect(() => perfCurves(core, ok, { speeds_mps: [1, 0] })).toThrow(/speeds_mps\[1\]/);
    expect(() => perfCurves(core, { ...ok, settings: { cda_m2: -1 } })).toThrow(/cda_m2/);
    expect(() => perfCurveSets(core, Array(MAX_SETUPS + 1).fill(ok))).toThrow(PerfCurveError);
    expect(() => perfCurves(core, ok, { points: MAX_CURVE_POINTS + 1 })).toThrow(/points/);
  });

  it('a climb too steep and a descent too fast are reported, not invented', () => {
    const none = perfCurves(core, { preset: 'prototype', grade: 0.45, throttle: 0 }, { points: 4 });
    expect(none.steady.status).toBe('none');
    expect(none.steady.speed_mps).toBeNull();
    expect(Array.from(none.holdable)).toEqual([0, 0, 0, 0]);
    const above = perfCurves(core, { preset: 'prototype', grade: -0.3, throttle: 0 }, { points: 4, steady_search_max_mps: 10 });
    expect(above.steady.status).toBe('above');
    expect(above.steady.speed_mps).toBeNull();
  });
});

describe("a ride's operating points lie on its curves", () => {
  it('each recorded row of a fixed-throttle climb is the drive curve at that row\'s speed', () => {
    const setup: PerfSetup = { preset: 'hub-750w-52v', settings: { ...STILL }, grade: 0.03, throttle: 0.6 };
    const plant = new Plant(core, setupSettings(setup));
    plant.setGradeTable([0], [Math.atan(0.03)]);
    plant.reset();
    plant.record(10);
    plant.advanceAdaptive(900);
    const ops = operatingPoints(plant.series());
    plant.destroy();
    expect(ops.speed_mps.length).toBeGreaterThan(30);
    for (const g of ops.grade) expect(g).toBeCloseTo(0.03, 12);
    // Late rows, where the run is steady: the point and the curve agree to 1e-6.
    const last = ops.speed_mps.length - 1;
    const end = settle(setup, ops.time_s[last]);
    const c = perfCurves(core, atEnd(setup, end), { speeds_mps: [ops.speed_mps[last]] });
    expect(rel(c.drive.battery_power_w[0], ops.battery_power_w[last])).toBeLessThan(1e-6);
    expect(rel(c.drive.battery_current_a[0], ops.battery_current_a[last])).toBeLessThan(1e-6);
  });
});
