/**
 * The C plant's own step response (src/sim/bondgraph/simulate/plantStep.ts: two thesis-plant runs
 * through the wasm core, differenced and divided by the step) against
 *   - the linear model of the same graph (stepResponse on its A, B, C, D), for every source and
 *     output of figures 4.15 and 4.16, and for an edited figure 4.15 (other Re and M), and
 *   - the closed form of the two-storage circuit the plant is while it moves forward unclamped:
 *     the wheel inertia Jt = Jr + M·r² + Jf seen through α as a capacitor Ceq = Jt/α² in series with
 *     Cb through Re, so with T the step's torque at the wheel, Cs = Cb·Ceq/(Cb + Ceq), τ = Re·Cs:
 *       Δi(t)   = −(T·Cs/(α·Ceq))·(1 − e^(−t/τ))
 *       Δv(t)   = (r/(α·Ceq))·(T·t/α − (T·Cs/(α·Ceq))·(t − τ·(1 − e^(−t/τ))))
 *       Δq16(t) = (T·Cs/(α·Ceq))·(t − τ·(1 − e^(−t/τ)))
 * Tolerance 1e-9 of each curve's peak: the plant integrates at rtol 1e-12, so each run's q16
 * (≈ 43 200 C) carries errors near 1e-12·43 200 ≈ 4e-8 C while the step moves it by tens of C per
 * unit input (1e-9 relative); the speed and current are far better placed. A wrong sign, gain or
 * time constant, or a step posed on the wrong setting, misses by orders of magnitude more.
 * The plant is exactly linear here (constant-torque sources while moving forward, i on one side of
 * the diode), shown by a doubled step giving the same Δy; where a run leaves that regime (the
 * current clamps) the result says when.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseBondGraph } from '../src/sim/bondgraph/parse.ts';
import { analyseGraph } from '../src/sim/bondgraph/viewAnalysis.ts';
import { stepResponse } from '../src/sim/bondgraph/transfer.ts';
import { planPlantStep, plantStepResponse, type PlantStepSetup } from '../src/sim/bondgraph/simulate/plantStep.ts';
import { core } from './helpers.ts';

const text = (name: string) => readFileSync(fileURLToPath(new URL(`../public/bondgraphs/${name}`, import.meta.url)), 'utf8');
const plantGraph = parseBondGraph(text('fig4-15.json'), 'fig4-15.json');
const HORIZON_S = 500; // five mechanical time constants (τ ≈ 99 s)
const SAMPLES = 300;

function analysed(name: string, edit?: (doc: { elements: { id: string; parameters: Record<string, number>; law?: string }[] }) => void) {
  const doc = JSON.parse(text(name));
  edit?.(doc);
  const a = analyseGraph(JSON.stringify(doc), name);
  expect(a.problem).toBeUndefined();
  return a;
}

function setupOf(a: ReturnType<typeof analysed>): PlantStepSetup {
  const plan = planPlantStep(a.graph!, plantGraph, a.stateSpace!.outputs);
  if (!plan.ok) throw new Error(plan.reason);
  return plan;
}

/** Worst |plant − reference| over the run, relative to the reference's peak. */
function worstRel(plant: number[], ref: number[]): number {
  expect(plant.length).toBe(ref.length);
  const peak = Math.max(...ref.map(Math.abs));
  expect(peak).toBeGreaterThan(0);
  return Math.max(...plant.map((v, k) => Math.abs(v - ref[k]))) / peak;
}

function agreesWithLinearModel(a: ReturnType<typeof analysed>): void {
  const setup = setupOf(a);
  const ss = a.stateSpace!;
  expect(ss.inputElements).toEqual(['Se1', 'Se4', 'Se8', 'Se12']);
  for (const [j, element] of ss.inputElements.entries()) {
    const linear = stepResponse(ss.A, ss.B, ss.C, ss.D, j, HORIZON_S, SAMPLES);
    const plant = plantStepResponse(core, setup, element, linear.t_s);
    expect(plant.leftLinear, `${element}: both runs stay forward and unclamped`).toBeUndefined();
    expect(plant.t_s).toEqual(linear.t_s);
    for (const [i, o] of ss.outputs.entries()) expect(worstRel(plant.y[o], linear.y[i]), `${element} → ${o}`).toBeLessThan(1e-9);
  }
}

