/**
 * The bond-graph simulator against closed forms: figure 4.11's DC motor step response against its
 * transfer function, the geared motor's (through the M matrix of its derivative storage), a quarter
 * car's normal modes against the analytic natural frequencies, a block with Coulomb friction coming
 * to rest where m·v0²/(2·Fc) says, the orifice's steady flow against its quadratic, modulated
 * elements against their fixed-modulus twins, and the energy ledger closing on every graph.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseBondGraph } from '../src/sim/bondgraph/parse.ts';
import { simulateBondGraph } from '../src/sim/bondgraph/simulate/index.ts';
import { textbookGraph, TEXTBOOK_GRAPHS } from '../src/sim/bondgraph/textbook/index.ts';
import type { BondGraph } from '../src/sim/bondgraph/types.ts';

const shipped = (name: string) => parseBondGraph(readFileSync(fileURLToPath(new URL(`../public/bondgraphs/${name}`, import.meta.url)), 'utf8'), name);
const textbook = (id: string) => parseBondGraph(textbookGraph(id)!.json, `${id}.json`);
const param = (g: BondGraph, id: string, name: string) => g.elements.find((e) => e.id === id)!.parameters[name];
const relErr = (a: number, b: number, scale = Math.abs(b)) => Math.abs(a - b) / scale;

/** ω(t) for a V step at t = 0 into (L s + R)(J s + b) + α² (distinct real poles), and the current. */
function motorStep(L: number, R: number, J: number, b: number, alpha: number, V: number) {
  const a2 = L * J, a1 = L * b + R * J, a0 = R * b + alpha * alpha;
  const disc = Math.sqrt(a1 * a1 - 4 * a2 * a0);
  const s1 = (-a1 + disc) / (2 * a2), s2 = (-a1 - disc) / (2 * a2);
  // Y(s) = N(s)/(a2 (s − s1)(s − s2) s) by residues, N(s) = n1 s + n0
  const step = (n1: number, n0: number) => (t: number) =>
    (V / a2) * (n0 / (s1 * s2) + ((n1 * s1 + n0) * Math.exp(s1 * t)) / (s1 * (s1 - s2)) + ((n1 * s2 + n0) * Math.exp(s2 * t)) / (s2 * (s2 - s1)));
  return { omega: step(0, alpha), current: step(J, b), poles: [s1, s2] };
}

describe('DC motor step responses against the transfer function', () => {
  it('figure 4.11: ω and i after a 12 V step at 0.05 s match (L s + R)(J s + b) + α² to 1e-8', () => {
    const g = shipped('fig4-11.json');
    const L = param(g, 'I2', 'inertance'), R = param(g, 'R3', 'resistance'), J = param(g, 'I6', 'inertance');
    const b = param(g, 'R7', 'resistance'), alpha = param(g, 'GY_alpha', 'modulus');
    const cf = motorStep(L, R, J, b, alpha, 12);
    const sim = simulateBondGraph(g, {
      t_end_s: 3,
      samples: 300,
      sources: { Se1: { kind: 'step', at_s: 0.05, before: 0, after: 12 }, Se8: { kind: 'constant', value: 0 } },
      outputs: ['f6', 'f2'],
    });
    const wFinal = (12 * alpha) / (R * b + alpha * alpha);
    let worst = 0;
    sim.t_s.forEach((t, k) => {
      const w = t < 0.05 ? 0 : cf.omega(t - 0.05);
      const i = t < 0.05 ? 0 : cf.current(t - 0.05);
      worst = Math.max(worst, relErr(sim.outputSeries[0][k], w, wFinal), relErr(sim.outputSeries[1][k], i, 12 / R));
    });
    expect(worst).toBeLessThan(1e-8);
    // 3 s is many mechanical time constants: ω is at its steady value 12·α/(R·b + α²)
    expect(relErr(sim.final.outputs.f6, wFinal)).toBeLessThan(1e-6);
    expect(sim.ledger.residualRel).toBeLessThan(1e-8);
  });

  it('the geared motor: the load inertia in derivative causality reflects as Jm + n²·JL (the M matrix)', () => {
    const g = textbook('dc-motor-gear');
    expect(simulateBondGraph(g, { t_end_s: 0.01 }).states).toEqual(['p2', 'p6']);
    const n = param(g, 'TF_gear', 'modulus');
    const Jeq = param(g, 'I6', 'inertance') + n * n * param(g, 'I10', 'inertance');
    const beq = param(g, 'R7', 'resistance') + n * n * param(g, 'R11', 'resistance');
    const cf = motorStep(param(g, 'I2', 'inertance'), param(g, 'R3', 'resistance'), Jeq, beq, param(g, 'GY_ke', 'modulus'), 12);
    const sim = simulateBondGraph(g, { t_end_s: 1, samples: 200, outputs: ['f6', 'f10'] });
    const wMax = cf.omega(1e3);
    let worst = 0;
    sim.t_s.forEach((t, k) => {
      const w = t < 0.1 ? 0 : cf.omega(t - 0.1);
      worst = Math.max(worst, relErr(sim.outputSeries[0][k], w, wMax), relErr(sim.outputSeries[1][k], n * w, n * wMax));
    });
    expect(worst).toBeLessThan(1e-8);
    expect(sim.ledger.residualRel).toBeLessThan(1e-8);
  });
});

