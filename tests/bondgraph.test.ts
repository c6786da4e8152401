/**
 * The bond-graph slice: causality (SCAP) and the derived state equations against the thesis's
 * Appendix B.2 and textbook models, error reporting for bad graphs, and the CLI's JSON.
 */
import { execFile } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import {
  analyseBondGraph,
  assignCausality,
  BondGraphError,
  deriveStateSpace,
  parseBondGraph,
  type StateSpace,
} from '../src/sim/bondgraph/index.ts';

const root = fileURLToPath(new URL('..', import.meta.url));
const load = (name: string) => readFileSync(`${root}public/bondgraphs/${name}`, 'utf8');
const derive = (name: string) => analyseBondGraph(load(name), name);

/** Every entry within 1e-12 relative of the expected one; expected zeros within 1e-12 of the matrix's scale. */
function expectMatrix(actual: number[][], expected: number[][]): void {
  expect(actual.length).toBe(expected.length);
  const scale = Math.max(...expected.flat().map(Math.abs), 1e-300);
  expected.forEach((row, i) => {
    expect(actual[i].length).toBe(row.length);
    row.forEach((v, j) => {
      const tol = v === 0 ? 1e-12 * scale : 1e-12 * Math.abs(v);
      expect(Math.abs(actual[i][j] - v), `entry [${i}][${j}]: ${actual[i][j]} vs ${v}`).toBeLessThanOrEqual(tol);
    });
  });
}

// Appendix B.2's parameters and matrices, written as the thesis writes them.
const Al = 4.971;
const Re = 20.0853;
const Cb = 864;
const Jr = 0.1194;
const Jf = (0.1014 + 0.101) / 2;
const Rd = 0.3345;
const g = 1.4;
const M = 40.257 * 9.81 + 700;
const bt = 1 + (M * Rd ** 2) / Jr + Jf / Jr;
const A_B2 = [
  [-(Al ** 2 / Re / Jr / bt), Al / Cb / Re / bt],
  [-(Al / Re / Jr), 1 / Cb / Re],
];
const B_B2 = [
  [1 / (g * bt), 1 / bt, Rd / bt, 1 / bt],
  [0, 0, 0, 0],
];
/** B.2's C, rows f7, f16, q16, f1. */
const C_B2 = [
  [Rd / Jr, 0],
  [-Al / Re / Jr, 1 / Re / Cb],
  [0, 1],
  [1 / g / Jr, 0],
];

describe('figure 4.15, the complete bicycle', () => {
  const { causality, stateSpace } = derive('fig4-15.json');
  const ss = stateSpace as StateSpace;

  it('SCAP leaves I7 and I11 in derivative causality and p3, q16 as states, in the §3.4 order', () => {
    expect(causality.derivativeCausality).toEqual(['I7', 'I11']);
    expect(causality.integralStorages).toEqual(['I3', 'C16']);
    expect(ss.states).toEqual(['p3', 'q16']);
    expect(causality.conflicts).toEqual([]);
    expect(causality.algebraicLoops).toEqual([]);
    const kinds = causality.log.map((s) => s.step);
    expect(kinds.lastIndexOf('source')).toBeLessThan(kinds.indexOf('storage-integral'));
    const derivativeSteps = causality.log.filter((s) => s.step === 'storage-derivative');
    expect(derivativeSteps.map((s) => [s.element, s.bond])).toEqual([['I7', 7], ['I11', 11]]);
    for (const s of causality.log) expect(s.explanation.length).toBeGreaterThan(20);
    // Every bond has a stroke, and the strokes are those of figure 4.15: the I's on 3 receive effort, I7/I11 do not.
    const at = new Map(causality.bonds.map((b) => [b.number, b.strokeAt]));
    expect(at.get(3)).toBe('I3');
    expect(at.get(7)).toBe('J_v');
    expect(at.get(11)).toBe('J_front');
    expect(at.get(16)).toBe('J_elec');
    expect(at.get(15)).toBe('R15');
  });

  it('A and B equal Appendix B.2 to 1e-12, with A21 and A22 negated (q̇16 = −f16: bond 16 points out of C)', () => {
    expect(ss.inputs).toEqual(['e1', 'e4', 'e8', 'e12']);
    expect(ss.inputElements).toEqual(['Se1', 'Se4', 'Se8', 'Se12']);
    const A_plant = [A_B2[0], A_B2[1].map((v) => -v)];
    expectMatrix(ss.A, A_plant);
    expectMatrix(ss.B, B_B2);
    // The effective-inertia factor divides only the p3 row, as 4.16 and B.2 do (not both rows, as 4.21 prints).
    expectMatrix(ss.effectiveInertia, [[bt, 0], [0, 1]]);
  });

  it("C equals Appendix B.2's C unchanged (f16 is the bond flow, not q̇16), D = 0", () => {
    expect(ss.outputs).toEqual(['f1', 'f7', 'f16', 'q16']);
    expectMatrix(ss.C, [C_B2[3], C_B2[0], C_B2[1], C_B2[2]]);
    expectMatrix(ss.D, [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0]]);
  });

  it('figure 4.16 (power drawn mechanical → electrical) has the same A and B, and f16 = the charging current', () => {
    const r = derive('fig4-16.json').stateSpace as StateSpace;
    expect(r.states).toEqual(['p3', 'q16']);
    expect(derive('fig4-16.json').causality.derivativeCausality).toEqual(['I7', 'I11']);
    expectMatrix(r.A, ss.A);
    expectMatrix(r.B, ss.B);
    expectMatrix(r.C, [ss.C[0], ss.C[1], ss.C[2].map((v) => -v), ss.C[3]]);
  });
});

