/**
 * The NonlinearModel (../linearise.ts) of a compiled bond graph, so that a graph with nonlinear laws
 * can be linearised about an operating point and its steady state found:
 *
 *     ẋ = f(x, u) = SimModel.rhs(t₀, x)   with every source held at the constant u (its bond's units:
 *                                         Pa, V, N·m for Se/MSe; m³/s, A, rad/s for Sf)
 *     y = g(x, u) = (e<k>, f<k> for every bond k in bond order, then the states x)
 *
 * States are the SimModel's (linear states, then nonlinear storages'); inputs are the sources
 * (Se, MSe, Sf) without a law of their own, by element id; the default u₀ is each source's signal
 * at t₀ (0 s unless given). The laws are not re-implemented: each distinct u is compiled once by
 * compileModel with the sources replaced by constant signals, and the few most recent compilations
 * are kept (a linearisation asks for 1 + 4·(number of inputs) distinct u; a Newton solve for one).
 * Differences step each state by 1e-6 of its value, or of its storage's parameter when it is 0.
 */
import type { BondGraph, SourceSignal } from '../types.ts';
import { linearise, steadyState, type NonlinearModel, type SteadyState } from '../linearise.ts';
import { assignCausality } from '../causality.ts';
import { deriveStateSpace, type StateSpace } from '../derive.ts';
import { solve, SingularMatrixError } from '../linalg.ts';
import { compileModel, type CompileOptions, type SimModel } from './model.ts';
import { compileSignal, type PlantColumns } from './signals.ts';

export interface GraphNonlinearModel extends NonlinearModel {
  /** The model compiled with the file's own sources (for their values at t₀ and the names). */
  base: SimModel;
  /** Each input's value at t₀ with the file's (or the caller's) signals. */
  u0: number[];
  t0_s: number;
}

export interface GraphModelOptions {
  plant?: PlantColumns;
  /** Source signals by element id replacing the file's, as CompileOptions.sources. */
  sources?: CompileOptions['sources'];
  /** Time at which the sources' signals give u₀ and at which a law reading t is evaluated (s). */
  t0_s?: number;
}

const CACHE_SIZE = 24;

export function graphNonlinearModel(graph: BondGraph, opt: GraphModelOptions = {}): GraphNonlinearModel {
  const t0 = opt.t0_s ?? 0;
  const base = compileModel(graph, { plant: opt.plant, sources: opt.sources });
  const byId = new Map(graph.elements.map((e) => [e.id, e]));
  const inputs = base.sources.map((s) => s.id).filter((id, i, all) => all.indexOf(id) === i && byId.get(id)!.law === undefined);
  const u0 = inputs.map((id) => {
    const el = byId.get(id)!;
    const signal: SourceSignal | undefined = opt.sources?.[id] ?? el.source;
    const value = signal ? compileSignal(signal, opt.plant).signal(t0) : (el.parameters.value ?? 0);
    if (!Number.isFinite(value)) throw new Error(`source ${id} is ${value} at t = ${t0} s`);
    return value;
  });
  const n = base.states.length;
  const nb = base.bondNumbers.length;
  const cache = new Map<string, SimModel>();
  const compiled = (u: readonly number[]): SimModel => {
    const key = u.join(',');
    let sm = cache.get(key);
    if (sm) {
      cache.delete(key);
      cache.set(key, sm);
      return sm;
    }
    const sources: Record<string, SourceSignal> = { ...opt.sources };
    inputs.forEach((id, j) => (sources[id] = { kind: 'constant', value: u[j] }));
    sm = compileModel(graph, { plant: opt.plant, sources });
    cache.set(key, sm);
    if (cache.size > CACHE_SIZE) cache.delete(cache.keys().next().value!);
    return sm;
  };
  const xs = new Float64Array(n);
  const dx = new Float64Array(n);
  const e = new Float64Array(nb);
  const f = new Float64Array(nb);
  const load = (x: readonly number[]) => {
    if (x.length !== n) throw new Error(`state vector has ${x.length} entries; the graph has ${n} states`);
    x.forEach((v, i) => (xs[i] = v));
  };
  return {
    states: [...base.states],
    inputs,
    outputs: [...base.bondNumbers.flatMap((b) => [`e${b}`, `f${b}`]), ...base.states],
    rhs(x, u) {
      load(x);
      compiled(u).rhs(t0, xs, dx);
      return Array.from(dx);
    },
    output(x, u) {
      load(x);
      compiled(u).bondValues(t0, xs, e, f);
      const y: number[] = [];
      for (let k = 0; k < nb; k++) y.push(e[k], f[k]);
      return [...y, ...x];
    },
    // A state's step is 1e-6 of its value, or at zero of the storage's state per unit effort or
    // flow (C·1 Pa is 2.6e-13 m³ in the hydraulic line; a fixed 1 would be 4e5 Pa there).
    stateScale: base.states.map((_, i) => {
      const st = base.storages.find((s) => s.stateIndex === i && s.role !== 'dependent');
      return st && Number.isFinite(st.value) && st.value > 0 ? st.value : 1;
    }),
    inputScale: u0.map((v) => Math.max(Math.abs(v), 1)),
    base,
    u0,
    t0_s: t0,
  };
}

