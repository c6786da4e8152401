/**
 * A sweep's typed values are checked before any point runs, as each point would check them: the first
 * bad one is named with its position, and a value refused up front is one the ride itself refuses
 * with the same reason (the ride, not a copy, is the reference).
 */
import { describe, expect, it } from 'vitest';
import { parseAxisValues } from '../src/ui/explore/axisText.ts';
import { MODELS } from '../src/sim/models.ts';
import { SETTINGS } from '../src/sim/plantLayout.generated.ts';
import { LIBRARY_ROUTES } from '../src/sim/routeLibrary.ts';
import { nodeRoads } from '../src/sim/sweep/nodePool.ts';
import { planSweep } from '../src/sim/sweep/plan.ts';
import { runSweepPoint } from '../src/sim/sweep/runPoint.ts';
import type { SweepSpec, SweepValue } from '../src/sim/sweep/types.ts';
import { sweepRangeProblem, sweepSpecProblem, sweepValueProblem, sweepValuesProblem, type SweepValueContext } from '../src/sim/sweep/valueCheck.ts';
import { core } from './helpers.ts';

const ctx = (...models: (keyof typeof MODELS)[]): SweepValueContext => ({ models: models.map((m) => MODELS[m]), routeIds: LIBRARY_ROUTES.map((r) => r.id), ruleNames: ['mine'] });
const thesis = ctx('thesis');
const road = ctx('road');
const table = (name: string) => SETTINGS.find((s) => s.name === name)!;
const list = (text: string) => parseAxisValues(text) as SweepValue[];

describe('sweep values checked before running', () => {
  it('names the first bad value of a typed list with its position: abc, NaN, 1e308', () => {
    expect(sweepValuesProblem('rider_weight_n', list('700, abc, NaN'), thesis)).toBe('value 2 of 3 (abc): rider_weight_n: "abc" is not a number');
    expect(sweepValuesProblem('rider_weight_n', list('700, 800, NaN'), thesis)).toBe('value 3 of 3 (NaN): rider_weight_n: "NaN" is not a number');
    const { max } = table('rider_weight_n');
    expect(sweepValuesProblem('rider_weight_n', list('1e308'), thesis)).toBe(`value 1 of 1 (1e+308): rider_weight_n: 1e+308 is outside the allowed range 0 to ${max} N`);
    expect(sweepValuesProblem('rider_weight_n', list('500:1000:100'), thesis)).toBeUndefined();
  });

  it('holds every setting to the settings table\'s own range, ends included', () => {
    for (const name of ['gear_ratio', 'rider_mass_kg', 'cda_m2', 'battery_capacity_ah']) {
      const { min, max } = table(name);
      const step = (max - min) * 1e-6 || 1e-6;
      expect(sweepValuesProblem(name, [min, max], road), name).toBeUndefined();
      expect(sweepValuesProblem(name, [min, max + step], road), name).toMatch(new RegExp(`^value 2 of 2 .*outside the allowed range ${min} to ${max}`));
      expect(sweepValuesProblem(name, [min - step, max], road), name).toMatch(/^value 1 of 2 /);
    }
  });

  it('rider_mass_kg on a thesis variant is checked as the weight it becomes, and says so in kg and N', () => {
    const { max } = table('rider_weight_n');
    const g = table('gravity_mps2').default;
    expect(sweepValuesProblem('rider_mass_kg', [70, 90], thesis)).toBeUndefined();
    expect(sweepValueProblem('rider_mass_kg', 1000, thesis)).toBe(`rider_mass_kg: 1000 kg weighs ${1000 * g} N, outside rider_weight_n's allowed range 0 to ${max} N`);
  });

  it('enum settings take their names; special axes take known ids', () => {
    expect(sweepValuesProblem('drive_mode', list('battery, regen'), thesis)).toBeUndefined();
    expect(sweepValuesProblem('drive_mode', list('battery, turbo'), thesis)).toMatch(/^value 2 of 2 \(turbo\): drive_mode: "turbo" is not one of battery, regen/);
    expect(sweepValueProblem('battery_chemistry', 'nmc', road)).toBeUndefined();
    expect(sweepValueProblem('route', 'thesis-s3', road)).toBeUndefined();
    expect(sweepValueProblem('route', 'nowhere', road)).toBe('route: "nowhere" is not a library route');
    expect(sweepValueProblem('scenario', 'thesis-s9', thesis)).toBe('scenario: "thesis-s9" is not a known scenario');
    expect(sweepValueProblem('model', 'moped', thesis)).toMatch(/^model: "moped" is not one of thesis, corrected, road/);
    expect(sweepValueProblem('preset', 'prototype', road)).toBeUndefined();
    expect(sweepValueProblem('preset', 'prototype', ctx('road', 'thesis'))).toBe('preset: presets are bikes for the road model, not thesis');
    expect(sweepValueProblem('strategy', 'rule:mine', road)).toBeUndefined();
    expect(sweepValueProblem('strategy', 'rule:other', road)).toBe('strategy rule:other: no custom rule named "other"');
    expect(sweepValueProblem('strategy', 'warp-drive', road)).toMatch(/warp-drive/);
  });

  it('a setting one of the swept models does not read is refused, naming that model', () => {
    expect(sweepValueProblem('cda_m2', 0.5, ctx('road'))).toBeUndefined();
    expect(sweepValueProblem('cda_m2', 0.5, ctx('road', 'thesis'))).toBe('cda_m2: not read by the thesis model');
  });

  it('a lo:hi range is checked at its ends', () => {
    const { min, max } = table('gear_ratio');
    expect(sweepRangeProblem('gear_ratio', min, max, thesis)).toBeUndefined();
    expect(sweepRangeProblem('gear_ratio', min, 9, thesis)).toBe(`hi (9): gear_ratio: 9 is outside the allowed range ${min} to ${max}`);
    expect(sweepRangeProblem('gear_ratio', 0, 2, thesis)).toMatch(/^lo \(0\): /);
  });

  it('a value refused up front is one the ride refuses, with the same reason', () => {
    for (const [name, value] of [['rider_weight_n', 'abc'], ['rider_weight_n', 1e308], ['gear_ratio', 9], ['drive_mode', 'turbo'], ['rider_mass_kg', 1000]] as const) {
      const spec: SweepSpec = { version: 1, base: { scenario: 'thesis-s3-regen', model: 'thesis' }, sampling: { kind: 'grid', axes: [{ name, values: [value] }] } };
      const outcome = runSweepPoint(core, spec, planSweep(spec)[0], nodeRoads(spec));
      expect(outcome.ok, name).toBe(false);
      expect(outcome.ok ? '' : outcome.error).toBe(sweepValueProblem(name, value, thesis));
    }
  });
});

