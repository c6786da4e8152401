/**
 * The sparse derivation on large generated graphs against closed forms. The chain generator's
 * ladder (tests/fixtures/bondgraphs/generateChain.ts) is a mass–damper–spring chain: at the k-th
 * 1-junction ṗ_k = e_in − R_k·p_k/I_k − q_k/C_k with e_in = u (k = 0) or q_{k−1}/C_{k−1}; at the
 * k-th 0-junction q̇_k = p_k/I_k − p_{k+1}/I_{k+1}. A second inertia Ib on the same 1-junction is
 * rigidly coupled: it is in derivative causality and divides that row by 1 + Ib/I_k (the effective
 * inertia, as bt does for figure 4.15). Every entry of A and B is compared, zeros included.
 */
import { describe, expect, it } from 'vitest';
import { assignCausality } from '../src/sim/bondgraph/causality.ts';
import { deriveStateSpace } from '../src/sim/bondgraph/derive.ts';
import { solve } from '../src/sim/bondgraph/linalg.ts';
import { BOND_GRAPH_LIMITS } from '../src/sim/bondgraph/limits.ts';
import { parseBondGraph } from '../src/sim/bondgraph/parse.ts';
import type { BondGraph } from '../src/sim/bondgraph/types.ts';
import { solveSparse } from '../src/sim/bondgraph/sparseSolve.ts';
import { chainGraph } from './fixtures/bondgraphs/generateChain.ts';
import { seeded } from './seeded.ts';

type P = Record<string, number>;

/** A and B of the ladder from the generator's own parameters (independent of the derivation). */
function ladderExpected(doc: ReturnType<typeof chainGraph>) {
  const el = new Map(doc.elements.map((e) => [e.id, e.parameters as P]));
  const cells: { I: string; R: string[]; Ib?: string; C?: string }[] = [];
  for (let k = 0; el.has(`J1_${k}`) || k === 0; k++) {
    if (!el.has(`I_${k}`)) break;
    cells.push({ I: `I_${k}`, R: [`R_${k}`], Ib: el.has(`Ib_${k}`) ? `Ib_${k}` : undefined, C: `C_${k}` });
  }
  const extraR = doc.elements.filter((e) => e.id.startsWith('R_end')).map((e) => e.id);
  cells.push({ I: 'I_end', R: extraR });
  // States in bond order: p of each I, then q of its C, cell by cell.
  const states: string[] = [];
  for (const c of cells) {
    states.push(c.I);
    if (c.C) states.push(c.C);
  }
  const idx = new Map(states.map((s, i) => [s, i]));
  const nS = states.length;
  const A = Array.from({ length: nS }, () => new Array<number>(nS).fill(0));
  const B = Array.from({ length: nS }, () => [0]);
  cells.forEach((c, k) => {
    const i = idx.get(c.I)!;
    const I = el.get(c.I)!.inertance;
    const m = 1 + (c.Ib ? el.get(c.Ib)!.inertance / I : 0);
    const R = c.R.reduce((s, r) => s + el.get(r)!.resistance, 0);
    A[i][i] = -R / I / m;
    if (k === 0) B[i][0] = 1 / m;
    else A[i][idx.get(cells[k - 1].C!)!] = 1 / el.get(cells[k - 1].C!)!.capacitance / m;
    if (c.C) {
      const j = idx.get(c.C)!;
      A[i][j] = -1 / el.get(c.C)!.capacitance / m;
      A[j][i] = 1 / I;
      const next = cells[k + 1];
      A[j][idx.get(next.I)!] = -1 / el.get(next.I)!.inertance;
    }
  });
  return { states, A, B };
}

describe('the sparse derivation on large graphs', () => {
  // 2,000 is over the element limit: the graph is handed to the core directly (the parser would
  // refuse it), to show the derivation itself still holds there.
  for (const [size, rigid] of [[101, 0], [500, 0], [250, 3], [500, 2], [2000, 10]] as const) {
    it(`a ${size}-element ladder${rigid ? ` with a dependent inertia every ${rigid} cells` : ''}: A and B equal the closed form to 1e-12`, () => {
      const doc = chainGraph(size, { rigidEvery: rigid });
      const g: BondGraph = size <= BOND_GRAPH_LIMITS.elements ? parseBondGraph(doc, 'chain.json') : { fileName: 'chain.json', name: doc.name, notes: '', elements: doc.elements as BondGraph['elements'], bonds: doc.bonds };
      const c = assignCausality(g);
      expect(c.conflicts).toEqual([]);
      const ss = deriveStateSpace(g, c);
      const exp = ladderExpected(doc);
      expect(ss.stateElements).toEqual(exp.states);
      expect(c.derivativeCausality.length).toBe(doc.elements.filter((e) => e.id.startsWith('Ib_')).length);
      let worst = 0;
      ss.A.forEach((row, i) => row.forEach((v, j) => (worst = Math.max(worst, Math.abs(v - exp.A[i][j])))));
      ss.B.forEach((row, i) => (worst = Math.max(worst, Math.abs(row[0] - exp.B[i][0]))));
      expect(worst).toBeLessThan(1e-12);
    });
  }

  it('the sparse solver agrees with dense elimination on random sparse systems, and names an undetermined unknown', () => {
    const rnd = seeded(11);
    for (let trial = 0; trial < 40; trial++) {
      const n = 5 + Math.floor(rnd() * 40);
      const dense = Array.from({ length: n }, (_, i) => Array.from({ length: n }, (_, j) => (i === j ? 4 + rnd() : rnd() < 0.15 ? rnd() * 2 - 1 : 0)));
      const rhs = Array.from({ length: n }, () => [rnd() - 0.5, rnd() < 0.5 ? 0 : rnd()]);
      const want = solve(dense, rhs, 2);
      const rows = dense.map((r) => new Map(r.flatMap((v, j) => (v ? [[j, v] as [number, number]] : []))));
      const b = rhs.map((r) => new Map(r.flatMap((v, j) => (v ? [[j, v] as [number, number]] : []))));
      const got = solveSparse(rows, b, n);
      for (let i = 0; i < n; i++) for (let j = 0; j < 2; j++) expect(Math.abs((got[i].get(j) ?? 0) - want[i][j])).toBeLessThan(1e-12);
    }
    // x0 + x1 = 1 twice: rank 1, x1 (or x0) is not determined.
    const rows = [new Map([[0, 1], [1, 1]]), new Map([[0, 1], [1, 1]])];
    expect(() => solveSparse(rows, [new Map([[0, 1]]), new Map([[0, 1]])], 2)).toThrow(/unknown [01] is not determined/);
  });
});
