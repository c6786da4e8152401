/**
 * The state equations in symbols: ẋ = A(θ)·x + B(θ)·u, y = C(θ)·x + D(θ)·u, each entry a mathjs
 * expression in the parameter symbols θ (Jr, α, R₁₅ …), simplified by mathjs `simplify`.
 *
 * Method (the textbook one, §4.4): follow the causal strokes. Each bond's effort is written by the
 * element at the end without the stroke, its flow by the element at the stroke; substituting the
 * constitutive and junction laws backwards from the states and sources makes every bond variable a
 * linear form over x, u and ẋ. Integral storages give ṗ = e, q̇ = s·f. A storage in derivative
 * causality gives e = s·I·d f/dt (C: f = s·C·de/dt), where f is a form in x only, so d f/dt is the
 * same form over ẋ: the rows become (1 − H)·ẋ = F·x + G·u, solved by symbolic Gauss–Jordan (pivots
 * chosen by their value at the graph's parameters), each entry then put over a common denominator
 * by mathjs `rationalize` (expanded numerator over expanded denominator). M = 1 − H is the numeric derivation's effective
 * inertia. Same conventions as derive.ts: s = +1 when the half-arrow points into the element.
 *
 * Refused (SymbolicLimitError, with the reason; the numeric form still stands): an algebraic loop
 * (the substitution comes back to the variable it started from: the loop's R is named), and graphs
 * over SYMBOLIC_LIMITS, because simplification cost grows faster than the graph. Why these limits:
 * docs/bondgraph.md, "Symbolic equations".
 */
import { ConstantNode, rationalize, SymbolNode, simplify, type MathNode } from 'mathjs';
import type { Causality } from '../causality.ts';
import type { StateSpace } from '../derive.ts';
import { BondGraphError } from '../errors.ts';
import type { MathSymbol } from '../symbols.ts';
import type { Bond, BondElement, BondGraph } from '../types.ts';
import { SYMBOLIC_LIMITS } from './limits.ts';
import { combine, neg, nodeCount, one, over, scaled, term, times, type Coef, type LinearForm } from './linearForm.ts';

export { SYMBOLIC_LIMITS };

export class SymbolicLimitError extends BondGraphError {
  override name = 'SymbolicLimitError';
}

export interface Parameter {
  /** Internal mathjs name (k0, k1 …): never a mathjs constant or function name. */
  name: string;
  element: string;
  symbol: MathSymbol;
  value: number;
}

export interface SymbolicStateSpace {
  states: string[];
  inputs: string[];
  outputs: string[];
  A: MathNode[][];
  B: MathNode[][];
  C: MathNode[][];
  D: MathNode[][];
  parameters: Parameter[];
  /** Internal name → value, the scope to evaluate the entries in. */
  scope: Record<string, number>;
  /** Coefficients left unsimplified because they were over SYMBOLIC_LIMITS.simplifyNodes. */
  unsimplified: number;
}

const ZERO = (): MathNode => new ConstantNode(0);

function paramValue(el: BondElement): number {
  const p = el.parameters;
  return p.inertance ?? p.capacitance ?? p.resistance ?? p.modulus ?? NaN;
}