describe("the C plant's step response on the plant's graphs", () => {
  it('figure 4.15: every source to every output agrees with the linear model (battery cruise)', () => {
    const a = analysed('fig4-15.json');
    expect(setupOf(a).operatingPoint).toContain('thesis-s1-battery-70');
    agreesWithLinearModel(a);
  });

  it('figure 4.16: the same with its charging-current convention (f16 = −i), about a charging cruise', () => {
    const a = analysed('fig4-16.json');
    expect(setupOf(a).operatingPoint).toContain('charging');
    agreesWithLinearModel(a);
  });

  it("an edited figure 4.15's parameters reach the plant (Re 10 Ω, M 900 N, α 3 N·m/A)", () => {
    const a = analysed('fig4-15.json', (doc) => {
      const set = (id: string, k: string, v: number) => (doc.elements.find((e) => e.id === id)!.parameters[k] = v);
      set('R15', 'resistance', 10);
      set('I7', 'inertance', 900);
      set('GY_alpha', 'modulus', 3);
    });
    agreesWithLinearModel(a);
  });

  it("a figure 4.15 that names no outputs: the derivation's defaults (the sources' and storages' flows) are matched too", () => {
    const a = analysed('fig4-15.json', (doc) => delete (doc as { outputs?: string[] }).outputs);
    expect(a.stateSpace!.outputs).toEqual(expect.arrayContaining(['f1', 'f4', 'f8', 'f12', 'f3', 'f7', 'f11', 'f16']));
    agreesWithLinearModel(a);
  });

  it('figure 4.15: pedal torque to speed, current and charge match the closed form', () => {
    const setup = setupOf(analysed('fig4-15.json'));
    const [alpha, Re, Cb, r, Jr, Jf, M, g] = [4.971, 20.0853, 864, 0.3345, 0.1194, 0.1012, 1094.92117, 1.4];
    const Ceq = (Jr + M * r * r + Jf) / (alpha * alpha);
    const Cs = (Cb * Ceq) / (Cb + Ceq);
    const tau = Re * Cs;
    expect(tau).toBeCloseTo(99.19, 1);
    const t_s = Array.from({ length: SAMPLES }, (_, k) => (k * HORIZON_S) / (SAMPLES - 1));
    for (const [element, T] of [['Se1', 1 / g], ['Se4', 1], ['Se8', r], ['Se12', 1]] as const) {
      const k = (T * Cs) / (alpha * Ceq);
      const di = t_s.map((t) => -k * (1 - Math.exp(-t / tau)));
      const dq = t_s.map((t) => k * (t - tau * (1 - Math.exp(-t / tau))));
      const dv = t_s.map((t, n) => (r / (alpha * Ceq)) * ((T * t) / alpha - dq[n]));
      const plant = plantStepResponse(core, setup, element, t_s);
      expect(worstRel(plant.y.f7, dv), `${element} → f7`).toBeLessThan(1e-9);
      expect(worstRel(plant.y.f16, di), `${element} → f16`).toBeLessThan(1e-9);
      expect(worstRel(plant.y.q16, dq), `${element} → q16`).toBeLessThan(1e-9);
    }
  });

  it('is linear in the step: twice the pedal step gives the same Δy per N·m', () => {
    const setup = setupOf(analysed('fig4-15.json'));
    const t_s = Array.from({ length: 101 }, (_, k) => k * 5);
    const once = plantStepResponse(core, setup, 'Se1', t_s);
    const se1 = setup.inputs.get('Se1')!;
    const doubled: PlantStepSetup = { ...setup, inputs: new Map([['Se1', { ...se1, size: 2, settings: { pedal_torque_nm: 2 } }]]) };
    const twice = plantStepResponse(core, doubled, 'Se1', t_s);
    for (const o of ['f1', 'f7', 'f16', 'q16']) expect(worstRel(twice.y[o], once.y[o]), o).toBeLessThan(1e-9);
  });

  it('says when a run leaves the linear regime: a 40 N·m pedal step in battery mode clamps the current', () => {
    const setup = setupOf(analysed('fig4-15.json'));
    const se1 = setup.inputs.get('Se1')!;
    const big: PlantStepSetup = { ...setup, inputs: new Map([['Se1', { ...se1, size: 40, settings: { pedal_torque_nm: 40 } }]]) };
    const t_s = Array.from({ length: 101 }, (_, k) => k * 5);
    const r = plantStepResponse(core, big, 'Se1', t_s);
    expect(r.leftLinear?.why).toContain('clamped');
    // The cruise current i0 = Tf/α falls by 40·(1/g)·Cs/(α·Ceq)·(1 − e^(−t/τ)): it reaches 0 at
    // t = −τ·ln(1 − i0/Δi∞), and the first sample at or after that is reported.
    const [alpha, Re, Cb, r0, Jr, Jf, M, g] = [4.971, 20.0853, 864, 0.3345, 0.1194, 0.1012, 1094.92117, 1.4];
    const Ceq = (Jr + M * r0 * r0 + Jf) / (alpha * alpha);
    const Cs = (Cb * Ceq) / (Cb + Ceq);
    const i0 = (0.2806 + 0.58115 + r0 * M * 0.0045) / alpha;
    const tClamp = -Re * Cs * Math.log(1 - i0 / ((40 / g) * (Cs / (alpha * Ceq))));
    expect(tClamp).toBeGreaterThan(5);
    expect(r.leftLinear!.t_s).toBeGreaterThanOrEqual(tClamp);
    expect(r.leftLinear!.t_s - 5).toBeLessThan(tClamp);
    // The runs go on past it: the stepped run's current is held at 0, so Δi·δ is minus the base
    // run's cruise current, i0 to within the slow drift of the cruise.
    expect(r.t_s).toHaveLength(t_s.length);
    expect(Math.abs(r.y.f16.at(-1)! * 40 + i0) / i0).toBeLessThan(1e-2);
  });
});

describe('graphs with no plant counterpart are refused with the reason', () => {
  it("figure 4.11 (a DC motor) is not the plant's", () => {
    const plan = planPlantStep(analysed('fig4-11.json').graph!, plantGraph);
    expect(plan.ok).toBe(false);
    expect(!plan.ok && plan.reason).toContain("not the plant's");
  });

  it('a TF_inv_r that is not 1/r, a gear ratio outside the plant range, and a nonlinear law are named', () => {
    const reason = (edit: Parameters<typeof analysed>[1]) => {
      const plan = planPlantStep(analysed('fig4-15.json', edit).graph!, plantGraph);
      return plan.ok ? 'accepted' : plan.reason;
    };
    expect(reason((d) => (d.elements.find((e) => e.id === 'TF_inv_r')!.parameters.modulus = 3))).toContain('TF_inv_r');
    expect(reason((d) => (d.elements.find((e) => e.id === 'MTF_g')!.parameters.modulus = 6))).toMatch(/MTF_g.*gear_ratio.*1\.2–4\.6/);
    expect(reason((d) => (d.elements.find((e) => e.id === 'R15')!.law = 'resistance * f + 0.1 * f^3'))).toContain('nonlinear');
  });
});
