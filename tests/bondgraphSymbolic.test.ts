/**
 * Symbolic state equations (src/sim/bondgraph/symbolic) against the numeric derivation: with the
 * parameter values substituted, every entry of the symbolic A, B, C, D equals the numeric one to
 * 1e-12 (relative to the entry, or to the matrix's scale for zeros), on the thesis's figures and on
 * seeded random linear graphs; where the symbolic entry is structurally zero the numeric one is
 * zero or round-off that the view's snapping removes. The symbolic entries are checked against
 * hand-derived closed forms for the DC motor (figure 4.11) and figure 4.3's effective inertia.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { all, create } from 'mathjs';
import { describe, expect, it } from 'vitest';
import { analyseBondGraph, type Analysis, type BondGraph } from '../src/sim/bondgraph/index.ts';
import { parameterSymbols } from '../src/sim/bondgraph/symbols.ts';
import { deriveSymbolic, SymbolicLimitError, type SymbolicStateSpace } from '../src/sim/bondgraph/symbolic/stateSpace.ts';
import { symbolicText } from '../src/sim/bondgraph/symbolic/text.ts';
import { symbolicTransfer } from '../src/sim/bondgraph/symbolic/transfer.ts';
import { transferFunction } from '../src/sim/bondgraph/transfer.ts';
import { snapRoundOff, ROUND_OFF_TOLERANCE } from '../src/sim/bondgraph/symbolic/snap.ts';
import { seeded } from './seeded.ts';

const root = fileURLToPath(new URL('..', import.meta.url));
const figure = (name: string) => analyseBondGraph(readFileSync(`${root}public/bondgraphs/${name}.json`, 'utf8'), name);

function symbolicOf(a: Analysis): SymbolicStateSpace {
  return deriveSymbolic(a.graph, a.causality, parameterSymbols(a.graph), a.stateSpace!);
}

/**
 * The symbolic entries with the parameters substituted, evaluated in 64-digit arithmetic so the
 * comparison measures the derivation, not the round-off of evaluating one form in doubles (the
 * expression text is the library's own rendering of trees this project built, never user text).
 */
const big = create(all, { number: 'BigNumber', precision: 64 });
function exactly(node: SymbolicStateSpace['A'][number][number], sym: SymbolicStateSpace): number {
  const scope = Object.fromEntries(Object.entries(sym.scope).map(([k, v]) => [k, big.bignumber(v)]));
  return Number(big.evaluate(node.toString(), scope));
}

/**
 * Each entry within 1e-12 of the numeric one relative to the larger of the entry and its matrix's
 * largest entry (a normwise 1e-12): entrywise is not a fair bar for the numeric side, whose
 * elimination loses digits where an entry is a small difference of large products (random-52's
 * C[5][0] is off by 1.4e-12 of itself, 1e-15 of its matrix).
 */
function expectAgree(sym: SymbolicStateSpace, a: Analysis): void {
  const ss = a.stateSpace!;
  for (const name of ['A', 'B', 'C', 'D'] as const) {
    const num = ss[name];
    const scale = Math.max(0, ...num.flat().map(Math.abs));
    expect(sym[name].length).toBe(num.length);
    sym[name].forEach((row, i) =>
      row.forEach((node, j) => {
        const v = exactly(node, sym);
        const w = num[i][j];
        const err = Math.abs(v - w);
        const ok = err <= 1e-12 * Math.max(Math.abs(w), scale);
        if (!ok) throw new Error(`${a.graph.fileName} ${name}[${i}][${j}]: symbolic ${v} (${node.toString()}) vs numeric ${w}`);
        if (node.type === 'ConstantNode' && Number(node.evaluate()) === 0) expect(Math.abs(w)).toBeLessThanOrEqual(ROUND_OFF_TOLERANCE * Math.max(scale, 1e-300));
      }),
    );
  }
}

