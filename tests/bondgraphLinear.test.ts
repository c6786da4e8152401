/**
 * Linear analysis of the derived graphs against closed forms. Figure 4.11's DC motor (armature LA,
 * RA, torque constant α, shaft J, Rb) has, from Vin to the shaft speed ω = f6 and the current i = f2,
 *
 *     Gω(s) = α / Δ(s),  Gi(s) = (J·s + Rb) / Δ(s),  Δ(s) = (LA·s + RA)(J·s + Rb) + α²,
 *
 * poles at the roots of LA·J·s² + (LA·Rb + RA·J)·s + RA·Rb + α², and a unit-step speed
 * ω(t) = K·(1 + (λ₂·e^{λ₁t} − λ₁·e^{λ₂t})/(λ₁ − λ₂)), K = α/(RA·Rb + α²). The Bode magnitude and
 * phase, the eigenvalues, the step response and the polynomial coefficients are each checked
 * against these, and the linearisation interface against a nonlinear law with a known Jacobian.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { modes } from '../src/sim/bondgraph/eigen.ts';
import { analyseBondGraph } from '../src/sim/bondgraph/index.ts';
import { carriedStorages, linearise, linearModel, namedModes, steadyState, type NonlinearModel } from '../src/sim/bondgraph/linearise.ts';
import { frequencyResponse, logspace, polyAt, stepHorizon, stepResponse, transferFunction } from '../src/sim/bondgraph/transfer.ts';

const root = fileURLToPath(new URL('..', import.meta.url));
const figure = (name: string) => analyseBondGraph(readFileSync(`${root}public/bondgraphs/${name}.json`, 'utf8'), name);

const motor = figure('fig4-11');
const ss = motor.stateSpace!;
const param = (id: string) => Object.values(motor.graph.elements.find((e) => e.id === id)!.parameters)[0];
const LA = param('I2');
const RA = param('R3');
const alpha = param('GY_alpha');
const J = param('I6');
const Rb = motor.graph.elements.find((e) => e.type === 'R' && e.id !== 'R3')!.parameters.resistance;
const out = (name: string) => ss.outputs.indexOf(name);
const vin = ss.inputs.indexOf('e1');

/** Δ(jω) and the two numerators as complex numbers. */
const delta = (w: number): [number, number] => {
  // (LA·jω + RA)(J·jω + Rb) + α² = (RA·Rb − LA·J·ω² + α²) + j·ω·(LA·Rb + RA·J)
  return [RA * Rb - LA * J * w * w + alpha * alpha, w * (LA * Rb + RA * J)];
};
const ratio = (nr: number, ni: number, [dr, di]: [number, number]) => {
  const d = dr * dr + di * di;
  return [(nr * dr + ni * di) / d, (ni * dr - nr * di) / d];
};
const phaseDeg = (re: number, im: number) => (Math.atan2(im, re) * 180) / Math.PI;

