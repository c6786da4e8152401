/** The typed wasm API: closed forms, mid-ride inputs, no per-step allocation, no NaN. */
import { readdirSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { readRouteFile, ROUTES_DIR } from '../src/sim/node/routeFiles.ts';
import { OUTPUTS, SETTINGS } from '../src/sim/plantLayout.generated.ts';
import { Plant, PlantInputError, type SettingName } from '../src/sim/plant.ts';
import { core, relDiff } from './helpers.ts';

describe('flat steady state matches the closed form', () => {
  it.each([0, 1])('variant %d: i = ΣT/α and ω = (V − Re·i)/α to 1e-6', (model) => {
    // A battery too large to discharge holds V, so the ride settles.
    const p = new Plant(core, { model_variant: model, cb_f: 1e9, stop_below_on: 0, rider_weight_n: 800, gear_ratio: 2 });
    p.advanceAdaptive(20000);
    const M = 40.257 * 9.81 + 800;
    const i = (0.2806 + (0.7383 + 0.424) / 2 + 0.3345 * M * 0.0045) / 4.971;
    const w = (p.read('voltage_v') - 20.0853 * i) / 4.971;
    expect(relDiff(p.read('current_a'), i)).toBeLessThan(1e-6);
    expect(relDiff(p.read('wheel_omega_radps'), w)).toBeLessThan(1e-6);
    expect(relDiff(p.read('pedal_rpm'), (w / 2) * (60 / (2 * Math.PI)))).toBeLessThan(1e-6);
    p.destroy();
  });
});

describe('the bonds of figure 4.15', () => {
  it('satisfy the junction and element laws at every step of a hilly regenerating ride', () => {
    const p = new Plant(core, { drive_mode: 1, pedal_torque_nm: 8 });
    p.setGradeTable([0, 500, 500, 3000, 3000], [0, 0, -0.03, -0.03, 0.02]);
    p.reset();
    const e = (k: number) => p.read(`e${k}` as never);
    const f = (k: number) => p.read(`f${k}` as never);
    let sawRegen = false;
    for (let k = 0; k < 3000 && p.status === 'running'; k++) {
      p.advanceFixed(0.5, 1);
      sawRegen ||= p.read('current_a') < 0;
      const scale = 1 + Math.abs(e(13));
      expect(Math.abs(e(2) + e(4) - e(3) - e(5)) / scale).toBeLessThan(1e-12); // 1-junction ω
      expect(Math.abs(e(6) + e(8) - e(7) - e(9)) / scale).toBeLessThan(1e-12); // 1-junction v
      expect(Math.abs(e(10) + e(12) + e(13) - e(11)) / scale).toBeLessThan(1e-12); // 1-junction ω front
      expect(Math.abs(e(16) - e(14) - e(15))).toBeLessThan(1e-9); // electrical 1-junction
      expect(e(13)).toBeCloseTo(4.971 * f(14), 10); // GY
      expect(e(14)).toBeCloseTo(4.971 * f(13), 10);
      expect(f(6)).toBeCloseTo(0.3345 * f(5), 12); // TF r
      expect(e(1) * f(1)).toBeCloseTo(e(2) * f(2), 10); // MTF g conserves power
      expect(e(5) * f(5)).toBeCloseTo(e(6) * f(6), 10);
    }
    expect(sawRegen).toBe(true);
    p.destroy();
  });
});

describe('inputs change mid-ride', () => {
  it('switching battery → regen on a descent reverses the current at the next step', () => {
    const p = new Plant(core, { drive_mode: 0 });
    p.setGradeTable([0], [-0.04]);
    p.reset();
    p.advanceFixed(0.05, 4000);
    expect(p.read('current_a')).toBe(0); // battery mode cannot brake: clamped at 0
    p.set('drive_mode', 1);
    p.stepFixed(0.05);
    expect(p.read('current_a')).toBeLessThan(-0.5);
    expect(p.read('energy_balance_rel_error')).toBeLessThan(1e-9);
    p.destroy();
  });
  it('a mass change keeps the ledger balanced', () => {
    const p = new Plant(core, { model_variant: 1 });
    p.advanceFixed(0.05, 2000);
    p.set('rider_weight_n', 900);
    p.advanceFixed(0.05, 2000);
    expect(p.read('energy_balance_rel_error')).toBeLessThan(1e-9);
    p.destroy();
  });
  it('a refused value names the field and leaves the old one', () => {
    const p = new Plant(core);
    expect(() => p.set('gear_ratio', 9)).toThrow(PlantInputError);
    expect(() => p.set('gear_ratio', 9)).toThrow(/gear_ratio: 9 is outside the allowed range 1.2 to 4.6/);
    expect(() => p.set('rider_weight_n', Number.NaN)).toThrow(/rider_weight_n: nan is not a finite number/i);
    expect(() => p.setGradeTable([0, 1], [0])).toThrow(/2 distances but 1 angles/);
    expect(p.get('gear_ratio')).toBe(1.4);
    p.destroy();
  });
});

describe('stepping allocates nothing', () => {
  it('reads outputs through one Float64Array view over wasm memory', () => {
    const p = new Plant(core);
    const view = p.outputs;
    const before = core.memory.byteLength;
    for (let k = 0; k < 1000; k++) p.stepFixed(0.05);
    expect(p.outputs).toBe(view);
    expect(core.memory.byteLength).toBe(before);
    expect(view[OUTPUTS.indexOf('time_s')]).toBeCloseTo(50, 9);
    p.destroy();
  });
});

/** Counts the plant takes as whole numbers only (native/plant.c, is_whole_number_setting). */
const WHOLE_COUNTS = new Set(['battery_series_cells', 'battery_parallel_strings', 'pas_level']);

describe('no NaN reaches an output', () => {
  // A deterministic pseudo-random sweep over every setting's allowed range.
  let seed = 12345;
  const rand = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
  it('for 300 random plants, fixed and adaptive', () => {
    for (let trial = 0; trial < 300; trial++) {
      const p = new Plant(core);
      for (const s of SETTINGS) {
        if (rand() < 0.6 || s.name === 'max_time_s') continue;
        let v = s.min + (s.max - s.min) * rand() ** 3;
        if (s.unit === 'enum' || s.unit === 'bool' || WHOLE_COUNTS.has(s.name)) v = Math.round(v);
        // In range, but the road model also checks fields against each other (boost_vin_min_v
        // below boost_vin_max_v, …): such a refusal names the field and keeps the old value.
        try {
          p.set(s.name as SettingName, v);
        } catch (e) {
          expect((e as Error).message, s.name).toContain(s.name);
          expect(p.get(s.name as SettingName)).not.toBe(v);
        }
      }
      p.set('max_time_s', 3000);
      p.setGradeTable([0, 200, 200, 900], [0, 0.3 * (rand() - 0.5), -0.2, 0.5 * (rand() - 0.5)]);
      p.reset();
      if (trial % 2) p.advanceAdaptive(3000);
      else p.advanceFixed(0.5, 6000);
      for (let k = 0; k < OUTPUTS.length; k++) {
        if (!Number.isFinite(p.outputs[k])) expect.fail(`trial ${trial}: ${OUTPUTS[k]} = ${p.outputs[k]}`);
      }
      p.destroy();
    }
  });
});

describe('route library', () => {
  const files = readdirSync(ROUTES_DIR).filter((f) => f.endsWith('.json'));
  it.each(files)('%s parses and carries its source and licence', (file) => {
    const r = readRouteFile(`${ROUTES_DIR}${file}`);
    expect(`${r.id}.json`).toBe(file);
    expect(r.source.length).toBeGreaterThan(10);
    expect(r.licence.length).toBeGreaterThan(3);
  });
});

describe('the route picker', () => {
  it('offers exactly the files of public/routes', async () => {
    const { LIBRARY_ROUTES } = await import('../src/sim/routeLibrary.ts');
    const files = readdirSync(ROUTES_DIR).filter((f) => f.endsWith('.json')).map((f) => f.replace(/\.json$/, ''));
    expect(LIBRARY_ROUTES.map((r) => r.id).sort()).toEqual(files.sort());
  });
});