describe('symbolic equals numeric on the thesis figures', () => {
  for (const name of ['fig4-15', 'fig4-16', 'fig4-11', 'fig4-3']) {
    it(name, () => {
      const a = figure(name);
      const sym = symbolicOf(a);
      expect(sym.unsimplified).toBe(0);
      expectAgree(sym, a);
    });
  }

  it("the DC motor's symbolic A and B are the textbook ones", () => {
    const sym = symbolicOf(figure('fig4-11'));
    const text = (r: number, c: number, which: 'A' | 'B' = 'A') => symbolicText(sym[which][r][c], sym);
    // ṗ2 = −(RA/LA)·p2 − (α/J)·p6 + Vin; ṗ6 = (α/LA)·p2 − (Rb/J)·p6 − TL.
    expect(text(0, 0)).toBe('-RA / LA');
    expect(text(0, 1)).toBe('-α / J');
    expect(text(1, 0)).toBe('α / LA');
    expect(text(1, 1)).toBe('-Rb / J');
    expect(text(0, 0, 'B')).toBe('1');
    expect(text(1, 1, 'B')).toBe('-1');
  });

  it("figure 4.3's B carries the effective inertia J + r²M of the eliminated body mass", () => {
    const a = figure('fig4-3');
    const sym = symbolicOf(a);
    const [J, r, M] = ['J', 'r', 'M'].map((b) => sym.parameters.find((p) => p.symbol.base === b)!.value);
    // ṗ3 = J/(J + r²M)·τ − r·J/(J + r²M)·Fg (the thesis's §4.2 reduction), whatever form simplify picks.
    const b0 = Number(sym.B[0][0].evaluate(sym.scope));
    expect(b0).toBeCloseTo(J / (J + r * r * M), 14);
    const b1 = Number(sym.B[0][1].evaluate(sym.scope));
    expect(b1).toBeCloseTo((-r * J) / (J + r * r * M), 14);
    // And the symbols are really there: changing M in the scope moves B as the closed form says.
    const M2 = { ...sym.scope, [sym.parameters.find((p) => p.symbol.base === 'M')!.name]: 2 * M };
    expect(Number(sym.B[0][0].evaluate(M2))).toBeCloseTo(J / (J + 2 * r * r * M), 14);
  });
});

/** A seeded chain of junctions with storages, resistors, transformers and gyrators. */
function randomGraph(rand: () => number, k: number): BondGraph {
  const elements: BondGraph['elements'] = [];
  const bonds: BondGraph['bonds'] = [];
  let bondNo = 1;
  const add = (id: string, type: BondGraph['elements'][number]['type'], parameters: Record<string, number> = {}) => {
    elements.push({ id, type, parameters, position: { x: elements.length, y: 0 } });
    return id;
  };
  const bond = (from: string, to: string) => bonds.push({ number: bondNo++, from, to });
  const value = () => 0.05 + 5 * rand();
  let junction = add('J0', rand() < 0.5 ? '1' : '0');
  bond(add('S0', elements[0].type === '1' ? 'Se' : 'Sf'), junction);
  const junctions = 3 + Math.floor(rand() * 3);
  for (let j = 0; j < junctions; j++) {
    const type = elements.find((e) => e.id === junction)!.type;
    const ports = 1 + Math.floor(rand() * 2);
    for (let p = 0; p < ports; p++) {
      const pick = rand();
      const id = `E${j}_${p}`;
      if (pick < 0.45) add(id, type === '1' ? 'I' : 'C', type === '1' ? { inertance: value() } : { capacitance: value() });
      else if (pick < 0.9) add(id, 'R', { resistance: value() });
      else add(id, type === '1' ? 'Se' : 'Sf');
      if (rand() < 0.8 || elements.at(-1)!.type.startsWith('S')) bond(junction, id);
      else bond(id, junction);
    }
    if (j === junctions - 1) break;
    const link = rand();
    const nextType = rand() < 0.5 ? '1' : '0';
    const next = add(`J${j + 1}`, nextType);
    if (link < 0.4) bond(junction, next);
    else {
      const two = add(`T${j}`, link < 0.7 ? 'TF' : 'GY', { modulus: 0.2 + 3 * rand() });
      bond(junction, two);
      bond(two, next);
    }
    junction = next;
  }
  return { fileName: `random-${k}`, name: `random ${k}`, notes: '', elements, bonds };
}

