/**
 * Free modes in the modes table (eigen.ts): a numerically zero eigenvalue, |λ| ≤ 1e-12 of the
 * largest |λ|, reads λ = 0 with no time constant and no damping ratio, and ζ is
 * computed for the nonzero modes only. The graph: two masses m1, m2 joined by a spring k and a
 * damper c in parallel, nothing to ground. Total momentum is conserved (λ = 0: a free mode); the
 * relative motion is μ·ẍ + c·ẋ + k·x = 0 with μ = m1·m2/(m1 + m2), so λ = (−c ± √(c² − 4μk))/(2μ),
 * ωn = √(k/μ), ζ = c/(2√(kμ)).
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { FREE_MODE_TOL, modes } from '../src/sim/bondgraph/eigen.ts';
import { analyseBondGraph } from '../src/sim/bondgraph/index.ts';
import { namedModes } from '../src/sim/bondgraph/linearise.ts';

const [m1, m2, k, c] = [2, 3, 50, 1.5];
const el = (id: string, type: string, x: number, parameters: Record<string, number> = {}) => ({ id, type, parameters, position: { x, y: 0 } });
const twoMasses = {
  format: 'ebike-bondgraph/1',
  name: 'two masses, a spring and a damper, nothing to ground',
  elements: [el('J1', '1', 0), el('I1', 'I', 0, { inertance: m1 }), el('J0', '0', 1), el('Jrel', '1', 1), el('C1', 'C', 1, { capacitance: 1 / k }), el('R1', 'R', 1, { resistance: c }), el('J2', '1', 2), el('I2', 'I', 2, { inertance: m2 })],
  bonds: [
    { number: 1, from: 'J1', to: 'I1' },
    { number: 2, from: 'J1', to: 'J0' },
    { number: 3, from: 'J0', to: 'J2' },
    { number: 4, from: 'J2', to: 'I2' },
    { number: 5, from: 'J0', to: 'Jrel' },
    { number: 6, from: 'Jrel', to: 'C1' },
    { number: 7, from: 'Jrel', to: 'R1' },
  ],
};

describe('a free mode reads λ = 0, with no time constant and no damping ratio', () => {
  it('two masses joined by a spring and a damper: one free mode, the relative motion as its closed form', () => {
    const a = analyseBondGraph(JSON.stringify(twoMasses), 'two-masses.json');
    const A = a.stateSpace!.A;
    expect(A.length).toBe(3);
    const ms = modes(A);
    const free = ms.filter((m) => m.free);
    expect(free.length).toBe(1);
    expect(free[0].eigenvalue).toEqual({ re: 0, im: 0 });
    expect(free[0].timeConstant_s).toBe(Infinity);
    expect(free[0].naturalFrequency_radps).toBe(0);
    expect(free[0].dampingRatio).toBeNaN();
    const mu = (m1 * m2) / (m1 + m2);
    const pair = ms.filter((m) => !m.free);
    expect(pair.length).toBe(2);
    for (const m of pair) {
      expect(m.eigenvalue.re).toBeCloseTo(-c / (2 * mu), 10);
      expect(Math.abs(m.eigenvalue.im)).toBeCloseTo(Math.sqrt(4 * mu * k - c * c) / (2 * mu), 10);
      expect(m.naturalFrequency_radps).toBeCloseTo(Math.sqrt(k / mu), 10);
      expect(m.dampingRatio).toBeCloseTo(c / (2 * Math.sqrt(k * mu)), 10);
      expect(m.timeConstant_s).toBeCloseTo((2 * mu) / c, 10);
    }
    // The analysis names it the free mode on the same test.
    const named = namedModes(A, a.stateSpace!.states, a.stateSpace!.stateElements, a.graph.elements);
    expect(named.filter((m) => m.neutral).map((m) => m.kind)).toEqual([expect.stringMatching(/free mode \(λ = 0/)]);
  });

  it("figure 4.15's free charge mode (1.7e-18 from round-off) is λ = 0, not ζ = −1; its decaying mode keeps ζ = 1", () => {
    const a = analyseBondGraph(readFileSync(fileURLToPath(new URL('../public/bondgraphs/fig4-15.json', import.meta.url)), 'utf8'), 'fig4-15.json');
    const ms = modes(a.stateSpace!.A);
    const [free, mech] = [ms.find((m) => m.free)!, ms.find((m) => !m.free)!];
    expect(free.eigenvalue).toEqual({ re: 0, im: 0 });
    expect(free.dampingRatio).toBeNaN();
    expect(mech.dampingRatio).toBe(1);
    expect(mech.eigenvalue.re).toBeLessThan(-1e-3);
  });

  it('the tolerance is relative: a slow real mode is kept, round-off of the scale of A is not', () => {
    expect(FREE_MODE_TOL).toBe(1e-12);
    const kept = modes([[-1, 0], [0, -1e-10]]);
    expect(kept.map((m) => m.free)).toEqual([false, false]);
    expect(kept[0].eigenvalue.re).toBe(-1e-10);
    expect(kept[0].timeConstant_s).toBeCloseTo(1e10, 0);
    const tiny = modes([[-1, 0], [0, 1e-13]]);
    expect(tiny.map((m) => m.free)).toEqual([true, false]);
    expect(tiny[0].dampingRatio).toBeNaN();
    // a small matrix is not zero against itself: only its own modes count
    const small = modes([[-1e-12, 0], [0, -2e-12]]);
    expect(small.map((m) => m.free)).toEqual([false, false]);
    expect(small.map((m) => m.dampingRatio)).toEqual([1, 1]);
    // entries far above the modes (a badly scaled A, as a hydraulic line's 3.8e12) do not make them free
    expect(modes([[0, 1e12], [-1e-12, -1]]).map((m) => m.free)).toEqual([false, false]);
    // an unstable real mode keeps ζ = −1 (it grows), which is not a free mode
    expect(modes([[0.5]])[0]).toMatchObject({ free: false, dampingRatio: -1, timeConstant_s: Infinity });
    expect(modes([[0]])[0]).toMatchObject({ free: true, eigenvalue: { re: 0, im: 0 } });
  });
});