describe('quarter-car natural frequencies', () => {
  const g = textbook('quarter-car');
  const ms = param(g, 'I10', 'inertance'), mu = param(g, 'I4', 'inertance');
  const ks = 1 / param(g, 'C7', 'capacitance'), kt = 1 / param(g, 'C2', 'capacitance');
  // ms·mu·ω⁴ − (ks·mu + (ks + kt)·ms)·ω² + ks·kt = 0
  const a = ms * mu, bq = ks * mu + (ks + kt) * ms, c = ks * kt;
  const d = Math.sqrt(bq * bq - 4 * a * c);
  const modes = [Math.sqrt((bq - d) / (2 * a)), Math.sqrt((bq + d) / (2 * a))];

  it('the analytic frequencies are the body bounce and wheel hop the file states', () => {
    expect(modes[0] / (2 * Math.PI)).toBeCloseTo(1.21328, 4);
    expect(modes[1] / (2 * Math.PI)).toBeCloseTo(11.2927, 3);
  });

  for (const [k, label] of [[0, 'body bounce'], [1, 'wheel hop']] as const) {
    it(`undamped, started in the ${label} mode shape, it oscillates at ω${k + 1} = ${modes[k].toFixed(4)} rad/s`, () => {
      const w = modes[k];
      const zs = 0.01;
      const zu = ((ks - ms * w * w) / ks) * zs; // from −ks·zu + (ks − ms·ω²)·zs = 0
      // q2 = z_road − z_u (tyre compression), q7 = z_u − z_s (suspension stroke)
      const undamped: BondGraph = { ...g, elements: g.elements.map((e) => (e.id === 'R8' ? { ...e, parameters: { resistance: 0 } } : e)) };
      const periods = 6;
      const sim = simulateBondGraph(undamped, {
        t_end_s: (periods * 2 * Math.PI) / w,
        samples: 600,
        initial: { q2: -zu, q7: zu - zs },
        sources: { Sf1: { kind: 'constant', value: 0 } },
        outputs: ['q2', 'q7', 'p10'],
      });
      let worst = 0;
      sim.t_s.forEach((t, j) => {
        worst = Math.max(
          worst,
          relErr(sim.outputSeries[0][j], -zu * Math.cos(w * t), Math.abs(zu)),
          relErr(sim.outputSeries[1][j], (zu - zs) * Math.cos(w * t), Math.abs(zu - zs)),
          relErr(sim.outputSeries[2][j], -ms * w * zs * Math.sin(w * t), ms * w * zs),
        );
      });
      // a frequency off by δ would show as a phase error of 6 periods · 2π · δ
      expect(worst).toBeLessThan(1e-7);
      // no source, no damper: the energy stays (the ledger's storage change is 0 to the tolerance)
      const energy0 = 0.5 * kt * zu * zu + 0.5 * ks * (zu - zs) ** 2;
      expect(Math.abs(sim.ledger.storedTotal_j)).toBeLessThan(1e-7 * energy0);
    });
  }

  it('damped and driven by the road, its ledger closes: road work = damper loss + stored change', () => {
    const sim = simulateBondGraph(g, { t_end_s: 5 });
    expect(sim.ledger.dissipatedTotal_j).toBeGreaterThan(0.1);
    expect(sim.ledger.residualRel).toBeLessThan(1e-8);
  });
});

describe('Coulomb friction', () => {
  it('the sliding block stops at t = m·v0/Fc, x = m·v0²/(2·Fc), decelerating uniformly', () => {
    const g = textbook('coulomb-mass');
    const m = param(g, 'I2', 'inertance'), Fc = param(g, 'R3', 'Fc');
    const v0 = g.simulation!.initial!.p2 / m;
    const tStop = (m * v0) / Fc, xStop = (m * v0 * v0) / (2 * Fc);
    const sim = simulateBondGraph(g, { t_end_s: 1, samples: 1000, outputs: ['f2', 'q2'] });
    expect(relErr(sim.final.outputs.q2, xStop)).toBeLessThan(1e-5);
    expect(Math.abs(sim.final.outputs.f2)).toBeLessThan(1e-6);
    // before the stop, v = v0 − (Fc/m)·t exactly (sat is at its limit)
    sim.t_s.forEach((t, k) => {
      if (t < 0.99 * tStop) expect(Math.abs(sim.outputSeries[0][k] - (v0 - (Fc / m) * t))).toBeLessThan(1e-9);
    });
    const firstAtRest = sim.t_s.find((_, k) => sim.outputSeries[0][k] < 1e-3)!;
    expect(Math.abs(firstAtRest - tStop)).toBeLessThan(2e-3);
    // the friction took all the kinetic energy
    expect(relErr(sim.ledger.dissipated.find((d) => d.id === 'R3')!.energy_j, 0.5 * m * v0 * v0)).toBeLessThan(1e-7);
    expect(sim.ledger.residualRel).toBeLessThan(1e-8);
  });
});