describe('textbook graphs', () => {
  it('figure 4.11, DC motor: L·di/dt = Vin − RA·i − α·ω, J·dω/dt = α·i − Rb·ω − TL', () => {
    const { graph, causality, stateSpace } = derive('fig4-11.json');
    const ss = stateSpace as StateSpace;
    const p = (id: string) => graph.elements.find((e) => e.id === id)!.parameters;
    const L = p('I2').inertance;
    const RA = p('R3').resistance;
    const a = p('GY_alpha').modulus;
    const J = p('I6').inertance;
    const b = p('R7').resistance;
    expect(causality.derivativeCausality).toEqual([]);
    expect(ss.states).toEqual(['p2', 'p6']);
    expect(ss.inputs).toEqual(['e1', 'e8']);
    // States p2 = L·i and p6 = J·ω: i = p2/L, ω = p6/J.
    expectMatrix(ss.A, [
      [-RA / L, -a / J],
      [a / L, -b / J],
    ]);
    expectMatrix(ss.B, [
      [1, 0],
      [0, -1],
    ]);
    // Default outputs: source flows (i, ω), then storage flows (i, ω).
    expect(ss.outputs).toEqual(['f1', 'f8', 'f2', 'f6']);
    expectMatrix(ss.C, [[1 / L, 0], [0, 1 / J], [1 / L, 0], [0, 1 / J]]);
  });

  it('figure 4.3, wheel on a slope: (J + M·r²)·ω̇ = τ − r·m·g·sinθ, with I5 dependent', () => {
    const { graph, causality, stateSpace } = derive('fig4-3.json');
    const ss = stateSpace as StateSpace;
    const p = (id: string) => graph.elements.find((e) => e.id === id)!.parameters;
    const J = p('I3').inertance;
    const m = p('I5').inertance;
    const r = p('TF_r').modulus;
    expect(causality.derivativeCausality).toEqual(['I5']);
    expect(ss.states).toEqual(['p3']);
    expect(ss.inputs).toEqual(['e1', 'e6']);
    expectMatrix(ss.A, [[0]]);
    // ṗ3 = J·ω̇ = J·(τ − r·u6)/(J + m·r²).
    expectMatrix(ss.B, [[J / (J + m * r * r), (-r * J) / (J + m * r * r)]]);
  });
});

const at = (x: number) => ({ x, y: 0 });
function graph(elements: [string, string, Record<string, number>?][], bonds: [number, string, string][]) {
  return {
    format: 'ebike-bondgraph/1',
    elements: elements.map(([id, type, parameters], k) => ({ id, type, parameters: parameters ?? {}, position: at(k) })),
    bonds: bonds.map(([number, from, to]) => ({ number, from, to })),
  };
}