describe('a whole spec checked before running (the CLI sweep)', () => {
  const ids = LIBRARY_ROUTES.map((r) => r.id);
  const grid = (base: SweepSpec['base'], ...axes: { name: string; values: SweepValue[] }[]): SweepSpec => ({ version: 1, base, sampling: { kind: 'grid', axes } });
  it('names the parameter and the value, against the models the spec rides', () => {
    // No model and no scenario: the road model (as pointRide), whose rider_mass_kg range is the table's.
    const { max } = table('rider_mass_kg');
    expect(sweepSpecProblem(grid({ route: ids[0] }, { name: 'rider_mass_kg', values: [70, 1e308] }), ids)).toBe(
      `rider_mass_kg: value 2 of 2 (1e+308): rider_mass_kg: 1e+308 is outside the allowed range 0 to ${max} kg`,
    );
    // A scenario: the thesis model, which does not read the road model's CdA.
    const onThesis = sweepSpecProblem(grid({ scenario: 'thesis-s3' }, { name: 'cda_m2', values: [0.5] }), ids);
    expect(onThesis).toBe(`cda_m2: ${sweepValuesProblem('cda_m2', [0.5], thesis)}`);
    expect(onThesis).toMatch(/^cda_m2: value 1 of 1 \(0\.5\): /);
    // A model axis: every model it names must ride every value; an unknown model is named.
    expect(sweepSpecProblem(grid({ scenario: 'thesis-s3' }, { name: 'model', values: ['thesis', 'road'] }, { name: 'gear_ratio', values: [1.2, 9] }), ids)).toBe(
      `gear_ratio: ${sweepValuesProblem('gear_ratio', [1.2, 9], ctx('thesis', 'road'))}`,
    );
    expect(sweepSpecProblem(grid({}, { name: 'model', values: ['bogus'] }), ids)).toMatch(/^model: "bogus" is not one of /);
    // Sampled ranges are checked at their ends; fixed axes like grid axes.
    const sampled: SweepSpec = { version: 1, base: { route: ids[0] }, sampling: { kind: 'random', count: 4, seed: 1, ranges: [{ name: 'rider_mass_kg', lo: 50, hi: 1e308 }], fixed: [{ name: 'gear_ratio', values: [2] }] } };
    expect(sweepSpecProblem(sampled, ids)).toBe(`rider_mass_kg: ${sweepRangeProblem('rider_mass_kg', 50, 1e308, road)}`);
    expect(sweepSpecProblem(grid({ route: ids[0] }, { name: 'rider_mass_kg', values: [60, 80] }, { name: 'strategy', values: ['off', 'stops'] }), ids)).toBeUndefined();
  });
});
