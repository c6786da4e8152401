/**
 * State equations of a linear bond graph, derived numerically instead of symbolically: every
 * junction, two-port and constitutive law is one row of a linear system in the bond efforts and
 * flows (2 unknowns and 2 equations per bond), solved by dense elimination for given states x,
 * inputs u and the efforts w of the storages in derivative causality. Those dependent storages are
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
 */
import type { Causality } from './causality.ts';
import { BondGraphError } from './errors.ts';
import { identity, maxAbs, multiply, solve, SingularMatrixError, zeros, type Matrix } from './linalg.ts';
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

export function deriveStateSpace(graph: BondGraph, causality: Causality): StateSpace {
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
  const depEls = graph.elements.filter((e) => causality.derivativeCausality.includes(e.id)).sort(byBond);
  const inputEls = graph.elements.filter((e) => ['Se', 'MSe', 'Sf'].includes(e.type)).sort(byBond);
  const stateName = (e: BondElement) => `${e.type === 'I' ? 'p' : 'q'}${bondOf(e).number}`;
  const inputName = (e: BondElement) => `${e.type === 'Sf' ? 'f' : 'e'}${bondOf(e).number}`;
  const states = stateEls.map(stateName);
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
        row(`${el.id}: e${b.number} = u(${el.id})`, [[eI(b), 1]], { u: [[inputEls.indexOf(el), -1]] });
        break;
      }
      case 'Sf': {
        const b = list[0];
        const s = into(el, b);
        row(`${el.id}: f${b.number} = ${s > 0 ? '−' : ''}u(${el.id})`, [[fI(b), -s]], { u: [[inputEls.indexOf(el), -1]] });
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
        const k = stateEls.indexOf(el);
        const value = el.type === 'I' ? p.inertance : p.capacitance;
        if (k >= 0 && el.type === 'I') {
          row(`${el.id}: ${s > 0 ? '' : '−'}f${b.number} = p${b.number}/${fmt(value)}`, [[fI(b), s]], { x: [[k, -1 / value]] });
        } else if (k >= 0) {
          row(`${el.id}: e${b.number} = q${b.number}/${fmt(value)}`, [[eI(b), 1]], { x: [[k, -1 / value]] });
        } else {
          const d = depEls.indexOf(el);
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
  const G = zeros(nv, nv);
  const rhs = zeros(nv, n + m + d);
  rows.forEach((r, i) => {
    for (const [j, c] of r.v) G[i][j] += c;
    for (const [j, c] of r.x) rhs[i][j] -= c;
    for (const [j, c] of r.u) rhs[i][n + j] -= c;
    for (const [j, c] of r.w) rhs[i][n + m + j] -= c;
  });
  let sol: Matrix;
  try {
    sol = solve(G, rhs, n + m + d);
  } catch (e) {
    if (!(e instanceof SingularMatrixError)) throw new BondGraphError(`${where}: ${(e as Error).message}`);
    const b = bonds[Math.floor(e.row / 2)];
    throw new BondGraphError(
      `${where}: the junction and element equations do not determine the bond variables (singular near ${e.row % 2 ? 'f' : 'e'}${b.number}); ` +
        'the graph has a storage-free loop or an undetermined junction',
      `bond ${b.number}`,
    );
  }
  const cols = (from: number, count: number) => sol.map((r) => r.slice(from, from + count));
  const P = cols(0, n);
  const Q = cols(n, m);
  const S = cols(n + m, d);

  // Hv picks each state's derivative from the bond variables; Yv each dependent storage's co-energy variable.
  const Hv = zeros(n, nv);
  stateEls.forEach((el, k) => {
    const b = bondOf(el);
    if (el.type === 'I') Hv[k][eI(b)] = 1;
    else Hv[k][fI(b)] = into(el, b);
  });
  const Yv = zeros(d, nv);
  const K = zeros(d, d);
  depEls.forEach((el, k) => {
    const b = bondOf(el);
    Yv[k][el.type === 'I' ? fI(b) : eI(b)] = 1;
    K[k][k] = into(el, b) * (el.type === 'I' ? el.parameters.inertance : el.parameters.capacitance);
  });
  const tol = 1e-12 * Math.max(1, maxAbs(P), maxAbs(Q), maxAbs(S));
  const YQ = multiply(Yv, Q, m);
  const YS = multiply(Yv, S, d);
  depEls.forEach((el, k) => {
    const j = YQ[k].findIndex((c) => Math.abs(c) > tol);
    if (j >= 0) {
      throw new BondGraphError(
        `${where}: ${el.id} is in derivative causality and driven directly by input ${inputEls[j].id}: its effort needs that ` +
          "input's time derivative, which ẋ = A·x + B·u cannot hold",
        el.id,
      );
    }
    if (YS[k].some((c) => Math.abs(c) > tol)) {
      throw new BondGraphError(
        `${where}: ${el.id} is in derivative causality and its ${el.type === 'I' ? 'flow' : 'effort'} depends on another dependent ` +
          "storage's effort: the elimination would need second derivatives (not supported)",
        el.id,
      );
    }
  });

  const HP = multiply(Hv, P, n);
  const HQ = multiply(Hv, Q, m);
  const W = multiply(K, multiply(Yv, P, n), n); // w = W·ẋ
  const HS = multiply(Hv, S, d);
  const Mmat = identity(n).map((r, i) => r.map((v, j) => v - (d ? multiply([HS[i]], W, n)[0][j] : 0)));
  const A = n ? solve(Mmat, HP, n) : [];
  const B = n ? solve(Mmat, HQ, m) : [];
  const SW = multiply(S, W, n);
  const Cv = P.map((r, i) => r.map((v, j) => v + (n ? multiply([SW[i]], A, n)[0][j] : 0)));
  const Dv = Q.map((r, i) => r.map((v, j) => v + (n ? multiply([SW[i]], B, m)[0][j] : 0)));

  const storageEls = graph.elements.filter((e) => e.type === 'I' || e.type === 'C').sort(byBond);
  const outputs = graph.outputs ?? [...inputEls, ...storageEls].map((e) => `f${bondOf(e).number}`);
  const C: Matrix = [];
  const D: Matrix = [];
  for (const o of outputs) {
    const kind = o[0];
    const num = Number(o.slice(1));
    const b = bonds[bondIndex.get(num)!];
    if (kind === 'e' || kind === 'f') {
      const i = kind === 'e' ? eI(b) : fI(b);
      C.push([...Cv[i]]);
      D.push([...Dv[i]]);
      continue;
    }
    const el = [byId.get(b.from)!, byId.get(b.to)!].find((x) => x.type === (kind === 'p' ? 'I' : 'C'))!;
    const k = stateEls.indexOf(el);
    if (k >= 0) {
      C.push(states.map((_, j) => (j === k ? 1 : 0)));
      D.push(inputs.map(() => 0));
    } else if (el.type === 'I') {
      const f = el.parameters.inertance * into(el, b);
      C.push(Cv[fI(b)].map((c) => c * f));
      D.push(Dv[fI(b)].map((c) => c * f));
    } else {
      C.push(Cv[eI(b)].map((c) => c * el.parameters.capacitance));
      D.push(Dv[eI(b)].map((c) => c * el.parameters.capacitance));
    }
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