export function deriveSymbolic(graph: BondGraph, causality: Causality, symbols: Map<string, MathSymbol>, numeric: StateSpace): SymbolicStateSpace {
  const where = graph.fileName;
  if (causality.conflicts.length) throw new BondGraphError(`${where}: causal conflict at ${causality.conflicts[0].element}`, causality.conflicts[0].element);
  if (graph.elements.length > SYMBOLIC_LIMITS.elements) {
    throw new SymbolicLimitError(`${where}: ${graph.elements.length} elements; symbolic equations are written for up to ${SYMBOLIC_LIMITS.elements} elements`);
  }
  if (numeric.states.length > SYMBOLIC_LIMITS.states) {
    throw new SymbolicLimitError(`${where}: ${numeric.states.length} states; symbolic equations are written for up to ${SYMBOLIC_LIMITS.states} states`);
  }
  if (causality.derivativeCausality.length > SYMBOLIC_LIMITS.dependentStorages) {
    throw new SymbolicLimitError(
      `${where}: ${causality.derivativeCausality.length} storages in derivative causality; symbolic elimination is done for up to ${SYMBOLIC_LIMITS.dependentStorages}`,
    );
  }
  const byId = new Map(graph.elements.map((e) => [e.id, e]));
  const bonds = [...graph.bonds].sort((a, b) => a.number - b.number);
  const bondByNumber = new Map(bonds.map((b) => [b.number, b]));
  const bondsOf = new Map<string, Bond[]>(graph.elements.map((e) => [e.id, []]));
  for (const b of bonds) {
    bondsOf.get(b.from)!.push(b);
    if (b.to !== b.from) bondsOf.get(b.to)!.push(b);
  }
  const strokeAt = new Map(causality.bonds.map((b) => [b.number, b.strokeAt]));
  const into = (el: BondElement, b: Bond): 1 | -1 => (b.to === el.id ? 1 : -1);
  const other = (b: Bond, id: string) => (b.from === id ? b.to : b.from);
  const atMe = (el: BondElement, b: Bond) => strokeAt.get(b.number) === el.id;
  const derivative = new Set(causality.derivativeCausality);

  const parameters: Parameter[] = [];
  const paramNode = new Map<string, Coef>();
  for (const el of graph.elements) {
    const s = symbols.get(el.id);
    if (!s) continue;
    const name = `k${parameters.length}`;
    parameters.push({ name, element: el.id, symbol: s, value: paramValue(el) });
    paramNode.set(el.id, new SymbolNode(name));
  }
  const scope = Object.fromEntries(parameters.map((p) => [p.name, p.value]));
  const param = (el: BondElement): Coef => new SymbolNode((paramNode.get(el.id) as SymbolNode).name);
  const stateK = new Map(numeric.stateElements.map((id, k) => [id, k]));
  const inputK = new Map(numeric.inputElements.map((id, k) => [id, k]));

  const memo = new Map<string, LinearForm>();
  const visiting = new Set<string>();

  function variable(kind: 'e' | 'f', b: Bond): LinearForm {
    const key = `${kind}${b.number}`;
    const known = memo.get(key);
    if (known) return known;
    const writer = kind === 'e' ? other(b, strokeAt.get(b.number)!) : strokeAt.get(b.number)!;
    if (visiting.has(key)) {
      const loop = causality.algebraicLoops[0]?.element ?? writer;
      throw new SymbolicLimitError(
        `${where}: ${key} depends on itself through ${loop} (an algebraic loop): its symbolic form needs a simultaneous solve, so only the numeric form is given`,
        loop,
      );
    }
    visiting.add(key);
    const form = written(byId.get(writer)!, kind, b);
    visiting.delete(key);
    memo.set(key, form);
    return form;
  }

  /** The rate form of an x-only form (d/dt of a co-energy variable in derivative causality). */
  function rate(form: LinearForm, el: BondElement): LinearForm {
    const out: LinearForm = new Map();
    for (const [k, c] of form) {
      if (k.startsWith('u:')) {
        throw new BondGraphError(`${where}: ${el.id} is in derivative causality and driven directly by an input: its effort needs that input's time derivative`, el.id);
      }
      if (k.startsWith('dx:')) {
        throw new BondGraphError(`${where}: ${el.id} is in derivative causality and depends on another dependent storage: second derivatives are not supported`, el.id);
      }
      out.set(`dx:${k.slice(2)}`, c);
    }
    return out;
  }

  function written(el: BondElement, kind: 'e' | 'f', b: Bond): LinearForm {
    const list = bondsOf.get(el.id)!;
    const s = into(el, b);
    const wrong = () => new BondGraphError(`${where}: the causal strokes do not let ${el.id} write ${kind}${b.number}`, el.id);
    switch (el.type) {
      case 'Se':
      case 'MSe':
        if (kind !== 'e') throw wrong();
        return term(`u:${inputK.get(el.id)}`);
      case 'Sf':
        if (kind !== 'f') throw wrong();
        return term(`u:${inputK.get(el.id)}`, -s < 0 ? neg(one()) : one());
      case 'I': {
        if (derivative.has(el.id)) {
          if (kind !== 'e') throw wrong();
          return scaled(rate(variable('f', b), el), param(el), s);
        }
        if (kind !== 'f') throw wrong();
        return term(`x:${stateK.get(el.id)}`, s < 0 ? neg(over(one(), param(el))) : over(one(), param(el)));
      }
      case 'C': {
        if (derivative.has(el.id)) {
          if (kind !== 'f') throw wrong();
          return scaled(rate(variable('e', b), el), param(el), s);
        }
        if (kind !== 'e') throw wrong();
        return term(`x:${stateK.get(el.id)}`, over(one(), param(el)));
      }
      case 'R':
        if (atMe(el, b)) {
          if (kind !== 'f') throw wrong();
          return scaled(variable('e', b), over(one(), param(el)), s);
        }
        if (kind !== 'e') throw wrong();
        return scaled(variable('f', b), param(el), s);
      case 'TF':
      case 'MTF':
      case 'GY': {
        const a = list.find((x) => x.to === el.id)!;
        const o = list.find((x) => x.from === el.id)!;
        const n = param(el);
        const inv = over(one(), n);
        const isIn = b === a;
        if (el.type === 'GY') {
          if (kind === 'e') return scaled(variable('f', isIn ? o : a), n);
          return scaled(variable('e', isIn ? o : a), inv);
        }
        if (atMe(el, a)) {
          // Effort in on a: e_o = e_a/n, f_a = f_o/n.
          if (isIn && kind === 'f') return scaled(variable('f', o), inv);
          if (!isIn && kind === 'e') return scaled(variable('e', a), inv);
          throw wrong();
        }
        if (!isIn && kind === 'f') return scaled(variable('f', a), n);
        if (isIn && kind === 'e') return scaled(variable('e', o), n);
        throw wrong();
      }
      case '0':
      case '1': {
        const common: 'e' | 'f' = el.type === '1' ? 'f' : 'e';
        const summed: 'e' | 'f' = el.type === '1' ? 'e' : 'f';
        const setters = list.filter((x) => (el.type === '1' ? !atMe(el, x) : atMe(el, x)));
        if (setters.length !== 1) throw wrong();
        const setter = setters[0];
        if (kind === common) {
          if (b === setter) throw wrong();
          return variable(common, setter);
        }
        if (b !== setter) throw wrong();
        const sk = into(el, setter);
        return combine(list.filter((x) => x !== setter).map((x) => ({ form: variable(summed, x), sign: (-sk * into(el, x)) as 1 | -1 })));
      }
    }
  }

  const n = numeric.states.length;
  const m = numeric.inputs.length;
  // ẋᵢ as forms over x, u, ẋ.
  const rows: LinearForm[] = numeric.stateElements.map((id) => {
    const el = byId.get(id)!;
    const b = bondsOf.get(id)![0];
    return el.type === 'I' ? variable('e', b) : scaled(variable('f', b), one(), into(el, b));
  });
  const xdot = solveRates(rows, n, scope);

  const substituteRates = (form: LinearForm): LinearForm => {
    const parts: { form: LinearForm; factor?: Coef }[] = [];
    const rest: LinearForm = new Map();
    for (const [k, c] of form) {
      if (k.startsWith('dx:')) parts.push({ form: xdot[Number(k.slice(3))], factor: c });
      else rest.set(k, c);
    }
    return parts.length ? combine([{ form: rest }, ...parts]) : rest;
  };

  const outputForms: LinearForm[] = numeric.outputs.map((o) => {
    const kind = o[0];
    const b = bondByNumber.get(Number(o.slice(1)))!;
    if (kind === 'e' || kind === 'f') return substituteRates(variable(kind, b));
    const el = [byId.get(b.from)!, byId.get(b.to)!].find((x) => x.type === (kind === 'p' ? 'I' : 'C'))!;
    const k = stateK.get(el.id);
    if (k !== undefined) return term(`x:${k}`);
    return el.type === 'I' ? substituteRates(scaled(variable('f', b), param(el), into(el, b))) : substituteRates(scaled(variable('e', b), param(el)));
  });

  let unsimplified = 0;
  const entry = (form: LinearForm, key: string): MathNode => {
    const c = form.get(key);
    if (!c) return ZERO();
    if (nodeCount(c) > SYMBOLIC_LIMITS.simplifyNodes) {
      unsimplified++;
      return c;
    }
    return tidy(c);
  };
  const matrix = (forms: LinearForm[], prefix: string, cols: number) => forms.map((f) => Array.from({ length: cols }, (_, j) => entry(f, `${prefix}:${j}`)));
  return {
    states: numeric.states,
    inputs: numeric.inputs,
    outputs: numeric.outputs,
    A: matrix(xdot, 'x', n),
    B: matrix(xdot, 'u', m),
    C: matrix(outputForms, 'x', n),
    D: matrix(outputForms, 'u', m),
    parameters,
    scope,
    unsimplified,
  };
}

