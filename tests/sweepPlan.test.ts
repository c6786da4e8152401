/** Sweep planning: grids, random and Latin-hypercube samples, shards, and refusals (src/sim/sweep/plan.ts). */
import { describe, expect, it } from 'vitest';
import { MAX_SWEEP_POINTS, planSweep, SweepSpecError, sweepSize } from '../src/sim/sweep/plan.ts';
import type { SweepSpec } from '../src/sim/sweep/types.ts';

const grid = (axes: { name: string; values: (number | string)[] }[]): SweepSpec => ({
  version: 1,
  base: { scenario: 'thesis-s3-regen' },
  sampling: { kind: 'grid', axes },
});

describe('planSweep', () => {
  it('a grid is the product of its axes, first axis slowest, indexed from 0', () => {
    const masses = [50, 70, 90];
    const gears = [1.2, 2.4];
    const strategies = ['off', 'always', 'stops', 'descent'];
    const points = planSweep(grid([{ name: 'rider_mass_kg', values: masses }, { name: 'gear_ratio', values: gears }, { name: 'strategy', values: strategies }]));
    const expected = [];
    for (const m of masses) for (const g of gears) for (const s of strategies) expected.push({ rider_mass_kg: m, gear_ratio: g, strategy: s });
    expect(points.map((p) => p.inputs)).toEqual(expected);
    expect(points.map((p) => p.index)).toEqual(expected.map((_, k) => k));
    // Inputs keep the axes' order (the CSV's and the table's columns).
    expect(Object.keys(points[5].inputs)).toEqual(['rider_mass_kg', 'gear_ratio', 'strategy']);
  });

  it('shards i/n partition the sweep: every point once, with its global index, index ≡ i − 1 (mod n)', () => {
    const spec = grid([{ name: 'rider_mass_kg', values: Array.from({ length: 17 }, (_, k) => 50 + k) }, { name: 'gear_ratio', values: [1.2, 3] }]);
    const whole = planSweep(spec);
    for (const n of [1, 2, 3, 7, 40]) {
      const shards = Array.from({ length: n }, (_, k) => planSweep(spec, { i: k + 1, n }));
      shards.forEach((s, k) => expect(s.every((p) => p.index % n === k)).toBe(true));
      const merged = shards.flat().sort((a, b) => a.index - b.index);
      expect(merged).toEqual(whole);
    }
  });

  it('random samples are uniform in [lo, hi], the same for a seed and different for another', () => {
    const spec = (seed: number): SweepSpec => ({
      version: 1,
      base: { route: 'reconstructed-test-drive-1' },
      sampling: { kind: 'random', count: 400, seed, ranges: [{ name: 'rider_mass_kg', lo: 50, hi: 120 }, { name: 'cda_m2', lo: 0.3, hi: 0.7 }] },
    });
    const a = planSweep(spec(7));
    expect(planSweep(spec(7))).toEqual(a);
    expect(planSweep(spec(8))).not.toEqual(a);
    const m = a.map((p) => p.inputs.rider_mass_kg as number);
    expect(Math.min(...m)).toBeGreaterThanOrEqual(50);
    expect(Math.max(...m)).toBeLessThanOrEqual(120);
    // Mean of 400 uniforms on [50, 120]: 85 ± 3σ/√n = ± 3.0.
    expect(Math.abs(m.reduce((s, x) => s + x, 0) / m.length - 85)).toBeLessThan(3.1);
  });

  it('a Latin hypercube puts exactly one point in each of the count strata of every range', () => {
    const count = 37;
    const ranges = [
      { name: 'rider_mass_kg', lo: 50, hi: 120 },
      { name: 'gear_ratio', lo: 1.2, hi: 4.6 },
      { name: 'cda_m2', lo: 0.3, hi: 0.7 },
    ];
    const points = planSweep({ version: 1, base: { route: 'thesis-s3' }, sampling: { kind: 'lhs', count, seed: 3, ranges } });
    expect(points).toHaveLength(count);
    for (const r of ranges) {
      const strata = points.map((p) => Math.floor((((p.inputs[r.name] as number) - r.lo) / (r.hi - r.lo)) * count)).sort((a, b) => a - b);
      expect(strata).toEqual(Array.from({ length: count }, (_, k) => k));
    }
  });

  it('fixed axes are crossed with a sample, varying fastest, so each sampled bike meets every strategy', () => {
    const points = planSweep({
      version: 1,
      base: { route: 'thesis-s3' },
      sampling: { kind: 'lhs', count: 5, seed: 1, ranges: [{ name: 'rider_mass_kg', lo: 50, hi: 120 }], fixed: [{ name: 'strategy', values: ['off', 'always', 'stops'] }] },
    });
    expect(points).toHaveLength(15);
    for (let k = 0; k < 5; k++) {
      const block = points.slice(3 * k, 3 * k + 3);
      expect(block.map((p) => p.inputs.strategy)).toEqual(['off', 'always', 'stops']);
      expect(new Set(block.map((p) => p.inputs.rider_mass_kg)).size).toBe(1);
    }
  });

  it('refuses what cannot be planned, naming the field', () => {
    const refusal = (spec: unknown, shard?: { i: number; n: number }) => {
      try {
        planSweep(spec as SweepSpec, shard);
      } catch (e) {
        expect(e).toBeInstanceOf(SweepSpecError);
        return { field: (e as SweepSpecError).field, message: (e as Error).message };
      }
      throw new Error('planned');
    };
    expect(refusal(grid([{ name: 'rider_mass', values: [1] }]))).toMatchObject({ field: 'sampling.axes[0].name', message: expect.stringMatching(/"rider_mass" is neither a plant setting/) });
    expect(refusal({ ...grid([]), version: 2 })).toMatchObject({ field: 'version', message: expect.stringMatching(/version: 2 is not a sweep spec version this build reads/) });
    expect(refusal(grid([{ name: 'gear_ratio', values: [] }]))).toMatchObject({ field: 'sampling.axes[0].values' });
    expect(refusal(grid([{ name: 'gear_ratio', values: [NaN] }]))).toMatchObject({ message: expect.stringMatching(/is neither a finite number nor a name/) });
    expect(refusal(grid([{ name: 'gear_ratio', values: [1] }, { name: 'gear_ratio', values: [2] }]))).toMatchObject({ message: expect.stringMatching(/swept twice/) });
    const big = Array.from({ length: 1001 }, (_, k) => k);
    expect(refusal(grid([{ name: 'rider_mass_kg', values: big }, { name: 'gear_ratio', values: big }]))).toMatchObject({ message: expect.stringMatching(/more than 1,000,000 points/) });
    expect(refusal(grid([{ name: 'gear_ratio', values: [1] }]), { i: 0, n: 3 })).toMatchObject({ field: 'shard' });
    expect(refusal(grid([{ name: 'gear_ratio', values: [1] }]), { i: 4, n: 3 })).toMatchObject({ field: 'shard' });
    expect(refusal({ version: 1, base: {}, sampling: { kind: 'lhs', count: 0, seed: 1, ranges: [{ name: 'gear_ratio', lo: 1, hi: 2 }] } })).toMatchObject({ field: 'sampling.count' });
    expect(refusal({ version: 1, base: {}, sampling: { kind: 'random', count: 3, seed: 1, ranges: [{ name: 'gear_ratio', lo: 2, hi: 1 }] } })).toMatchObject({ field: 'sampling.ranges[0]' });
    expect(MAX_SWEEP_POINTS).toBe(1_000_000);
  });

  it('sweepSize counts the points without listing them', () => {
    expect(sweepSize(grid([{ name: 'rider_mass_kg', values: [1, 2, 3] }, { name: 'preset', values: ['a', 'b'] }]))).toBe(6);
  });

  it('sweepSize refuses a count or seed planSweep refuses (the page\'s form asks only the size; a seed of 1.5 once passed it and then stopped the sweep as it started)', () => {
    const sample = (count: number, seed: number): SweepSpec => ({ version: 1, base: {}, sampling: { kind: 'lhs', count, seed, ranges: [{ name: 'gear_ratio', lo: 1.2, hi: 2 }] } });
    for (const [count, seed, field] of [[5, 1.5, 'sampling.seed'], [5, NaN, 'sampling.seed'], [2.5, 1, 'sampling.count'], [0, 1, 'sampling.count']] as const) {
      let size: unknown;
      try {
        size = sweepSize(sample(count, seed));
      } catch (e) {
        size = e;
      }
      expect(size).toBeInstanceOf(SweepSpecError);
      expect(size).toMatchObject({ field });
      expect(() => planSweep(sample(count, seed))).toThrow((size as Error).message);
    }
    expect(sweepSize(sample(5, -7))).toBe(planSweep(sample(5, -7)).length);
  });
});
