/**
 * State equations of a linear bond graph, derived numerically instead of symbolically: every
 * junction, two-port and constitutive law is one row of a linear system in the bond efforts and
 * flows (2 unknowns and 2 equations per bond), solved by sparse elimination (sparseSolve.ts) for
 * given states x, inputs u and the efforts w of the storages in derivative causality. Those dependent storages are
 * then eliminated the way §4.4 eliminates p7 and p11: their co-energy variable (flow of an I,
 * effort of a C) is a fixed combination of the states, y = Y·x, so their effort is w = K·Y·ẋ, and
 *
 *     ẋ = Hx + Hu·u + Hw·K·Y·ẋ   ⇒   M·ẋ = Hx·x + Hu·u,   M = 1 − Hw·K·Y
 *
 * M is the "effective inertia" factor (bt for figure 4.15's p3 row, 1 for q16). MTF and MSe are
 * taken at their nominal modulus / as inputs, so a modulated graph is linearised at that point.
 *
 * Sign conventions (docs/bondgraph.md): effort is the same at both ends of a bond; the flow into a
 * one-port is s·f with s = +1 when the half-arrow points into it, −1 when out of it. So
 * I: ṗ = e, s·f = p/I;  C: q̇ = s·f, e = q/C;  R: e = R·s·f;  Se: e = u;  Sf: −s·f = u (u is the
 * flow the source delivers). With bond 16 drawn out of C:Cb this gives the plant's q̇16 = −f16.
 *
 * Cost (N bonds, n states, m inputs, d dependent storages, k outputs): the rows O(N); the sparse
 * elimination O(non-zeros) for a graph without algebraic loops (causality makes the system
 * triangular), at worst O(N³) (bounded by the fill limit); M⁻¹ by Woodbury, since HS·W has rank d:
 * O(d³ + d·n²) instead of O(n³); C and D O(k·(n + m)·(1 + d)); the text O(n·(n + m)).
 */
import type { Causality } from './causality.ts';
import { BondGraphError } from './errors.ts';
import { BOND_GRAPH_LIMITS, BondGraphLimitError } from './limits.ts';
import { identity, multiply, solve, SingularMatrixError, type Matrix } from './linalg.ts';
import { SparseFillError, SparseSingularError, solveSparse, type SparseRow } from './sparseSolve.ts';
import type { Bond, BondElement, BondGraph } from './types.ts';

export interface StateSpace {
  /** State names: "p3" (momentum of the I on bond 3), "q16" (displacement of the C on bond 16). */
  states: string[];
  stateElements: string[];
  /** Input names in the order of B's columns: sources sorted by bond number, "e1" for an effort source. */
  inputs: string[];
  inputElements: string[];
  outputs: string[];
  A: Matrix;
  B: Matrix;
  C: Matrix;
  D: Matrix;
  /** M of M·ẋ = H·x + Hu·u, the factor the dependent storages add (identity without them). */
  effectiveInertia: Matrix;
  /** Every equation used, written with bond variables (e7, f7) and parameter values. */
  equations: string[];
  /** ẋ = A x + B u row by row, in words and numbers. */
  stateEquations: string[];
}

interface Row {
  v: Map<number, number>;
  x: Map<number, number>;
  u: Map<number, number>;
  w: Map<number, number>;
}

const fmt = (c: number) => (Number.isInteger(c) ? String(c) : c.toPrecision(6));

function linearText(terms: [number, string][]): string {
  const parts = terms.filter(([c]) => c !== 0).map(([c, n], i) => {
    const sign = c < 0 ? (i === 0 ? '−' : '− ') : i === 0 ? '' : '+ ';
    const mag = Math.abs(c);
    return `${sign}${mag === 1 ? '' : `${fmt(mag)}·`}${n}`;
  });
  return parts.length ? parts.join(' ') : '0';
}

export interface DeriveOptions {
  /** Progress of the long stages, for a worker to report (stage names are for people). */
  onProgress?(stage: string, done: number, total: number): void;
  /** Called between units of work; throws to stop (a budget or a cancel). */
  check?(): void;
  /** Fill bound of the elimination; BOND_GRAPH_LIMITS.eliminationNonzeros unless a test lowers it. */
  maxNonzeros?: number;
}