/**
 * One entry as a ratio of expanded polynomials in the parameters (mathjs `rationalize`, which
 * also removes the cancellations like 1 − a/(1 + a) that would cost digits when evaluated); if
 * rationalize refuses an expression, mathjs `simplify` instead.
 */
function tidy(c: Coef): MathNode {
  try {
    return rationalize(c);
  } catch {
    return simplify(c);
  }
}

/**
 * Solves ẋᵢ = rowsᵢ(x, u, ẋ) for ẋ: (1 − H)·ẋ = F·x + G·u by Gauss–Jordan on forms. Only the
 * rows and columns H touches are eliminated; pivots are picked by magnitude at the parameter values.
 */
function solveRates(rows: LinearForm[], n: number, scope: Record<string, number>): LinearForm[] {
  const M: (Coef | undefined)[][] = Array.from({ length: n }, (_, i) => Array.from({ length: n }, (_, j) => (i === j ? one() : undefined)));
  const rhs: LinearForm[] = rows.map((r, i) => {
    const rest: LinearForm = new Map();
    for (const [k, c] of r) {
      if (k.startsWith('dx:')) {
        const j = Number(k.slice(3));
        const prev = M[i][j];
        const minus = neg(c);
        M[i][j] = prev ? combine([{ form: term('m', prev) }, { form: term('m', minus) }]).get('m') : minus;
      } else rest.set(k, c);
    }
    return rest;
  });
  const coupled = M.some((r, i) => r.some((c, j) => i !== j && c !== undefined)) || M.some((r, i) => !(r[i] && r[i]!.type === 'ConstantNode'));
  if (!coupled) return rhs;
  const value = (c: Coef | undefined) => (c ? Math.abs(Number(c.evaluate(scope))) : 0);
  const done = new Array<boolean>(n).fill(false);
  const pivotRow: number[] = new Array(n).fill(-1);
  for (let col = 0; col < n; col++) {
    let p = -1;
    for (let r = 0; r < n; r++) if (!done[r] && (p < 0 || value(M[r][col]) > value(M[p][col]))) p = r;
    if (p < 0 || value(M[p][col]) === 0) throw new BondGraphError('the effective inertia M of the dependent storages is singular');
    done[p] = true;
    pivotRow[col] = p;
    const piv = M[p][col]!;
    const inv = over(one(), piv);
    for (let j = 0; j < n; j++) if (M[p][j]) M[p][j] = j === col ? one() : times(inv, M[p][j]!);
    rhs[p] = scaled(rhs[p], inv);
    for (let r = 0; r < n; r++) {
      const f = M[r][col];
      if (r === p || !f) continue;
      for (let j = 0; j < n; j++) {
        if (!M[p][j]) continue;
        const prod = times(f, M[p][j]!);
        M[r][j] = j === col ? undefined : M[r][j] ? combine([{ form: term('m', M[r][j]!) }, { form: term('m', prod), sign: -1 }]).get('m')! : neg(prod);
      }
      rhs[r] = combine([{ form: rhs[r] }, { form: rhs[p], factor: f, sign: -1 }]);
    }
  }
  return pivotRow.map((r) => rhs[r]);
}