describe('causal problems are reported with the element named', () => {
  it('two effort sources on one 0-junction: a causal conflict at that junction', () => {
    const g0 = graph(
      [['SeA', 'Se'], ['SeB', 'Se'], ['J0', '0'], ['R3', 'R', { resistance: 2 }]],
      [[1, 'SeA', 'J0'], [2, 'SeB', 'J0'], [3, 'J0', 'R3']],
    );
    const { causality, stateSpace } = analyseBondGraph(g0, 'conflict.json');
    expect(stateSpace).toBeUndefined();
    expect(causality.conflicts).toHaveLength(1);
    const c = causality.conflicts[0];
    expect(c.element).toBe('J0');
    expect(c.bonds.sort()).toEqual([1, 2]);
    expect(c.explanation).toMatch(/over-constrained/);
    expect(c.explanation).toMatch(/SeA/);
    expect(c.explanation).toMatch(/SeB/);
    expect(causality.log.some((s) => s.step === 'conflict' && s.element === 'J0')).toBe(true);
    const parsed = parseBondGraph(g0, 'conflict.json');
    expect(() => deriveStateSpace(parsed, assignCausality(parsed))).toThrow(/J0/);
  });

  it('R elements around junctions with no storage: an algebraic loop at the R chosen arbitrarily, still solved', () => {
    const g1 = graph(
      [['Se1', 'Se'], ['J1', '1'], ['Ra', 'R', { resistance: 2 }], ['J0', '0'], ['Rb', 'R', { resistance: 3 }], ['Rc', 'R', { resistance: 6 }]],
      [[1, 'Se1', 'J1'], [2, 'J1', 'Ra'], [3, 'J1', 'J0'], [4, 'J0', 'Rb'], [5, 'J0', 'Rc']],
    );
    const { causality, stateSpace } = analyseBondGraph(g1, 'loop.json');
    expect(causality.conflicts).toEqual([]);
    expect(causality.algebraicLoops.map((l) => l.element)).toEqual(['Ra']);
    expect(causality.algebraicLoops[0].explanation).toMatch(/algebraic loop/);
    expect(causality.log.some((s) => s.step === 'resistor' && s.element === 'Ra')).toBe(true);
    // No states; the source current is V / (Ra + Rb‖Rc) = V / 4.
    expect(stateSpace!.states).toEqual([]);
    expectMatrix(stateSpace!.D, [[1 / 4]]);
  });

  it('a storage-free graph with an under-determined junction is a conflict, not a crash', () => {
    const g2 = graph([['Sf1', 'Sf'], ['Sf2', 'Sf'], ['J1', '1']], [[1, 'Sf1', 'J1'], [2, 'Sf2', 'J1']]);
    const { causality } = analyseBondGraph(g2, 'flows.json');
    expect(causality.conflicts.map((c) => c.element)).toEqual(['J1']);
  });
});

