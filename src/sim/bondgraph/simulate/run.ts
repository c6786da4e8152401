/**
 * simulateBondGraph: a compiled graph (model.ts) integrated from 0 to t_end by Dormand–Prince 5(4)
 * (dopri.ts), together with, in the same error-controlled vector,
 *
 *     q_k = ∫ f_k dt                 every bond's displacement (bond 7 of figure 4.15: the distance, m)
 *     W_src = ∫ −s·e·f dt            energy each source delivers (J)
 *     W_R   = ∫  s·e·f dt            energy each R dissipates (J)
 *     W_C/I = ∫  s·e·f dt            energy into each nonlinear storage (its energy function is the law's integral)
 *
 * The ledger closes when Σ W_src = Σ W_R + ΔE_storage, with ΔE of the linear storages from their
 * states (½p²/I, ½q²/C) and of those in derivative causality from their bond (½I·f², ½C·e²): the
 * junctions and two-ports are power-conserving only if the equations are right, so the residual is a
 * check, reported with the result. Steps land on every sample time and input discontinuity.
 *
 * Cost: O(steps · (nnz(A, B) + nnz(C, D) + laws)); the step count is bounded (limits.ts).
 */
import { SIMULATION_LIMITS } from './limits.ts';
import { Dopri, StepLimitError } from './dopri.ts';
import { compileModel, SimulationError, type CompileOptions, type SimModel } from './model.ts';
import type { BondGraph } from '../types.ts';

export interface SimulateOptions extends CompileOptions {
  /** End time (s); default the graph's simulation.t_end_s, else 10 s. */
  t_end_s?: number;
  /** Initial states by name, over the graph's simulation.initial. */
  initial?: Readonly<Record<string, number>>;
  /** Relative tolerance (default 1e-9) and absolute tolerance (default 1e-12, in each state's unit). */
  rtol?: number;
  atol?: number;
  /** Outputs to record, over the graph's `outputs`: e<k>, f<k>, states, and q<k> = ∫ f_k dt of any bond. */
  outputs?: readonly string[];
  /** Samples kept (default and at most SIMULATION_LIMITS.samples). */
  samples?: number;
  maxSteps?: number;
  /** Called about 100 times a run with the latest bond values (for a live view). */
  onProgress?(p: SimulationProgress): void;
  /** Called after every accepted step; throws to stop (cancel, budget). */
  check?(): void;
}

export interface SimulationProgress {
  t_s: number;
  t_end_s: number;
  steps: number;
  effort: Float64Array;
  flow: Float64Array;
}

export interface LedgerEntry {
  id: string;
  energy_j: number;
}

export interface SimulationLedger {
  /** Energy each source delivered (negative: it absorbed). */
  sources: LedgerEntry[];
  /** Energy each R dissipated. */
  dissipated: LedgerEntry[];
  /** Change of each storage's energy. */
  stored: LedgerEntry[];
  sourcesTotal_j: number;
  dissipatedTotal_j: number;
  storedTotal_j: number;
  /** sources − dissipated − stored change. */
  residual_j: number;
  /** |residual| / the largest of the three totals (0 when all are 0). */
  residualRel: number;
}

export interface SimulationResult {
  name: string;
  t_end_s: number;
  states: string[];
  stateElements: string[];
  /** Names of the recorded outputs: the graph's `outputs`, else every storage's and source's bond flow. */
  outputs: string[];
  bondNumbers: number[];
  t_s: number[];
  /** Per state, its value at each sample. */
  stateSeries: number[][];
  outputSeries: number[][];
  final: {
    states: Record<string, number>;
    outputs: Record<string, number>;
    /** q<k> = ∫ f_k dt for every bond (for a C bond, its state q = ∫ s·f dt is in `states`). */
    displacements: Record<string, number>;
    effort: number[];
    flow: number[];
    /** The C16 voltage (V) for the plant's graphs (figures 4.15, 4.16): e16 = q16/Cb. */
    voltage_v?: number;
  };
  ledger: SimulationLedger;
  stats: { accepted: number; rejected: number; rhsCalls: number };
}

/** Output names that evaluate from states and bond values. */
function outputGetter(name: string, model: SimModel, where: string): (x: Float64Array, e: Float64Array, f: Float64Array) => number {
  const k = model.states.indexOf(name);
  if (k >= 0) return (x) => x[k];
  const m = /^([efpq])(\d+)$/.exec(name);
  const bi = m ? model.bondNumbers.indexOf(Number(m[2])) : -1;
  if (!m || bi < 0) throw new SimulationError(`${where}: output ${JSON.stringify(name.slice(0, 24))} names no bond's e/f/q or state`, name);
  const st = model.storages.find((s) => s.bondIndex === bi);
  if (m[1] === 'q' && !(st && st.type === 'C')) {
    const at = model.states.length + bi;
    return (x) => x[at];
  }
  if ((m[1] === 'p' && st?.type !== 'I') || (m[1] === 'q' && st?.type !== 'C')) throw new SimulationError(`${where}: output ${name}: bond ${m[2]} has no ${m[1] === 'p' ? 'I' : 'C'}`, name);
  if (m[1] === 'e') return (_x, e) => e[bi];
  if (m[1] === 'f') return (_x, _e, f) => f[bi];
  const s = st!;
  if (m[1] === 'p') return (_x, _e, f) => s.value * s.s * f[bi];
  return (_x, e) => s.value * e[bi];
}

