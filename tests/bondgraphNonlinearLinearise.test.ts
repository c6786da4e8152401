/**
 * The NonlinearModel of a compiled graph (src/sim/bondgraph/simulate/nonlinearModel.ts) against
 * independent expectations: on figure 4.11's linear DC motor its Jacobian is derive's A, B, C, D; on
 * the hydraulic line the orifice's Jacobian is the hand-derived slope of its law
 *     Q(Δp) = Δp/√(K·s), s = √(Δp² + pt²):  dQ/dΔp = (K·s)^(-1/2)·(1 − Δp²/(2·s²)),
 * and the steady state is the root of Ps = (R2 + R7)·Q(Δp) + Δp (found here by bisection), with
 * p = I·Q in each inertance and q = C·e in each compliance; a Coulomb block (law Fc·sign(f)) at rest
 * reports a kink.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { analyseBondGraph } from '../src/sim/bondgraph/index.ts';
import { balanced, linearise } from '../src/sim/bondgraph/linearise.ts';
import { modes } from '../src/sim/bondgraph/eigen.ts';
import { frequencyResponse, logspace, stepResponse } from '../src/sim/bondgraph/transfer.ts';
import { parseBondGraph } from '../src/sim/bondgraph/parse.ts';
import { assignCausality } from '../src/sim/bondgraph/causality.ts';
import { deriveStateSpace } from '../src/sim/bondgraph/derive.ts';
import { graphNonlinearModel, graphSteadyState, lineariseGraph } from '../src/sim/bondgraph/simulate/nonlinearModel.ts';
import { textbookGraph } from '../src/sim/bondgraph/textbook/index.ts';
import type { BondGraph } from '../src/sim/bondgraph/types.ts';

const root = fileURLToPath(new URL('..', import.meta.url));
const rel = (a: number, b: number) => Math.abs(a - b) / Math.max(Math.abs(a), Math.abs(b), 1e-300);
const textbook = (id: string): BondGraph => parseBondGraph(JSON.parse(JSON.stringify(textbookGraph(id)!.json)), `${id}.json`);
const param = (g: BondGraph, id: string, name: string) => g.elements.find((e) => e.id === id)!.parameters[name];

describe("figure 4.11's DC motor (linear)", () => {
  const a = analyseBondGraph(readFileSync(`${root}public/bondgraphs/fig4-11.json`, 'utf8'), 'fig4-11');
  const ss = a.stateSpace!;
  const model = graphNonlinearModel(a.graph);
  const lin = linearise(model, [0.3, -0.2], [12, 0.5]);

  it('names its states, inputs and outputs', () => {
    expect(model.states).toEqual(ss.states);
    expect(model.inputs).toEqual(['Se1', 'Se8']);
    expect(model.outputs).toContain('e1');
    expect(model.outputs.slice(-2)).toEqual(['p2', 'p6']);
  });

  it("gives derive's A, B, C, D back to 1e-6 relative", () => {
    const inCol = (j: number) => model.inputs.indexOf(ss.inputElements[j]);
    let worst = 0;
    const cmp = (x: number, y: number) => {
      const scale = Math.max(Math.abs(x), Math.abs(y));
      if (scale > 1e-12) worst = Math.max(worst, rel(x, y));
    };
    ss.A.forEach((row, i) => row.forEach((v, j) => cmp(lin.A[i][j], v)));
    ss.B.forEach((row, i) => row.forEach((v, j) => cmp(lin.B[i][inCol(j)], v)));
    ss.outputs.forEach((name, i) => {
      const r = model.outputs.indexOf(name);
      ss.C[i].forEach((v, j) => cmp(lin.C[r][j], v));
      ss.D[i].forEach((v, j) => cmp(lin.D[r][inCol(j)], v));
    });
    expect(worst).toBeLessThan(1e-6);
    expect(lin.A.flat().filter((v) => v !== 0).length).toBe(ss.A.flat().filter((v) => v !== 0).length);
    expect(lin.kinks).toEqual([]);
  });
});

describe('the hydraulic line with its orifice (nonlinear)', () => {
  const g = textbook('hydraulic-line');
  const model = graphNonlinearModel(g, { t0_s: 1 });
  const K = param(g, 'R11', 'K');
  const pt = param(g, 'R11', 'pt');
  const Rtot = param(g, 'R2', 'resistance') + param(g, 'R7', 'resistance');
  const [I3, I8] = [param(g, 'I3', 'inertance'), param(g, 'I8', 'inertance')];
  const [C5, C10] = [param(g, 'C5', 'capacitance'), param(g, 'C10', 'capacitance')];
  const Ps = 1e7;
  const Q = (dp: number) => dp / Math.sqrt(K * Math.sqrt(dp * dp + pt * pt));
  const dQ = (dp: number) => {
    const s = Math.sqrt(dp * dp + pt * pt);
    return (1 - (dp * dp) / (2 * s * s)) / Math.sqrt(K * s);
  };
  let lo = 0;
  let hi = Ps;
  for (let k = 0; k < 200; k++) {
    const mid = (lo + hi) / 2;
    if (Rtot * Q(mid) + mid > Ps) hi = mid;
    else lo = mid;
  }
  const dp = (lo + hi) / 2;
  const q = Q(dp);
  const closed = [I3 * q, C5 * (Ps - param(g, 'R2', 'resistance') * q), I8 * q, C10 * dp];

  it('holds the pump at its stepped value at t0 = 1 s', () => {
    expect(model.inputs).toEqual(['Se1']);
    expect(model.u0).toEqual([Ps]);
  });

  it('finds the closed-form steady state to 1e-9', () => {
    const st = graphSteadyState(g, model);
    expect(st.converged).toBe(true);
    st.x.forEach((v, i) => expect(rel(v, closed[i])).toBeLessThan(1e-9));
    expect(st.held).toEqual([]);
  });

  it("has the orifice law's hand-derived slope in its Jacobian (1e-6)", () => {
    for (const dpAt of [dp, 2e3, -5e5]) {
      const x = [...closed];
      x[3] = C10 * dpAt;
      const lin = linearise(model, x, model.u0);
      const f11 = model.outputs.indexOf('f11');
      // q10 sets Δp = q10/C10, so ∂Q/∂q10 = Q'(Δp)/C10.
      expect(rel(Math.abs(lin.C[f11][3]), dQ(dpAt) / C10)).toBeLessThan(1e-6);
      expect(rel(Math.abs(lin.A[3][3]), dQ(dpAt) / C10)).toBeLessThan(1e-6);
      expect(lin.kinks).toEqual([]);
    }
  });
});

describe('a Coulomb block', () => {
  it('at rest reports a kink in its velocity, not a slope; moving it has none', () => {
    const g = textbook('coulomb-mass');
    g.elements.find((e) => e.id === 'R3')!.law = 'Fc * sign(f)';
    const model = graphNonlinearModel(g);
    const rest = linearise(model, [0], [0]);
    expect(rest.kinks).toContain('p2');
    const moving = linearise(model, [20], [0]);
    expect(moving.kinks).toEqual([]);
    expect(moving.A[0][0]).toBeCloseTo(0, 12);
    expect(moving.rate0[0]).toBeCloseTo(-param(g, 'R3', 'Fc'), 9);
  });
});

describe('lineariseGraph (what the analysis view shows)', () => {
  it("linearises the hydraulic line about its steady state at the run's end, not with the derivation's linear orifice", () => {
    const g = textbook('hydraulic-line');
    const derived = deriveStateSpace(g, assignCausality(g));
    const lin = lineariseGraph(g, derived);
    expect(lin.t0_s).toBe(0.5);
    expect(lin.steady?.converged).toBe(true);
    const [K, pt, C10] = [param(g, 'R11', 'K'), param(g, 'R11', 'pt'), param(g, 'C10', 'capacitance')];
    const dp = lin.x0[3] / C10;
    const s = Math.sqrt(dp * dp + pt * pt);
    const slope = (1 - (dp * dp) / (2 * s * s)) / Math.sqrt(K * s);
    expect(rel(lin.stateSpace.A[3][3], -slope / C10)).toBeLessThan(1e-6);
    // The derivation's orifice is the file's linear 1e11 Pa·s/m³: a different pole.
    expect(rel(derived.A[3][3], lin.stateSpace.A[3][3])).toBeGreaterThan(0.01);
    expect(lin.stateSpace.inputs).toEqual(derived.inputs);
    expect(lin.kinks).toEqual([]);
  });

  it('names the Coulomb kink at rest and refuses an x0 of the wrong length', () => {
    const g = textbook('coulomb-mass');
    g.elements.find((e) => e.id === 'R3')!.law = 'Fc * sign(f)';
    const derived = deriveStateSpace(g, assignCausality(g));
    const lin = lineariseGraph(g, derived);
    expect(lin.x0).toEqual([0]);
    expect(lin.kinks).toContain('p2');
    expect(() => lineariseGraph(g, derived, { x0: [1, 2] })).toThrow(/x0 has 2 values; the graph has 1 states \(p2\)/);
  });
});

describe('balanced (the step plot of a badly scaled linearisation)', () => {
  it("keeps the hydraulic line's frequency response and lets its step response settle to the DC gain", () => {
    const g = textbook('hydraulic-line');
    const ss = lineariseGraph(g, deriveStateSpace(g, assignCausality(g))).stateSpace;
    const out = ss.outputs.indexOf('e10');
    const b = balanced(ss);
    const ws = logspace(1e-2, 1e4, 30);
    const before = frequencyResponse(ss.A, ss.B, ss.C, ss.D, 0, out, ws);
    const after = frequencyResponse(b.A, b.B, b.C, ss.D, 0, out, ws);
    before.forEach((p, k) => expect(rel(after[k].magnitude, p.magnitude)).toBeLessThan(1e-9));
    const dc = before[0].magnitude;
    const sr = stepResponse(b.A, b.B, b.C, ss.D, 0, 20 * Math.max(...modes(ss.A).map((m) => m.timeConstant_s)), 400);
    expect(rel(sr.y[out].at(-1)!, dc)).toBeLessThan(1e-6);
    expect(Math.max(...b.A.flat().map(Math.abs)) / Math.max(...ss.A.flat().map(Math.abs))).toBeLessThan(1e-3);
  });
});