describe('bad graph files give BondGraphError naming the element or bond', () => {
  const base = () => JSON.parse(load('fig4-11.json'));
  const cases: [string, (g: ReturnType<typeof base>) => unknown, RegExp][] = [
    ['unknown element type', (g) => { g.elements[2].type = 'Q'; return g; }, /element I2 has unknown type "Q"/],
    ['dangling bond', (g) => { g.bonds[3].to = 'GY_nowhere'; return g; }, /bond 4 is dangling: no element with id GY_nowhere/],
    ['duplicate id', (g) => { g.elements[3].id = 'I2'; return g; }, /duplicate element id I2/],
    ['junction with one bond', (g) => {
      g.elements.push({ id: 'J_lonely', type: '0', parameters: {}, position: at(9) });
      g.elements.push({ id: 'Se9', type: 'Se', parameters: {}, position: at(10) });
      g.bonds.push({ number: 9, from: 'Se9', to: 'J_lonely' });
      return g;
    }, /0-junction J_lonely has 1 bond/],
    ['one-port with two bonds', (g) => { g.bonds.push({ number: 9, from: 'J_w', to: 'I6' }); return g; }, /I element I6 has 2 bonds/],
    ['two-port with one bond', (g) => { g.bonds = g.bonds.filter((b: { number: number }) => b.number !== 5); g.elements = g.elements.filter((e: { id: string }) => e.id !== 'J_w' && !['I6', 'R7', 'Se8'].includes(e.id)); g.bonds = g.bonds.filter((b: { number: number }) => b.number < 5); return g; }, /GY element GY_alpha has 1 bonds/],
    ['duplicate bond number', (g) => { g.bonds[1].number = 1; return g; }, /duplicate bond number 1/],
    ['missing parameter', (g) => { delete g.elements[2].parameters.inertance; return g; }, /element I2 \(I\) needs parameter "inertance"/],
    ['missing position', (g) => { delete g.elements[4].position; return g; }, /element GY_alpha needs "position"/],
  ];
  for (const [what, edit, message] of cases) {
    it(what, () => {
      const g = edit(base());
      expect(() => parseBondGraph(g, 'bad.json')).toThrow(BondGraphError);
      expect(() => parseBondGraph(g, 'bad.json')).toThrow(message);
    });
  }

  it('nothing but BondGraphError, whatever the input', () => {
    const junk: unknown[] = [
      'not json {', 'null', '[]', '3', null, [], {}, { elements: 5, bonds: [] }, { elements: [null], bonds: [] },
      { elements: [{ id: 'a', type: 'Se', position: { x: 0, y: 0 }, parameters: { value: 'x' } }], bonds: [] },
      { elements: [], bonds: [{ number: 1.5, from: 'a', to: 'b' }] }, { elements: [], bonds: [null] },
      { elements: [{ id: 'a', type: 'Se', position: { x: 0, y: 0 } }], bonds: [{ number: 1, from: 'a', to: 'a' }] },
      { ...JSON.parse(load('fig4-15.json')), outputs: ['z3'] }, { ...JSON.parse(load('fig4-15.json')), outputs: ['p16'] },
    ];
    for (const j of junk) {
      let thrown: unknown;
      try {
        analyseBondGraph(j, 'junk.json');
      } catch (e) {
        thrown = e;
      }
      expect(thrown, JSON.stringify(j)).toBeInstanceOf(BondGraphError);
      expect((thrown as Error).message).toMatch(/^junk\.json: /);
    }
  });
});

const dir = mkdtempSync(join(tmpdir(), 'ebike-bondgraph-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

function cli(...args: string[]): Promise<{ code: number; out: string; err: string }> {
  return new Promise((resolve) => {
    execFile('npx', ['tsx', 'src/cli/bondgraph.ts', ...args], { cwd: root, encoding: 'utf8' }, (error, out, err) => {
      resolve({ code: error ? Number(error.code) : 0, out, err });
    });
  });
}

describe.concurrent('bondgraph CLI', () => {
  it('derive fig4-15.json --json prints the documented object', async () => {
    const r = await cli('derive', 'public/bondgraphs/fig4-15.json', '--json');
    expect(r.code).toBe(0);
    const j = JSON.parse(r.out);
    for (const key of ['states', 'derivativeCausality', 'algebraicLoops', 'conflicts', 'log', 'A', 'B', 'C', 'D', 'inputs', 'outputs']) {
      expect(j).toHaveProperty(key);
    }
    expect(j.states).toEqual(['p3', 'q16']);
    expect(j.derivativeCausality).toEqual(['I7', 'I11']);
    expect(j.algebraicLoops).toEqual([]);
    expect(j.conflicts).toEqual([]);
    expect(j.inputs).toEqual(['e1', 'e4', 'e8', 'e12']);
    expect(j.outputs).toEqual(['f1', 'f7', 'f16', 'q16']);
    expect(j.log[0]).toEqual({ step: 'source', bond: 1, element: 'Se1', explanation: expect.any(String) });
    expectMatrix(j.A, [A_B2[0], A_B2[1].map((v) => -v)]);
    expectMatrix(j.B, B_B2);
  });

  it('a bad file: message naming the problem, exit code 2', async () => {
    const r = await cli('derive', 'tests/does-not-exist.json', '--json');
    expect(r.code).toBe(2);
    expect(r.err).toMatch(/does-not-exist\.json: cannot read/);
    const bad = JSON.parse(load('fig4-15.json'));
    bad.bonds[6].to = 'I_seven';
    writeFileSync(join(dir, 'bad.json'), JSON.stringify(bad));
    const b = await cli('derive', join(dir, 'bad.json'), '--json');
    expect(b.code).toBe(2);
    expect(b.err).toMatch(/bond 7 is dangling: no element with id I_seven/);
    expect(b.out).toBe('');
    const u = await cli('derive');
    expect(u.code).toBe(2);
    expect(u.err).toMatch(/usage/);
  });
});