export function deriveStateSpace(graph: BondGraph, causality: Causality, opt: DeriveOptions = {}): StateSpace {
  const where = graph.fileName;
  if (causality.conflicts.length > 0) {
    const c = causality.conflicts[0];
    throw new BondGraphError(`${where}: cannot derive equations: causal conflict at ${c.element}: ${c.explanation}`, c.element);
  }
  const byId = new Map(graph.elements.map((e) => [e.id, e]));
  const bonds = [...graph.bonds].sort((a, b) => a.number - b.number);
  const bondIndex = new Map(bonds.map((b, k) => [b.number, k]));
  const bondsOf = new Map<string, Bond[]>(graph.elements.map((e) => [e.id, []]));
  for (const b of bonds) {
    bondsOf.get(b.from)!.push(b);
    bondsOf.get(b.to)!.push(b);
  }
  const eI = (b: Bond) => 2 * bondIndex.get(b.number)!;
  const fI = (b: Bond) => 2 * bondIndex.get(b.number)! + 1;
  const into = (el: BondElement, b: Bond) => (b.to === el.id ? 1 : -1);
  const bondOf = (el: BondElement) => bondsOf.get(el.id)![0];
  const byBond = (x: BondElement, y: BondElement) => bondOf(x).number - bondOf(y).number;

  const integral = new Set(causality.integralStorages);
  const stateEls = graph.elements.filter((e) => integral.has(e.id)).sort(byBond);
  const dependent = new Set(causality.derivativeCausality);
  const depEls = graph.elements.filter((e) => dependent.has(e.id)).sort(byBond);
  const inputEls = graph.elements.filter((e) => ['Se', 'MSe', 'Sf'].includes(e.type)).sort(byBond);
  const stateName = (e: BondElement) => `${e.type === 'I' ? 'p' : 'q'}${bondOf(e).number}`;
  const inputName = (e: BondElement) => `${e.type === 'Sf' ? 'f' : 'e'}${bondOf(e).number}`;
  const states = stateEls.map(stateName);
  const stateK = new Map(stateEls.map((e, k) => [e.id, k]));
  const depK = new Map(depEls.map((e, k) => [e.id, k]));
  const inputK = new Map(inputEls.map((e, k) => [e.id, k]));
  const inputs = inputEls.map(inputName);

  const rows: Row[] = [];
  const equations: string[] = [];
  const row = (text: string, v: [number, number][], extra: Partial<Record<'x' | 'u' | 'w', [number, number][]>> = {}) => {
    rows.push({ v: new Map(v), x: new Map(extra.x ?? []), u: new Map(extra.u ?? []), w: new Map(extra.w ?? []) });
    equations.push(text);
  };

  for (const el of graph.elements) {
    const list = bondsOf.get(el.id)!;
    const p = el.parameters;
    switch (el.type) {
      case 'Se':
      case 'MSe': {
        const b = list[0];
        row(`${el.id}: e${b.number} = u(${el.id})`, [[eI(b), 1]], { u: [[inputK.get(el.id)!, -1]] });
        break;
      }
      case 'Sf': {
        const b = list[0];
        const s = into(el, b);
        row(`${el.id}: f${b.number} = ${s > 0 ? '−' : ''}u(${el.id})`, [[fI(b), -s]], { u: [[inputK.get(el.id)!, -1]] });
        break;
      }
      case 'R': {
        const b = list[0];
        const s = into(el, b);
        row(`${el.id}: e${b.number} = ${s > 0 ? '' : '−'}${fmt(p.resistance)}·f${b.number}`, [[eI(b), 1], [fI(b), -s * p.resistance]]);
        break;
      }
      case 'I':
      case 'C': {
        const b = list[0];
        const s = into(el, b);
        const k = stateK.get(el.id) ?? -1;
        const value = el.type === 'I' ? p.inertance : p.capacitance;
        if (k >= 0 && el.type === 'I') {
          row(`${el.id}: ${s > 0 ? '' : '−'}f${b.number} = p${b.number}/${fmt(value)}`, [[fI(b), s]], { x: [[k, -1 / value]] });
        } else if (k >= 0) {
          row(`${el.id}: e${b.number} = q${b.number}/${fmt(value)}`, [[eI(b), 1]], { x: [[k, -1 / value]] });
        } else {
          const d = depK.get(el.id)!;
          if (el.type === 'I') {
            row(`${el.id} (derivative): e${b.number} = ${s > 0 ? '' : '−'}${fmt(value)}·df${b.number}/dt`, [[eI(b), 1]], { w: [[d, -1]] });
          } else {
            row(`${el.id} (derivative): f${b.number} = ${s > 0 ? '' : '−'}${fmt(value)}·de${b.number}/dt`, [[fI(b), 1]], { w: [[d, -1]] });
          }
        }
        break;
      }
      case 'TF':
      case 'MTF': {
        const a = list.find((b) => b.to === el.id)!;
        const b = list.find((x) => x.from === el.id)!;
        const n = p.modulus;
        row(`${el.id}: f${b.number} = ${fmt(n)}·f${a.number}`, [[fI(b), 1], [fI(a), -n]]);
        row(`${el.id}: e${a.number} = ${fmt(n)}·e${b.number}`, [[eI(a), 1], [eI(b), -n]]);
        break;
      }
      case 'GY': {
        const a = list.find((b) => b.to === el.id)!;
        const b = list.find((x) => x.from === el.id)!;
        const n = p.modulus;
        row(`${el.id}: e${b.number} = ${fmt(n)}·f${a.number}`, [[eI(b), 1], [fI(a), -n]]);
        row(`${el.id}: e${a.number} = ${fmt(n)}·f${b.number}`, [[eI(a), 1], [fI(b), -n]]);
        break;
      }
      case '0':
      case '1': {
        const common = el.type === '1' ? fI : eI;
        const summed = el.type === '1' ? eI : fI;
        const c = el.type === '1' ? 'f' : 'e';
        const sv = el.type === '1' ? 'e' : 'f';
        for (const b of list.slice(1)) row(`${el.id}: ${c}${b.number} = ${c}${list[0].number}`, [[common(b), 1], [common(list[0]), -1]]);
        row(
          `${el.id}: ${linearText(list.map((b) => [into(el, b), `${sv}${b.number}`]))} = 0`,
          list.map((b) => [summed(b), into(el, b)]),
        );
        break;
      }
    }
  }

  const nv = 2 * bonds.length;
  const n = stateEls.length;
  const m = inputEls.length;
  const d = depEls.length;
  const G: SparseRow[] = [];
  const rhs: SparseRow[] = [];
  for (const r of rows) {
    G.push(r.v);
    const b = new Map<number, number>();
    for (const [j, c] of r.x) b.set(j, (b.get(j) ?? 0) - c);
    for (const [j, c] of r.u) b.set(n + j, (b.get(n + j) ?? 0) - c);
    for (const [j, c] of r.w) b.set(n + m + j, (b.get(n + m + j) ?? 0) - c);
    rhs.push(b);
  }
  if (G.length !== nv) throw new BondGraphError(`${where}: ${G.length} equations for ${nv} bond variables; the graph is not well formed`);
  let sol: SparseRow[];
  try {
    sol = solveSparse(G, rhs, nv, { onProgress: (done, total) => opt.onProgress?.('elimination', done, total), check: opt.check, maxNonzeros: opt.maxNonzeros });
  } catch (e) {
    if (e instanceof SparseFillError) {
      const max = (opt.maxNonzeros ?? BOND_GRAPH_LIMITS.eliminationNonzeros).toLocaleString('en-US');
      throw new BondGraphLimitError(
        `${where}: the equations couple too many bond variables: the elimination held ${e.nonzeros.toLocaleString('en-US')} non-zeros; the limit is ${max} non-zeros`,
        'eliminationNonzeros',
      );
    }
    if (!(e instanceof SparseSingularError)) throw e;
    const b = bonds[Math.floor(e.unknown / 2)];
    throw new BondGraphError(
      `${where}: the junction and element equations do not determine the bond variables (singular near ${e.unknown % 2 ? 'f' : 'e'}${b.number}); ` +
        'the graph has a storage-free loop or an undetermined junction',
      `bond ${b.number}`,
    );
  }
  opt.onProgress?.('state equations', 0, 1);
  opt.check?.();
  /** The x, u or w part of a bond variable's solution, dense. */
  const part = (v: number, from: number, count: number, sign = 1): number[] => {
    const out = new Array<number>(count).fill(0);
    for (const [j, c] of sol[v]) if (j >= from && j < from + count) out[j - from] = sign * c;
    return out;
  };
  /** The w part, sparse (dependent storages are few and touch few variables). */
  const wPart = (v: number, sign = 1): [number, number][] => {
    const out: [number, number][] = [];
    for (const [j, c] of sol[v]) if (j >= n + m) out.push([j - n - m, sign * c]);
    return out;
  };
  let solMax = 1;
  for (const r of sol) for (const c of r.values()) solMax = Math.max(solMax, Math.abs(c));
  const tol = 1e-12 * solMax;

  // H picks each state's derivative from the bond variables; Y each dependent storage's co-energy variable.
  const hVar = stateEls.map((el) => (el.type === 'I' ? { v: eI(bondOf(el)), s: 1 } : { v: fI(bondOf(el)), s: into(el, bondOf(el)) }));
  const yVar = depEls.map((el) => (el.type === 'I' ? fI(bondOf(el)) : eI(bondOf(el))));
  depEls.forEach((el, k) => {
    for (const [j, c] of sol[yVar[k]]) {
      if (Math.abs(c) <= tol || j < n) continue;
      if (j < n + m) {
        throw new BondGraphError(
          `${where}: ${el.id} is in derivative causality and driven directly by input ${inputEls[j - n].id}: its effort needs that ` +
            "input's time derivative, which ẋ = A·x + B·u cannot hold",
          el.id,
        );
      }
      throw new BondGraphError(
        `${where}: ${el.id} is in derivative causality and its ${el.type === 'I' ? 'flow' : 'effort'} depends on another dependent ` +
          "storage's effort: the elimination would need second derivatives (not supported)",
        el.id,
      );
    }
  });

  const HP = hVar.map(({ v, s }) => part(v, 0, n, s));
  const HQ = hVar.map(({ v, s }) => part(v, n, m, s));
  const HS = hVar.map(({ v, s }) => wPart(v, s));
  const Kd = depEls.map((el) => into(el, bondOf(el)) * (el.type === 'I' ? el.parameters.inertance : el.parameters.capacitance));
  const W = yVar.map((v, k) => part(v, 0, n, Kd[k])); // w = W·ẋ
  // M = 1 − HS·W has rank-d correction, so M⁻¹ = 1 + HS·(1 − W·HS)⁻¹·W (Woodbury): A and B cost a
  // d×d solve and O(d·n²), not an n×n solve; without dependent storages A = HP exactly.
  const Mmat = identity(n);
  HS.forEach((terms, i) => {
    for (const [l, h] of terms) for (let j = 0; j < n; j++) Mmat[i][j] -= h * W[l][j];
  });
  let A: Matrix = HP;
  let B: Matrix = HQ;
  if (d > 0 && n > 0) {
    const Z = identity(d);
    HS.forEach((terms, i) => {
      for (const [c, h] of terms) for (let l = 0; l < d; l++) Z[l][c] -= W[l][i] * h;
    });
    let Y: Matrix, Yb: Matrix;
    try {
      Y = solve(Z, multiply(W, HP, n), n);
      Yb = solve(Z, multiply(W, HQ, m), m);
    } catch (e) {
      if (!(e instanceof SingularMatrixError)) throw e;
      throw new BondGraphError(`${where}: the effective inertia M of the dependent storages is singular: the dependent storages cancel the states' own`, depEls[e.row]?.id);
    }
    A = HP.map((r) => [...r]);
    B = HQ.map((r) => [...r]);
    HS.forEach((terms, i) => {
      for (const [l, h] of terms) {
        for (let j = 0; j < n; j++) A[i][j] += h * Y[l][j];
        for (let j = 0; j < m; j++) B[i][j] += h * Yb[l][j];
      }
    });
  }
  const WA = d ? multiply(W, A, n) : [];
  const WB = d ? multiply(W, B, m) : [];
  /** Bond variable v as rows of C and D: v = (P + S·W·A)·x + (Q + S·W·B)·u. */
  const variableRows = (v: number, f = 1): { c: number[]; dRow: number[] } => {
    const c = part(v, 0, n, f);
    const dRow = part(v, n, m, f);
    for (const [l, s] of wPart(v, f)) {
      for (let j = 0; j < n; j++) c[j] += s * WA[l][j];
      for (let j = 0; j < m; j++) dRow[j] += s * WB[l][j];
    }
    return { c, dRow };
  };
  const stateIndex = new Map(stateEls.map((e, k) => [e.id, k]));

  const storageEls = graph.elements.filter((e) => e.type === 'I' || e.type === 'C').sort(byBond);
  const outputs = graph.outputs ?? [...inputEls, ...storageEls].map((e) => `f${bondOf(e).number}`);
  const C: Matrix = [];
  const D: Matrix = [];
  for (const o of outputs) {
    const kind = o[0];
    const num = Number(o.slice(1));
    const b = bonds[bondIndex.get(num)!];
    let r: { c: number[]; dRow: number[] };
    if (kind === 'e' || kind === 'f') {
      r = variableRows(kind === 'e' ? eI(b) : fI(b));
    } else {
      const el = [byId.get(b.from)!, byId.get(b.to)!].find((x) => x.type === (kind === 'p' ? 'I' : 'C'))!;
      const k = stateIndex.get(el.id);
      if (k !== undefined) r = { c: states.map((_, j) => (j === k ? 1 : 0)), dRow: inputs.map(() => 0) };
      else if (el.type === 'I') r = variableRows(fI(b), el.parameters.inertance * into(el, b));
      else r = variableRows(eI(b), el.parameters.capacitance);
    }
    C.push(r.c);
    D.push(r.dRow);
  }

  const stateEquations = states.map(
    (s, i) => `d${s}/dt = ${linearText([...states.map((x, j): [number, string] => [A[i][j], x]), ...inputs.map((u, j): [number, string] => [B[i][j], u])])}`,
  );
  return {
    states,
    stateElements: stateEls.map((e) => e.id),
    inputs,
    inputElements: inputEls.map((e) => e.id),
    outputs,
    A,
    B,
    C,
    D,
    effectiveInertia: Mmat,
    equations,
    stateEquations,
  };
}
