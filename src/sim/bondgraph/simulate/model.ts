/**
 * A bond graph compiled for simulation: the linear derivation (derive.ts) of a graph in which every
 * nonlinear element has been replaced by sources that its law drives ("pseudo-inputs" z), so that
 *
 *     M·ẋ = H·P·x + H·Q·u + H·Z·z      ⇒   ẋ = A·x + B·[u; z],      v = C·x + D·[u; z]
 *
 * where v holds every bond's effort and flow and z_j = φ_j(t, x, v) is evaluated from the laws in
 * dependency order each time the right-hand side is asked for. The replacement follows the causal
 * strokes of the original graph, so the derivation of the linear skeleton sees the same causality:
 *
 *   R, e = φ(f) (resistance causality: the R receives flow)   → Se on its bond, z = φ(s·f)
 *   R, f = φ(e) with lawOf "e" (the R receives effort)         → Sf, z = −φ(e)   (−s·f = z)
 *   I, flow = φ(p), integral causality                       → Sf, z = −φ(p),   ṗ = e
 *   C, e = φ(q), integral causality                          → Se, z = φ(q),    q̇ = s·f
 *   TF/MTF modulus n(·): receives f_in and e_out             → Se in: e_in = n·e_out; Sf out: f_out = n·f_in
 *                        receives e_in and f_out             → Sf in: f_in = f_out/n; Se out: e_out = e_in/n
 *   GY modulus α(·) (MGY): receives both flows               → Se, Se: e_in = α·f_out, e_out = α·f_in
 *                          receives both efforts             → Sf, Sf: f_in = e_out/α, f_out = e_in/α
 *   Se, MSe, Sf with a law or source signal                  → stay inputs; u is the signal or the law
 *
 * (s = +1 when the half-arrow points into the element, as in derive.ts.) A storage in derivative
 * causality, an algebraic loop (an R whose causality SCAP chose arbitrarily), a causal conflict and
 * laws that depend on each other in a cycle are refused with the element named: each would need an
 * implicit (algebraic) solve at every step that explicit integration cannot give.
 *
 * Cost per right-hand side: O(nnz(A) + nnz(B)) for ẋ, plus O(nnz of the rows a law reads) and the
 * law's own steps per law; `bondValues` (all 2N bond variables) is O(nnz(C) + nnz(D)).
 */
import { evaluateExpression, RuleError, type Expression } from '../../rules/index.ts';
import { assignCausality } from '../causality.ts';
import { deriveStateSpace, type StateSpace } from '../derive.ts';
import { BondGraphError } from '../errors.ts';
import { simulationBlocker } from './blocker.ts';
import type { Bond, BondElement, BondGraph, CausalBond, SourceSignal } from '../types.ts';
import { lawContext, ownNames, parseLaw } from './lawNames.ts';
import { compileSignal, type PlantColumns } from './signals.ts';

/** A refusal or a failure while running, with the element named (`subject`) and the time when it ran. */
export class SimulationError extends BondGraphError {
  override name = 'SimulationError';
  constructor(
    message: string,
    subject?: string,
    readonly t_s?: number,
  ) {
    super(message, subject);
  }
}

/** A sparse row: column indices and coefficients. */
interface SparseVec {
  idx: Int32Array;
  val: Float64Array;
}

function sparse(row: readonly number[], tol: number): SparseVec {
  const idx: number[] = [];
  const val: number[] = [];
  row.forEach((c, j) => {
    if (Math.abs(c) > tol) {
      idx.push(j);
      val.push(c);
    }
  });
  return { idx: Int32Array.from(idx), val: Float64Array.from(val) };
}

function dot(r: SparseVec, x: ArrayLike<number>, off = 0): number {
  let s = 0;
  for (let k = 0; k < r.idx.length; k++) s += r.val[k] * x[off + r.idx[k]];
  return s;
}

/** Where a law's name reads its value. */
type Getter = (t: number, x: Float64Array, u: Float64Array) => number;

/**
 * Where a value comes from, as data (for the exported scripts): time, a state, a constant, or
 * scale × (row `row` of C·x + D·u), the rows being e, f of bond k at 2k, 2k + 1.
 */