describe('nonlinear and modulated elements', () => {
  it('the hydraulic line settles where the pump pressure = laminar losses + K·Q·|Q| at the orifice', () => {
    const g = textbook('hydraulic-line');
    const K = param(g, 'R11', 'K'), R = param(g, 'R2', 'resistance') + param(g, 'R7', 'resistance'), p = 1e7;
    const Q = (-R + Math.sqrt(R * R + 4 * K * p)) / (2 * K);
    const sim = simulateBondGraph(g, { t_end_s: 4, samples: 400 });
    expect(relErr(sim.final.outputs.f11, Q)).toBeLessThan(1e-6);
    expect(relErr(sim.final.outputs.e10, K * Q * Q)).toBeLessThan(1e-6);
    expect(sim.ledger.residualRel).toBeLessThan(1e-7);
  });

  it('an MTF with a constant law and a GY with a constant law give the fixed-modulus runs', () => {
    for (const [file, id] of [['fig4-15.json', 'MTF_g'], ['fig4-11.json', 'GY_alpha']] as const) {
      const g = shipped(file);
      const n = param(g, id, 'modulus');
      const modulated: BondGraph = { ...g, elements: g.elements.map((e) => (e.id === id ? { ...e, law: `${n}` } : e)) };
      const sources = Object.fromEntries(g.elements.filter((e) => e.type === 'Se').map((e, k) => [e.id, { kind: 'constant' as const, value: k === 0 ? 12 : -0.5 }]));
      const a = simulateBondGraph(g, { t_end_s: 2, sources, initial: file === 'fig4-15.json' ? { q16: 43200 } : {} });
      const b = simulateBondGraph(modulated, { t_end_s: 2, sources, initial: file === 'fig4-15.json' ? { q16: 43200 } : {} });
      for (const s of a.states) expect(relErr(b.final.states[s], a.final.states[s], Math.max(1e-9, Math.abs(a.final.states[s]))), `${file} ${s}`).toBeLessThan(1e-8);
    }
  });

  it('a gear ratio that changes with time (an MTF law of t) conserves power: the ledger closes', () => {
    const g = shipped('fig4-15.json');
    const modulated: BondGraph = { ...g, elements: g.elements.map((e) => (e.id === 'MTF_g' ? { ...e, law: '1.2 + 0.4 * t / 60' } : e)) };
    const sim = simulateBondGraph(modulated, { t_end_s: 60, initial: { q16: 43200 }, sources: { Se1: { kind: 'constant', value: 20 } } });
    expect(sim.ledger.sourcesTotal_j).toBeGreaterThan(100);
    expect(sim.ledger.residualRel).toBeLessThan(1e-8);
    // the pedal speed is the wheel speed over the ratio at the end, 1.6
    expect(relErr(sim.final.outputs.f1 * 1.6, sim.final.flow[sim.bondNumbers.indexOf(3)])).toBeLessThan(1e-9);
  });

  it('a nonlinear spring (a C law) oscillates with its energy kept and a stiffening period', () => {
    const g = parseBondGraph(
      {
        elements: [
          { id: 'J', type: '1', position: { x: 0, y: 0 } },
          { id: 'I1', type: 'I', parameters: { inertance: 1 }, position: { x: 1, y: 0 } },
          { id: 'C2', type: 'C', parameters: { capacitance: 1, k3: 1 }, law: 'q + k3 * q^3', position: { x: 2, y: 0 } },
        ],
        bonds: [{ number: 1, from: 'J', to: 'I1' }, { number: 2, from: 'J', to: 'C2' }],
      },
      'duffing.json',
    );
    const sim = simulateBondGraph(g, { t_end_s: 20, initial: { q2: 1 } });
    expect(sim.states).toEqual(['p1', 'q2']);
    // energy ½p² + ½q² + ¼q⁴ is kept: 0.75 at the start
    const { p1, q2 } = sim.final.states;
    expect(Math.abs(0.5 * p1 * p1 + 0.5 * q2 * q2 + 0.25 * q2 ** 4 - 0.75)).toBeLessThan(1e-8);
    expect(sim.ledger.residualRel).toBeLessThan(1e-8);
  });

  it('every textbook graph and shipped figure runs and its ledger closes', () => {
    for (const t of TEXTBOOK_GRAPHS) {
      const sim = simulateBondGraph(textbook(t.id));
      expect(sim.ledger.residualRel, t.id).toBeLessThan(1e-7);
    }
    for (const file of ['fig4-3.json', 'fig4-11.json', 'fig4-15.json', 'fig4-16.json']) {
      const g = shipped(file);
      const sources = Object.fromEntries(g.elements.filter((e) => e.type === 'Se' || e.type === 'MSe').map((e) => [e.id, { kind: 'sine' as const, amplitude: 3, frequency_hz: 0.5 }]));
      const sim = simulateBondGraph(g, { t_end_s: 5, sources });
      expect(sim.ledger.residualRel, file).toBeLessThan(1e-7);
    }
  });
});