describe('symbolic equals numeric on random linear graphs', () => {
  it('16 seeded graphs with storages in integral and derivative causality', () => {
    const rand = seeded(20261216);
    let checked = 0;
    let withDerivative = 0;
    for (let k = 0; k < 400 && checked < 16; k++) {
      const g = randomGraph(rand, k);
      let a: Analysis;
      try {
        a = analyseBondGraph(g, g.fileName);
      } catch {
        continue; // a random graph the numeric derivation refuses (storage-free loop, …) is not a test case
      }
      if (!a.stateSpace || a.causality.algebraicLoops.length || a.stateSpace.states.length === 0) continue;
      const sym = symbolicOf(a);
      expectAgree(sym, a);
      checked++;
      if (a.causality.derivativeCausality.length) withDerivative++;
    }
    expect(checked).toBe(16);
    expect(withDerivative).toBeGreaterThan(2);
  });
});

describe('symbolic transfer functions', () => {
  it("the DC motor's ω/Vin is α/(LA·J) over s² + (LA·Rb + J·RA)/(LA·J)·s + (RA·Rb + α²)/(LA·J), and equals the numeric one", () => {
    const a = figure('fig4-11');
    const sym = symbolicOf(a);
    const ss = a.stateSpace!;
    const out = ss.outputs.indexOf('f6');
    const tf = symbolicTransfer(sym, 0, out);
    const num = transferFunction(ss.A, ss.B, ss.C, ss.D, 0, out);
    expect(tf.numerator.map((c) => symbolicText(c, sym))).toEqual(['α / J / LA']);
    expect(tf.denominator.map((c) => symbolicText(c, sym))).toEqual(['1', '(LA * Rb + J * RA) / LA / J', '(RA * Rb + α ^ 2) / LA / J']);
    tf.denominator.forEach((c, k) => expect(Math.abs(exactly(c, sym) - num.denominator[k])).toBeLessThanOrEqual(1e-12 * Math.abs(num.denominator[k])));
    tf.numerator.forEach((c, k) => expect(Math.abs(exactly(c, sym) - num.numerator[k])).toBeLessThanOrEqual(1e-12 * Math.abs(num.numerator[k])));
  });
});

describe('refusals', () => {
  it('an algebraic loop is refused with its R named, not looped on', () => {
    const a = analyseBondGraph(readFileSync(`${root}public/bondgraphs/road-all-on.json`, 'utf8'), 'road-all-on');
    expect(a.causality.algebraicLoops.length).toBeGreaterThan(0);
    expect(() => symbolicOf(a)).toThrow(SymbolicLimitError);
    expect(() => symbolicOf(a)).toThrow(new RegExp(`algebraic loop`));
    try {
      symbolicOf(a);
    } catch (e) {
      expect((e as SymbolicLimitError).subject).toBe(a.causality.algebraicLoops[0].element);
    }
  });
});

describe('round-off snapping', () => {
  it('snaps entries below the tolerance of their matrix and leaves small real ones', () => {
    const { matrix, snapped } = snapRoundOff([
      [-0.010024270913090995, 3.6e-15, 2.7867603093849647e-7],
      [2.0728177238650023, 0, -0.00005762460144520656],
    ]);
    expect(matrix[0][1]).toBe(0);
    expect(snapped).toEqual([{ row: 0, col: 1, value: 3.6e-15 }]);
    // 2.79e-7 is 1.3e-7 of the largest entry: physics (the battery's coupling), kept.
    expect(matrix[0][2]).toBe(2.7867603093849647e-7);
    expect(matrix[1][2]).toBe(-0.00005762460144520656);
  });
});