export type Ref = { kind: 't' } | { kind: 'state'; index: number } | { kind: 'const'; value: number } | { kind: 'row'; row: number; scale: number };

/** u[col] from the law's value L and the extra variable X. */
export type ColumnMap = 'L' | '-L' | 'L*X' | 'X/L' | '-X/L';

interface LawNode {
  kind: 'law';
  element: string;
  expr: Expression;
  reads: [string, Ref][];
  getters: [string, Getter][];
  value: number;
  deps: Set<number>;
}
interface ColumnNode {
  kind: 'column';
  element: string;
  col: number;
  /** u[col] = map(law value, extra variable) */
  law: number;
  extra?: Getter;
  extraRef?: Ref;
  mapKind: ColumnMap;
  map: (L: number, extra: number) => number;
  deps: Set<number>;
}
type Node = LawNode | ColumnNode;

export interface StorageInfo {
  id: string;
  type: 'I' | 'C';
  bondIndex: number;
  /** 'state' (linear, integral), 'law' (nonlinear state), 'dependent' (derivative causality). */
  role: 'state' | 'law' | 'dependent';
  /** Index in the full state vector for 'state' and 'law'. */
  stateIndex: number;
  /** inertance or capacitance for the linear energy ½p²/I, ½q²/C, ½I·f², ½C·e². */
  value: number;
  /** +1 when the bond points into the storage. */
  s: number;
}

export interface OnePortInfo {
  id: string;
  type: BondElement['type'];
  bondIndex: number;
  s: number;
}

export interface SimModel {
  graph: BondGraph;
  /** State names in the state vector's order: the linear states, then the nonlinear storages'. */
  states: string[];
  stateElements: string[];
  /** Bond numbers in the order of the bond-variable arrays. */
  bondNumbers: number[];
  /** The linear skeleton's derivation (pseudo-inputs are its extra input columns). */
  skeleton: StateSpace;
  storages: StorageInfo[];
  /** Sources (Se, MSe, Sf) and R elements, each with its bond: for the energy ledger. */
  sources: OnePortInfo[];
  resistors: OnePortInfo[];
  /** Times the integrator must step to exactly (input discontinuities). */
  breaks: number[];
  program: SimProgram;
  /** ẋ for the states (the first states.length entries of x). */
  rhs(t: number, x: Float64Array, dx: Float64Array): void;
  /** ẋ and every bond's effort and flow, with the inputs evaluated once (`left`: their left limits at t). */
  evaluate(t: number, x: Float64Array, dx: Float64Array, e: Float64Array, f: Float64Array, left?: boolean): void;
  /** Every bond's effort and flow at (t, x): e[k], f[k] for bondNumbers[k]. */
  bondValues(t: number, x: Float64Array, e: Float64Array, f: Float64Array): void;
}

/** The compiled model as data: what the exported scripts (../export) transcribe. */
export interface SimProgram {
  nLin: number;
  states: string[];
  inputs: string[];
  /** The skeleton's matrices; rows 2k and 2k + 1 of C and D are e and f of bondNumbers[k]. */
  A: number[][];
  B: number[][];
  C: number[][];
  D: number[][];
  signals: { col: number; element: string; signal: SourceSignal }[];
  /** Evaluation order: each law's value, then the input columns it drives. */
  plan: ({ kind: 'law'; node: number; element: string; expr: Expression; reads: [string, Ref][] } | { kind: 'column'; col: number; element: string; law: number; extra?: Ref; map: ColumnMap })[];
  /** ẋ of the nonlinear storages' states (nLin onwards). */
  lawStates: Ref[];
}

export interface CompileOptions {
  plant?: PlantColumns;
  /** Source signals by element id, replacing the file's (the panel's and CLI's choices). */
  sources?: Readonly<Record<string, SourceSignal>>;
}

const into = (el: BondElement, b: Bond) => (b.to === el.id ? 1 : -1);

function columnMap(kind: ColumnMap, id: string): (L: number, X: number) => number {
  const div = (L: number, X: number) => {
    if (L === 0) throw new SimulationError(`${id}'s modulus is 0, and its causality divides by it`, id);
    return X / L;
  };
  switch (kind) {
    case 'L':
      return (L) => L;
    case '-L':
      return (L) => -L;
    case 'L*X':
      return (L, X) => L * X;
    case 'X/L':
      return div;
    default:
      return (L, X) => -div(L, X);
  }
}