/**
 * The steady state for inputs u (default the model's u₀), by Newton's method (steadyState) started
 * from the linear derivation's equilibrium x = −A⁻¹·B·u (each law replaced by its element's linear
 * parameter), or from `xStart` / zeros where that A is singular: started from rest, a law as steep
 * as an orifice's makes the first Newton steps overshoot by orders of magnitude.
 */
export function graphSteadyState(graph: BondGraph, model: GraphNonlinearModel, u: readonly number[] = model.u0, xStart?: readonly number[]): SteadyState {
  let start = xStart ? [...xStart] : model.states.map(() => 0);
  if (!xStart) {
    try {
      const ss = deriveStateSpace({ ...graph, outputs: [] }, assignCausality(graph));
      if (ss.states.length === model.states.length && ss.states.length > 0) {
        // Momenta and volumes differ by 1e16 in a hydraulic line: solve in units of each state's
        // scale, each row divided by its largest entry, or the pivots look singular.
        const scale = ss.states.map((name) => model.stateScale?.[model.states.indexOf(name)] ?? 1);
        const As = ss.A.map((row) => row.map((a, j) => a * scale[j]));
        const rowMax = As.map((row) => Math.max(...row.map(Math.abs), 1e-300));
        const bu = ss.B.map((row, i) => [-row.reduce((acc, b, j) => acc + b * (u[model.inputs.indexOf(ss.inputElements[j])] ?? 0), 0) / rowMax[i]]);
        const x = solve(As.map((row, i) => row.map((a) => a / rowMax[i])), bu, 1).map((r, j) => r[0] * scale[j]);
        if (x.every(Number.isFinite)) start = model.states.map((name) => x[ss.states.indexOf(name)] ?? 0);
      }
    } catch (e) {
      if (!(e instanceof SingularMatrixError)) throw e;
    }
  }
  return steadyState(model, u, start);
}

/** A graph with laws linearised for the analysis view: the derived state space's shape, the Jacobian's numbers. */
export interface LinearisedGraph {
  /** As the derivation's, with A, B, C, D from the linearisation and the outputs every bond's e, f and the states. */
  stateSpace: StateSpace;
  x0: number[];
  u0: number[];
  t0_s: number;
  /** Set when x₀ is the steady state (not the caller's). */
  steady?: SteadyState;
  /** States and inputs at which a law has a kink or jump at x₀: their columns are one-sided guesses. */
  kinks: string[];
  /** f(x₀, u₀): zero at a steady state. */
  rate0: number[];
}

export const hasLaws = (graph: BondGraph) => graph.elements.some((e) => e.law !== undefined);

/**
 * Linearise a graph with laws about x₀: the caller's, or the steady state for the file's sources at
 * t₀ (default the run's end time, where the file's steps have happened), or — where no steady state
 * is found — the file's initial state. Cost: the Newton solve's ≤ 50 Jacobians of 2n + 4m + 1
 * right-hand sides each, the view allows it only for graphs within TRANSFER_LIMITS.responseStates.
 */
export function lineariseGraph(graph: BondGraph, derived: StateSpace, opt: { x0?: readonly number[]; t0_s?: number; plant?: PlantColumns } = {}): LinearisedGraph {
  const t0 = opt.t0_s ?? graph.simulation?.t_end_s ?? 0;
  const model = graphNonlinearModel(graph, { t0_s: t0, plant: opt.plant });
  let steady: SteadyState | undefined;
  let x0: number[];
  if (opt.x0) {
    if (opt.x0.length !== model.states.length) throw new Error(`x0 has ${opt.x0.length} values; the graph has ${model.states.length} states (${model.states.join(', ')})`);
    x0 = [...opt.x0];
  } else {
    steady = graphSteadyState(graph, model);
    const initial = graph.simulation?.initial ?? {};
    x0 = steady.converged ? steady.x : model.states.map((s) => initial[s] ?? 0);
  }
  const lin = linearise(model, x0, model.u0);
  const inputName = (id: string) => {
    const j = derived.inputElements.indexOf(id);
    return j >= 0 ? derived.inputs[j] : id;
  };
  const stateSpace: StateSpace = {
    ...derived,
    states: model.states,
    stateElements: model.base.stateElements,
    inputs: model.inputs.map(inputName),
    inputElements: model.inputs,
    outputs: model.outputs,
    A: lin.A,
    B: lin.B,
    C: lin.C,
    D: lin.D,
  };
  return { stateSpace, x0, u0: model.u0, t0_s: t0, steady, kinks: lin.kinks, rate0: lin.rate0 };
}