describe("figure 4.11's DC motor", () => {
  it('has the outputs the closed forms name', () => {
    expect(ss.states).toEqual(['p2', 'p6']);
    expect(out('f6')).toBeGreaterThanOrEqual(0);
    expect(out('f2')).toBeGreaterThanOrEqual(0);
    expect(vin).toBe(0);
  });

  it('Bode magnitude and phase of ω/Vin and i/Vin match the closed form within 1e-6', () => {
    const omegas = logspace(1e-2, 1e5, 141);
    const speed = frequencyResponse(ss.A, ss.B, ss.C, ss.D, vin, out('f6'), omegas);
    const current = frequencyResponse(ss.A, ss.B, ss.C, ss.D, vin, out('f2'), omegas);
    let worstMag = 0;
    let worstPhase = 0;
    omegas.forEach((w, k) => {
      const [gr, gi] = ratio(alpha, 0, delta(w));
      const [ir, ii] = ratio(Rb, J * w, delta(w));
      worstMag = Math.max(worstMag, Math.abs(speed[k].magnitude / Math.hypot(gr, gi) - 1), Math.abs(current[k].magnitude / Math.hypot(ir, ii) - 1));
      worstPhase = Math.max(worstPhase, Math.abs(speed[k].phase_deg - phaseDeg(gr, gi)), Math.abs(current[k].phase_deg - phaseDeg(ir, ii)));
    });
    expect(worstMag).toBeLessThan(1e-6);
    expect(worstPhase).toBeLessThan(1e-6);
    // The shape itself: DC gain α/(RA·Rb + α²) and −180° at high frequency (two poles, no zero).
    expect(speed[0].magnitude).toBeCloseTo(alpha / (RA * Rb + alpha * alpha), 6);
    expect(speed.at(-1)!.phase_deg).toBeLessThan(-175);
  });

  it('the polynomial transfer function has the closed-form coefficients', () => {
    const tf = transferFunction(ss.A, ss.B, ss.C, ss.D, vin, out('f6'));
    const lead = LA * J;
    const expectRel = (a: number, b: number) => expect(Math.abs(a / b - 1)).toBeLessThan(1e-12);
    expect(tf.denominator.length).toBe(3);
    expectRel(tf.denominator[1], (LA * Rb + RA * J) / lead);
    expectRel(tf.denominator[2], (RA * Rb + alpha * alpha) / lead);
    expect(tf.numerator.length).toBe(1);
    expectRel(tf.numerator[0], alpha / lead);
    // And it evaluates to the frequency response.
    const [nr, ni] = polyAt(tf.numerator, 0, 30);
    const [dr, di] = polyAt(tf.denominator, 0, 30);
    const fr = frequencyResponse(ss.A, ss.B, ss.C, ss.D, vin, out('f6'), [30])[0];
    expectRel(Math.hypot(nr, ni) / Math.hypot(dr, di), fr.magnitude);
  });

  it('eigenvalues are the closed-form poles, named electrical (fast) and mechanical (slow)', () => {
    const a = LA * J;
    const b = LA * Rb + RA * J;
    const c = RA * Rb + alpha * alpha;
    const disc = Math.sqrt(b * b - 4 * a * c);
    const slow = (-b + disc) / (2 * a);
    const fast = (-b - disc) / (2 * a);
    const ms = namedModes(ss.A, ss.states, ss.stateElements, motor.graph.elements);
    expect(ms).toHaveLength(2);
    expect(Math.abs(ms[0].eigenvalue.re / slow - 1)).toBeLessThan(1e-9);
    expect(Math.abs(ms[1].eigenvalue.re / fast - 1)).toBeLessThan(1e-9);
    expect(ms.every((m) => m.eigenvalue.im === 0)).toBe(true);
    expect(ms[0].timeConstant_s).toBeCloseTo(-1 / slow, 9);
    expect(ms[1].kind).toBe('electrical time constant');
    expect(ms[1].state).toMatch(/^p2 /);
    expect(ms[0].kind).toBe('mechanical time constant');
    expect(ms[0].state).toMatch(/^p6 /);
  });

  it('the unit-step speed follows the closed form', () => {
    const a = LA * J;
    const b = LA * Rb + RA * J;
    const c = RA * Rb + alpha * alpha;
    const disc = Math.sqrt(b * b - 4 * a * c);
    const l1 = (-b + disc) / (2 * a);
    const l2 = (-b - disc) / (2 * a);
    const K = alpha / c;
    const tEnd = 5 / -l1;
    const step = stepResponse(ss.A, ss.B, ss.C, ss.D, vin, tEnd, 501);
    const y = step.y[out('f6')];
    let worst = 0;
    step.t_s.forEach((t, k) => {
      const exact = K * (1 + (l2 * Math.exp(l1 * t) - l1 * Math.exp(l2 * t)) / (l1 - l2));
      worst = Math.max(worst, Math.abs(y[k] - exact) / K);
    });
    expect(worst).toBeLessThan(1e-9);
    expect(y.at(-1)! / K).toBeGreaterThan(0.99);
  });
});