export function compileModel(graph: BondGraph, opt: CompileOptions = {}): SimModel {
  const where = graph.fileName;
  const causality = assignCausality(graph);
  const blocker = simulationBlocker(where, causality);
  if (blocker) throw new SimulationError(blocker.message, blocker.subject);
  const byId = new Map(graph.elements.map((e) => [e.id, e]));
  const bondsSorted = [...graph.bonds].sort((a, b) => a.number - b.number);
  const bondIndex = new Map(bondsSorted.map((b, k) => [b.number, k]));
  const bondsOf = new Map<string, Bond[]>(graph.elements.map((e) => [e.id, []]));
  for (const b of bondsSorted) {
    bondsOf.get(b.from)!.push(b);
    bondsOf.get(b.to)!.push(b);
  }
  const strokeAt = new Map(causality.bonds.map((b: CausalBond) => [b.number, b.strokeAt]));
  const dependent = new Set(causality.derivativeCausality);
  const ctx = lawContext(graph.elements, graph.bonds);

  // 1. The linear skeleton: law elements replaced by pseudo-sources on the same bonds.
  const skelElements: BondElement[] = [];
  const skelBonds = bondsSorted.map((b) => ({ ...b }));
  const skelBond = new Map(skelBonds.map((b) => [b.number, b]));
  /** Pseudo-source id → what drives it. */
  type Pseudo = { element: BondElement; role: 'one' | 'in' | 'out'; extra?: { kind: 'e' | 'f'; bond: number }; mapKind: ColumnMap };
  const pseudo = new Map<string, Pseudo>();
  const lawStorages: BondElement[] = [];
  const pos = (el: BondElement) => ({ ...el.position });
  for (const el of graph.elements) {
    if (el.law === undefined || el.type === 'Se' || el.type === 'MSe' || el.type === 'Sf') {
      skelElements.push(el);
      continue;
    }
    const list = bondsOf.get(el.id)!;
    if (el.type === 'R' || el.type === 'I' || el.type === 'C') {
      const b = list[0];
      const receivesEffort = strokeAt.get(b.number) === el.id;
      if (el.type === 'R') {
        const lawOf = el.lawOf ?? 'f';
        if ((lawOf === 'f') === receivesEffort) {
          throw new SimulationError(
            lawOf === 'f'
              ? `${where}: ${el.id}'s law gives its effort from its flow, but causality makes ${el.id} receive effort (conductance causality): write the law as its flow from e, with "lawOf": "e"`
              : `${where}: ${el.id}'s law gives its flow from its effort, but causality makes ${el.id} receive flow (resistance causality): write the law as its effort from f`,
            el.id,
          );
        }
        skelElements.push({ id: el.id, type: lawOf === 'f' ? 'Se' : 'Sf', parameters: {}, position: pos(el) });
        pseudo.set(el.id, { element: el, role: 'one', mapKind: lawOf === 'f' ? 'L' : '-L' });
      } else {
        if (dependent.has(el.id)) {
          throw new SimulationError(`${where}: ${el.id} has a nonlinear law but is in derivative causality: its state is not independent, and a nonlinear dependent storage is not supported`, el.id);
        }
        lawStorages.push(el);
        skelElements.push({ id: el.id, type: el.type === 'I' ? 'Sf' : 'Se', parameters: {}, position: pos(el) });
        pseudo.set(el.id, { element: el, role: 'one', mapKind: el.type === 'I' ? '-L' : 'L' });
      }
      continue;
    }
    // Two-ports: TF, MTF, GY with a modulus law.
    const a = list.find((b) => b.to === el.id)!;
    const b = list.find((x) => x.from === el.id)!;
    const inId = `${el.id}:in`;
    const outId = `${el.id}:out`;
    skelBond.get(a.number)!.to = inId;
    skelBond.get(b.number)!.from = outId;
    const atIn = strokeAt.get(a.number) === el.id;
    const atOut = strokeAt.get(b.number) === el.id;
    if (el.type === 'GY') {
      if (!atIn && !atOut) {
        skelElements.push({ id: inId, type: 'Se', parameters: {}, position: pos(el) }, { id: outId, type: 'Se', parameters: {}, position: pos(el) });
        pseudo.set(inId, { element: el, role: 'in', extra: { kind: 'f', bond: b.number }, mapKind: 'L*X' });
        pseudo.set(outId, { element: el, role: 'out', extra: { kind: 'f', bond: a.number }, mapKind: 'L*X' });
      } else {
        // both efforts received: f_in = e_out/α (Sf with the bond into it: −f_in = z), f_out = e_in/α (bond out: f_out = z)
        skelElements.push({ id: inId, type: 'Sf', parameters: {}, position: pos(el) }, { id: outId, type: 'Sf', parameters: {}, position: pos(el) });
        pseudo.set(inId, { element: el, role: 'in', extra: { kind: 'e', bond: b.number }, mapKind: '-X/L' });
        pseudo.set(outId, { element: el, role: 'out', extra: { kind: 'e', bond: a.number }, mapKind: 'X/L' });
      }
    } else if (!atIn) {
      // receives f_in (gives e_in) and e_out (gives f_out)
      skelElements.push({ id: inId, type: 'Se', parameters: {}, position: pos(el) }, { id: outId, type: 'Sf', parameters: {}, position: pos(el) });
      pseudo.set(inId, { element: el, role: 'in', extra: { kind: 'e', bond: b.number }, mapKind: 'L*X' });
      pseudo.set(outId, { element: el, role: 'out', extra: { kind: 'f', bond: a.number }, mapKind: 'L*X' });
    } else {
      skelElements.push({ id: inId, type: 'Sf', parameters: {}, position: pos(el) }, { id: outId, type: 'Se', parameters: {}, position: pos(el) });
      pseudo.set(inId, { element: el, role: 'in', extra: { kind: 'f', bond: b.number }, mapKind: '-X/L' });
      pseudo.set(outId, { element: el, role: 'out', extra: { kind: 'e', bond: a.number }, mapKind: 'X/L' });
    }
  }
  const outputs = bondsSorted.flatMap((b) => [`e${b.number}`, `f${b.number}`]);
  const skelGraph: BondGraph = { ...graph, elements: skelElements, bonds: skelBonds, outputs };
  const skelCausality = assignCausality(skelGraph);
  if (skelCausality.conflicts.length > 0) {
    const c = skelCausality.conflicts[0];
    throw new SimulationError(`${where}: cannot simulate: causal conflict at ${c.element.replace(/:(in|out)$/, '')}: ${c.explanation}`, c.element.replace(/:(in|out)$/, ''));
  }
  let ss: StateSpace;
  try {
    ss = deriveStateSpace(skelGraph, skelCausality);
  } catch (e) {
    if (e instanceof BondGraphError) throw new SimulationError(`cannot simulate: ${e.message}`, e.subject?.replace(/:(in|out)$/, ''));
    throw e;
  }

  // 2. The state vector: linear states, then the nonlinear storages' p or q.
  const nLin = ss.states.length;
  const bondOf = (el: BondElement) => bondsOf.get(el.id)![0];
  const lawStateIndex = new Map(lawStorages.map((el, k) => [el.id, nLin + k]));
  const states = [...ss.states, ...lawStorages.map((el) => `${el.type === 'I' ? 'p' : 'q'}${bondOf(el).number}`)];
  const stateElements = [...ss.stateElements, ...lawStorages.map((el) => el.id)];
  const stateIndexByName = new Map(states.map((s, k) => [s, k]));
  const m = ss.inputs.length;
  let big = 1;
  for (const r of [...ss.A, ...ss.B, ...ss.C, ...ss.D]) for (const c of r) big = Math.max(big, Math.abs(c));
  const tol = 1e-13 * big;
  const A = ss.A.map((r) => sparse(r, 0));
  const B = ss.B.map((r) => sparse(r, 0));
  const Cr = ss.C.map((r) => sparse(r, 0));
  const Dr = ss.D.map((r) => sparse(r, tol));
  const eRow = (bondNo: number) => 2 * bondIndex.get(bondNo)!;
  const fRow = (bondNo: number) => 2 * bondIndex.get(bondNo)! + 1;
  const rowValue = (row: number): Getter => {
    const c = Cr[row];
    const d = Dr[row];
    return (_t, x, u) => dot(c, x) + dot(d, u);
  };
  const getterOf = (r: Ref): Getter => {
    switch (r.kind) {
      case 't':
        return (t) => t;
      case 'state':
        return (_t, x) => x[r.index];
      case 'const':
        return () => r.value;
      default: {
        const g = rowValue(r.row);
        const sc = r.scale;
        return sc === 1 ? g : (t, x, u) => sc * g(t, x, u);
      }
    }
  };

  // 3. Providers of each input column: signals first, then law nodes in dependency order.
  const signals: { col: number; fn: (t: number, left?: boolean) => number }[] = [];
  const signalData: SimProgram['signals'] = [];
  const breaks: number[] = [];
  const nodes: Node[] = [];
  const lawNodeOf = new Map<string, number>();
  const colNode = new Map<number, number>();
  const lawNode = (el: BondElement): number => {
    const existing = lawNodeOf.get(el.id);
    if (existing !== undefined) return existing;
    const expr = parseLaw(el, ctx);
    const own = ownNames(el);
    const b1 = bondsOf.get(el.id)![0];
    const reads: [string, Ref][] = expr.names.map((name): [string, Ref] => {
      if (name === 't') return [name, { kind: 't' }];
      if (own.includes(name)) {
        if (name === 'e') return [name, { kind: 'row', row: eRow(b1.number), scale: 1 }];
        if (name === 'f') return [name, { kind: 'row', row: fRow(b1.number), scale: into(el, b1) }];
        const k = lawStateIndex.get(el.id) ?? stateIndexByName.get(`${name}${b1.number}`);
        if (k !== undefined) return [name, { kind: 'state', index: k }];
      }
      const mm = /^([efpq])(\d+)$/.exec(name);
      if (mm) {
        const num = Number(mm[2]);
        if (mm[1] === 'e') return [name, { kind: 'row', row: eRow(num), scale: 1 }];
        if (mm[1] === 'f') return [name, { kind: 'row', row: fRow(num), scale: 1 }];
        const k = stateIndexByName.get(name);
        if (k !== undefined) return [name, { kind: 'state', index: k }];
        // a dependent storage's p = I·(s·f), q = C·e
        const sb = ctx.bonds.find((b) => b.number === num)!;
        const st = [byId.get(sb.from)!, byId.get(sb.to)!].find((x) => x.type === (mm[1] === 'p' ? 'I' : 'C'))!;
        if (mm[1] === 'p') return [name, { kind: 'row', row: fRow(num), scale: st.parameters.inertance * into(st, sb) }];
        return [name, { kind: 'row', row: eRow(num), scale: st.parameters.capacitance }];
      }
      return [name, { kind: 'const', value: el.parameters[name] }];
    });
    const getters: [string, Getter][] = reads.map(([name, r]) => [name, getterOf(r)]);
    const node: LawNode = { kind: 'law', element: el.id, expr, reads, getters, value: 0, deps: new Set() };
    nodes.push(node);
    lawNodeOf.set(el.id, nodes.length - 1);
    return nodes.length - 1;
  };
  const sourceOverride = opt.sources ?? {};
  for (let col = 0; col < m; col++) {
    const id = ss.inputElements[col];
    const p = pseudo.get(id);
    if (p) {
      const li = lawNode(p.element);
      const extraRef: Ref | undefined = p.extra ? { kind: 'row', row: p.extra.kind === 'e' ? eRow(p.extra.bond) : fRow(p.extra.bond), scale: 1 } : undefined;
      nodes.push({ kind: 'column', element: p.element.id, col, law: li, extra: extraRef && getterOf(extraRef), extraRef, mapKind: p.mapKind, map: columnMap(p.mapKind, p.element.id), deps: new Set([li]) });
      colNode.set(col, nodes.length - 1);
      continue;
    }
    const el = byId.get(id)!;
    const signal = sourceOverride[id] ?? el.source;
    if (el.law !== undefined && sourceOverride[id] === undefined) {
      const li = lawNode(el);
      nodes.push({ kind: 'column', element: el.id, col, law: li, mapKind: 'L', map: columnMap('L', el.id), deps: new Set([li]) });
      colNode.set(col, nodes.length - 1);
    } else if (signal) {
      try {
        const c = compileSignal(signal, opt.plant);
        signals.push({ col, fn: c.signal });
        breaks.push(...c.breaks);
        const data: SourceSignal =
          signal.kind === 'plant'
            ? { kind: 'table', t_s: Array.from(opt.plant!.t_s), values: Array.from(opt.plant!.columns[signal.output], (v) => v * (signal.scale ?? 1)) }
            : signal;
        signalData.push({ col, element: id, signal: data });
      } catch (e) {
        throw new SimulationError(`${where}: source ${id} ${(e as Error).message}`, id);
      }
    } else {
      const v = el.parameters.value ?? 0;
      signals.push({ col, fn: () => v });
      signalData.push({ col, element: id, signal: { kind: 'constant', value: v } });
    }
  }
  // Dependencies of law nodes: the pseudo columns the rows they read depend on.
  const extraRowOf = new Map<number, number>();
  for (let col = 0; col < m; col++) {
    const p = pseudo.get(ss.inputElements[col]);
    if (p?.extra) extraRowOf.set(col, p.extra.kind === 'e' ? eRow(p.extra.bond) : fRow(p.extra.bond));
  }
  const rowDeps = (row: number, into_: Set<number>) => {
    const d = Dr[row];
    for (let k = 0; k < d.idx.length; k++) {
      const cn = colNode.get(d.idx[k]);
      if (cn !== undefined) into_.add(cn);
    }
  };
  for (const node of nodes) {
    if (node.kind === 'law') {
      const el = byId.get(node.element)!;
      const b1 = bondsOf.get(el.id)![0];
      for (const name of node.expr.names) {
        const mm = /^([ef])(\d+)$/.exec(name);
        if (mm) rowDeps(mm[1] === 'e' ? eRow(Number(mm[2])) : fRow(Number(mm[2])), node.deps);
        else if ((name === 'e' || name === 'f') && ownNames(el).includes(name)) rowDeps(name === 'e' ? eRow(b1.number) : fRow(b1.number), node.deps);
        else if (/^[pq]\d+$/.test(name) && !stateIndexByName.has(name)) rowDeps((name[0] === 'p' ? fRow : eRow)(Number(name.slice(1))), node.deps);
      }
    } else {
      const r = extraRowOf.get(node.col);
      if (r !== undefined) rowDeps(r, node.deps);
    }
  }
  // Kahn's order; what is left is a cycle.
  const order: number[] = [];
  const state = new Uint8Array(nodes.length); // 0 new, 1 on stack, 2 done
  const visit = (i: number, path: number[]): void => {
    if (state[i] === 2) return;
    if (state[i] === 1) {
      const cyc = path.slice(path.indexOf(i)).map((k) => nodes[k].element);
      const names = [...new Set(cyc)];
      throw new SimulationError(
        `${where}: cannot simulate: the law of ${names[0]} depends on itself${names.length > 1 ? ` through ${names.slice(1).join(', ')}` : ''} ` +
          '(a nonlinear algebraic loop): a small storage (I or C) between them makes the equations explicit',
        names[0],
      );
    }
    state[i] = 1;
    path.push(i);
    for (const d of nodes[i].deps) visit(d, path);
    path.pop();
    state[i] = 2;
    order.push(i);
  };
  for (let i = 0; i < nodes.length; i++) visit(i, []);
  const plan = order.map((i) => nodes[i]);

  // 4. Storages, sources and resistors for ẋ of the nonlinear states and for the energy ledger.
  const storages: StorageInfo[] = [];
  const sources: OnePortInfo[] = [];
  const resistors: OnePortInfo[] = [];
  const linStateIndex = new Map(ss.stateElements.map((id, k) => [id, k]));
  for (const el of [...graph.elements].sort((x, y) => (bondsOf.get(x.id)![0]?.number ?? 0) - (bondsOf.get(y.id)![0]?.number ?? 0))) {
    const b = bondsOf.get(el.id)![0];
    if (!b) continue;
    const info = { id: el.id, type: el.type, bondIndex: bondIndex.get(b.number)!, s: into(el, b) };
    if (el.type === 'R') resistors.push(info);
    else if (el.type === 'Se' || el.type === 'MSe' || el.type === 'Sf') sources.push(info);
    else if (el.type === 'I' || el.type === 'C') {
      const law = lawStateIndex.get(el.id);
      const lin = linStateIndex.get(el.id);
      storages.push({
        id: el.id,
        type: el.type,
        bondIndex: info.bondIndex,
        role: law !== undefined ? 'law' : lin !== undefined ? 'state' : 'dependent',
        stateIndex: law ?? lin ?? -1,
        value: el.type === 'I' ? el.parameters.inertance : el.parameters.capacitance,
        s: info.s,
      });
    }
  }
  const lawStateRefs: Ref[] = lawStorages.map((el) => {
    const b = bondOf(el);
    return el.type === 'I' ? { kind: 'row', row: eRow(b.number), scale: 1 } : { kind: 'row', row: fRow(b.number), scale: into(el, b) };
  });
  const lawDeriv = lawStateRefs.map(getterOf);

  const u = new Float64Array(m);
  const inputsAt = (t: number, x: Float64Array, left = false): Float64Array => {
    for (const s of signals) u[s.col] = s.fn(t, left);
    for (const node of plan) {
      if (node.kind === 'law') {
        const env = new Map<string, number>();
        for (const [name, g] of node.getters) env.set(name, g(t, x, u));
        try {
          node.value = evaluateExpression(node.expr, env);
        } catch (e) {
          if (!(e instanceof RuleError)) throw e;
          throw new SimulationError(`${node.element}'s law "${node.expr.source}" failed at t = ${t.toPrecision(6)} s: ${e.problem}`, node.element, t);
        }
      } else {
        const L = (nodes[node.law] as LawNode).value;
        const v = node.map(L, node.extra ? node.extra(t, x, u) : 0);
        if (!Number.isFinite(v)) throw new SimulationError(`${node.element} gave a value that is not finite at t = ${t.toPrecision(6)} s`, node.element, t);
        u[node.col] = v;
      }
    }
    return u;
  };

  const derivatives = (t: number, x: Float64Array, dx: Float64Array, uu: Float64Array) => {
    for (let i = 0; i < nLin; i++) dx[i] = dot(A[i], x) + dot(B[i], uu);
    for (let k = 0; k < lawDeriv.length; k++) dx[nLin + k] = lawDeriv[k](t, x, uu);
  };
  const bonds = (x: Float64Array, uu: Float64Array, e: Float64Array, f: Float64Array) => {
    for (let k = 0; k < e.length; k++) {
      e[k] = dot(Cr[2 * k], x) + dot(Dr[2 * k], uu);
      f[k] = dot(Cr[2 * k + 1], x) + dot(Dr[2 * k + 1], uu);
    }
  };

  return {
    graph,
    states,
    stateElements,
    bondNumbers: bondsSorted.map((b) => b.number),
    skeleton: ss,
    storages,
    sources,
    resistors,
    breaks: [...new Set(breaks)].sort((a, b) => a - b),
    program: {
      nLin,
      states,
      inputs: ss.inputElements,
      A: ss.A,
      B: ss.B,
      C: ss.C,
      D: ss.D.map((r) => r.map((c) => (Math.abs(c) > tol ? c : 0))),
      signals: signalData,
      plan: plan.map((n) =>
        n.kind === 'law'
          ? { kind: 'law' as const, node: nodes.indexOf(n), element: n.element, expr: n.expr, reads: n.reads }
          : { kind: 'column' as const, col: n.col, element: n.element, law: n.law, extra: n.extraRef, map: n.mapKind },
      ),
      lawStates: lawStateRefs,
    },
    rhs(t, x, dx) {
      derivatives(t, x, dx, inputsAt(t, x));
    },
    evaluate(t, x, dx, e, f, left) {
      const uu = inputsAt(t, x, left);
      derivatives(t, x, dx, uu);
      bonds(x, uu, e, f);
    },
    bondValues(t, x, e, f) {
      bonds(x, inputsAt(t, x), e, f);
    },
  };
}