/** Every source's and storage's bond flow, in bond order (as the derivation's default outputs). */
export function defaultOutputs(model: SimModel): string[] {
  const named = [...model.sources, ...model.storages].sort((a, b) => a.bondIndex - b.bondIndex);
  return named.map((s) => `f${model.bondNumbers[s.bondIndex]}`);
}

export function simulateBondGraph(graph: BondGraph, opt: SimulateOptions = {}): SimulationResult {
  const where = graph.fileName;
  const tEnd = opt.t_end_s ?? graph.simulation?.t_end_s ?? 10;
  if (!(tEnd > 0) || tEnd > SIMULATION_LIMITS.tEnd_s) throw new SimulationError(`${where}: the end time must be in (0, ${SIMULATION_LIMITS.tEnd_s}] s (got ${tEnd})`);
  const model = compileModel(graph, opt);
  const n = model.states.length;
  const N = model.bondNumbers.length;
  const ns = model.sources.length;
  const nr = model.resistors.length;
  const lawStorages = model.storages.filter((s) => s.role === 'law');
  const nl = lawStorages.length;
  const dim = n + N + ns + nr + nl;
  const y = new Float64Array(dim);
  const initial = { ...(graph.simulation?.initial ?? {}), ...(opt.initial ?? {}) };
  for (const [name, v] of Object.entries(initial)) {
    const k = model.states.indexOf(name);
    if (k < 0) {
      throw new SimulationError(`${where}: initial value for ${name}, which is not a state (states: ${model.states.join(', ') || 'none'})`, name);
    }
    if (!Number.isFinite(v)) throw new SimulationError(`${where}: initial value of ${name} is not a finite number`, name);
    y[k] = v;
  }
  const e = new Float64Array(N);
  const f = new Float64Array(N);
  const dx = new Float64Array(n);
  let rhsCalls = 0;
  // Inputs are taken from the left at the end of a segment, so a step that lands on a source's
  // discontinuity never sees the jump (which would wreck its error estimate).
  let segmentEnd = Infinity;
  const rhs = (t: number, yy: Float64Array, dy: Float64Array) => {
    rhsCalls++;
    model.evaluate(t, yy, dx, e, f, t >= segmentEnd);
    for (let i = 0; i < n; i++) dy[i] = dx[i];
    for (let k = 0; k < N; k++) dy[n + k] = f[k];
    let o = n + N;
    for (const s of model.sources) dy[o++] = -s.s * e[s.bondIndex] * f[s.bondIndex];
    for (const r of model.resistors) dy[o++] = r.s * e[r.bondIndex] * f[r.bondIndex];
    for (const s of lawStorages) dy[o++] = s.s * e[s.bondIndex] * f[s.bondIndex];
    for (let i = 0; i < dim; i++) if (!Number.isFinite(dy[i])) throw new SimulationError(`${where}: the equations gave a value that is not finite at t = ${t.toPrecision(6)} s`, undefined, t);
  };
  const rtol = opt.rtol ?? 1e-9;
  const atol = new Float64Array(dim).fill(opt.atol ?? 1e-12);
  const integ = new Dopri(rhs, y, 0, { rtol, atol, maxSteps: opt.maxSteps ?? SIMULATION_LIMITS.steps });

  const outputs = [...(opt.outputs ?? graph.outputs ?? defaultOutputs(model))];
  const getters = outputs.map((o) => outputGetter(o, model, where));
  const samples = Math.max(1, Math.min(opt.samples ?? SIMULATION_LIMITS.samples, SIMULATION_LIMITS.samples));
  const t_s: number[] = [];
  const stateSeries = model.states.map(() => [] as number[]);
  const outputSeries = outputs.map(() => [] as number[]);
  const record = (t: number) => {
    model.bondValues(t, y, e, f);
    t_s.push(t);
    for (let i = 0; i < n; i++) stateSeries[i].push(y[i]);
    getters.forEach((g, j) => outputSeries[j].push(g(y, e, f)));
  };
  const energy = (yy: Float64Array): number[] => {
    model.bondValues(integ.t, yy, e, f);
    return model.storages.map((s) => {
      if (s.role === 'state') return (yy[s.stateIndex] ** 2) / (2 * s.value);
      if (s.role === 'dependent') return s.type === 'I' ? 0.5 * s.value * f[s.bondIndex] ** 2 : 0.5 * s.value * e[s.bondIndex] ** 2;
      return 0; // nonlinear: its integral below
    });
  };
  const run = () => {
    const e0 = energy(y);
    record(0);
    // Sample times and breaks closer than rounding (3·0.6 against 1.8) are one stop, so no step is
    // asked to be 1e-16 s long.
    const near = (a: number, b: number) => Math.abs(a - b) <= 1e-12 * Math.max(1, Math.abs(a), Math.abs(b));
    const sampleTimes = Array.from({ length: samples }, (_, k) => (tEnd * (k + 1)) / samples);
    const raw = [...sampleTimes.map((t) => ({ t, sample: true })), ...model.breaks.filter((b) => b > 0 && b < tEnd && !near(b, tEnd)).map((t) => ({ t, sample: false }))].sort((a, b) => a.t - b.t);
    const stops: { t: number; sample: boolean; jump: boolean }[] = [];
    for (const r of raw) {
      const last = stops[stops.length - 1];
      if (last && near(last.t, r.t)) {
        last.sample ||= r.sample;
        last.jump ||= !r.sample;
        if (r.sample) last.t = r.t;
      } else stops.push({ t: r.t, sample: r.sample, jump: !r.sample });
    }
    let nextSample = 1;
    const every = Math.max(1, Math.floor(samples / 100));
    for (const { t: stop, sample, jump } of stops) {
      segmentEnd = stop;
      integ.advanceTo(stop, opt.check);
      segmentEnd = Infinity;
      if (jump) integ.restart();
      if (sample) {
        record(stop);
        if (opt.onProgress && (nextSample % every === 0 || nextSample === samples)) {
          opt.onProgress({ t_s: stop, t_end_s: tEnd, steps: integ.accepted + integ.rejected, effort: e.slice(), flow: f.slice() });
        }
        nextSample++;
      }
    }
    return e0;
  };
  let e0: number[];
  try {
    e0 = run();
  } catch (err) {
    if (err instanceof StepLimitError) throw new SimulationError(`${where}: ${err.message}`, undefined, err.t);
    throw err;
  }
  const e1 = energy(y);
  model.bondValues(tEnd, y, e, f);

  let o = n + N;
  const sources = model.sources.map((s) => ({ id: s.id, energy_j: y[o++] }));
  const dissipated = model.resistors.map((r) => ({ id: r.id, energy_j: y[o++] }));
  const lawEnergy = new Map(lawStorages.map((s) => [s.id, y[o++]]));
  const stored = model.storages.map((s, k) => ({ id: s.id, energy_j: s.role === 'law' ? lawEnergy.get(s.id)! : e1[k] - e0[k] }));
  const sum = (l: LedgerEntry[]) => l.reduce((a, b) => a + b.energy_j, 0);
  const sourcesTotal_j = sum(sources);
  const dissipatedTotal_j = sum(dissipated);
  const storedTotal_j = sum(stored);
  const residual_j = sourcesTotal_j - dissipatedTotal_j - storedTotal_j;
  const scale = Math.max(Math.abs(sourcesTotal_j), Math.abs(dissipatedTotal_j), Math.abs(storedTotal_j), ...[...sources, ...dissipated, ...stored].map((x) => Math.abs(x.energy_j)));

  const displacements: Record<string, number> = {};
  model.bondNumbers.forEach((b, k) => {
    if (!model.storages.some((s) => s.type === 'C' && s.bondIndex === k)) displacements[`q${b}`] = y[n + k];
  });
  const c16 = graph.elements.find((el) => el.id === 'C16' && el.type === 'C');
  const i16 = model.bondNumbers.indexOf(16);
  return {
    name: graph.name,
    t_end_s: tEnd,
    states: model.states,
    stateElements: model.stateElements,
    outputs,
    bondNumbers: model.bondNumbers,
    t_s,
    stateSeries,
    outputSeries,
    final: {
      states: Object.fromEntries(model.states.map((s, i) => [s, y[i]])),
      outputs: Object.fromEntries(outputs.map((name, j) => [name, outputSeries[j][outputSeries[j].length - 1]])),
      displacements,
      effort: Array.from(e),
      flow: Array.from(f),
      ...(c16 && i16 >= 0 ? { voltage_v: e[i16] } : {}),
    },
    ledger: { sources, dissipated, stored, sourcesTotal_j, dissipatedTotal_j, storedTotal_j, residual_j, residualRel: scale > 0 ? Math.abs(residual_j) / scale : 0 },
    stats: { accepted: integ.accepted, rejected: integ.rejected, rhsCalls },
  };
}