describe('figure 4.15', () => {
  it("the slow mode is the bike's mechanical time constant on p3, carrying I7 and I11", () => {
    const a = figure('fig4-15');
    const s = a.stateSpace!;
    const ms = namedModes(s.A, s.states, s.stateElements, a.graph.elements, carriedStorages(a.graph, a.causality));
    const mech = ms.find((m) => m.state.startsWith('p3'))!;
    expect(mech.kind).toBe('mechanical time constant');
    expect(mech.carries).toEqual(['I7', 'I11']);
    // det A = 0: with only the winding resistance between them, the battery and the bike balance at
    // any speed whose back-EMF equals the battery voltage, so one mode is free (λ = 0), the other
    // decays with τ = −1/trace A.
    expect(Math.abs(s.A[0][0] * s.A[1][1] - s.A[0][1] * s.A[1][0])).toBeLessThan(1e-12 * Math.abs(s.A[0][0] * s.A[1][1]));
    const free = ms.find((m) => m !== mech)!;
    expect(free.kind).toMatch(/free mode \(λ = 0/);
    expect(mech.timeConstant_s).toBeCloseTo(-1 / (s.A[0][0] + s.A[1][1]), 6);
    expect(eigSum(ms)).toBeCloseTo(s.A[0][0] + s.A[1][1], 12);
    // The step plot's horizon: the free mode ramps at any length, so 5 mechanical time constants
    // (−5/trace A), not the 10 s kept for graphs where a mode grows or none decays.
    expect(free.neutral).toBe(true);
    expect(mech.neutral).toBe(false);
    const taus = ms.map((m) => m.timeConstant_s);
    expect(stepHorizon(taus, 10, ms.map((m) => m.neutral))).toBeCloseTo(-5 / (s.A[0][0] + s.A[1][1]), 6);
    expect(stepHorizon(taus)).toBe(10);
    expect(stepHorizon([Infinity, 99], 10, [false, false])).toBe(10);
    expect(stepHorizon([Infinity], 10, [true])).toBe(10);
  });
});

const eigSum = (ms: { eigenvalue: { re: number } }[]) => ms.reduce((t, m) => t + m.eigenvalue.re, 0);

describe('linearisation interface', () => {
  it('gives a linear graph back its own A, B, C, D', () => {
    const lin = linearise(linearModel(ss), [0.3, -2], [48, 1]);
    for (const k of ['A', 'B', 'C', 'D'] as const) {
      lin[k].forEach((row, i) => row.forEach((v, j) => expect(Math.abs(v - ss[k][i][j])).toBeLessThanOrEqual(1e-7 * (1 + Math.abs(ss[k][i][j])))));
    }
    expect(lin.kinks).toEqual([]);
  });

  it('linearises quadratic drag about its steady cruise: v* = √(F/c), ∂v̇/∂v = −2c·v*/m', () => {
    const m = 110;
    const c = 0.35;
    const model: NonlinearModel = {
      states: ['p'],
      inputs: ['F'],
      outputs: ['v'],
      rhs: ([p], [F]) => [F - c * (p / m) * Math.abs(p / m)],
      output: ([p]) => [p / m],
    };
    const F = 30;
    const cruise = steadyState(model, [F], [m * 1]);
    expect(cruise.converged).toBe(true);
    const v = Math.sqrt(F / c);
    expect(cruise.x[0] / m).toBeCloseTo(v, 9);
    const lin = linearise(model, cruise.x, [F]);
    expect(lin.A[0][0]).toBeCloseTo((-2 * c * v) / m, 7);
    expect(lin.B[0][0]).toBeCloseTo(1, 9);
    expect(lin.C[0][0]).toBeCloseTo(1 / m, 12);
    expect(Math.abs(lin.rate0[0])).toBeLessThan(1e-9);
    expect(modes(lin.A)[0].timeConstant_s).toBeCloseTo(m / (2 * c * v), 4);
  });

  it('reports a kink (Coulomb friction at rest) instead of a derivative', () => {
    const model: NonlinearModel = {
      states: ['p'],
      inputs: ['F'],
      outputs: ['v'],
      rhs: ([p], [F]) => [F - 5 * Math.sign(p)],
      output: ([p]) => [p],
    };
    expect(linearise(model, [0], [0]).kinks).toEqual(['p']);
    expect(linearise(model, [2], [0]).kinks).toEqual([]);
  });

  it('refuses a NaN at the operating point by name', () => {
    const model: NonlinearModel = { states: ['q'], inputs: [], outputs: ['e'], rhs: ([q]) => [Math.log(q)], output: ([q]) => [q] };
    expect(() => linearise(model, [-1], [])).toThrow(/dx\/dt\[0\] is NaN/);
  });
});
