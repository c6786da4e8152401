/**
 * Messages between the page and the bond-graph worker (bondGraphWorker.ts). Every request has a
 * `kind` and an `id`; the worker answers with progress events and exactly one `done` or `failed`
 * carrying the same id. `analyse` derives a graph; `simulate` runs it (src/sim/bondgraph/simulate),
 * with `sim-progress` events carrying the latest bond values for the live drawing, and the sampled
 * series sent as transferable Float64Arrays. Further kinds (symbolic equations, Bode plots) are
 * answered the same way, and cancelled the same way: the page terminates the worker.
 */
import type { StateSpace } from '../bondgraph/derive.ts';
import { docFromGraph } from '../bondgraph/editableGraph.ts';
import type { Matrix } from '../bondgraph/linalg.ts';
import type { GraphAnalysis } from '../bondgraph/viewAnalysis.ts';
import type { SimulateOptions, SimulationResult } from '../bondgraph/simulate/run.ts';

export interface AnalyseRequest {
  kind: 'analyse';
  id: number;
  /** A graph file's text (an import) or a document object (an edit, a stored working copy). */
  source: string | unknown;
  fileName: string;
  /** Wall-clock budget in ms; past it the worker stops and answers `failed` with reason 'budget'. */
  budget_ms: number;
}

/** What a simulation request may set: everything but the callbacks (those are the worker's). */
export type WireSimulateOptions = Omit<SimulateOptions, 'onProgress' | 'check'>;

export interface SimulateRequest {
  kind: 'simulate';
  id: number;
  source: string | unknown;
  fileName: string;
  budget_ms: number;
  options: WireSimulateOptions;
}

/** The graph's model as a script (src/sim/bondgraph/export) for the same options as a simulation. */
export interface ExportRequest {
  kind: 'export';
  id: number;
  source: string | unknown;
  fileName: string;
  budget_ms: number;
  format: 'python' | 'octave';
  options: WireSimulateOptions;
}

export interface ExportDone {
  kind: 'done';
  request: 'export';
  id: number;
  text: string;
  elapsed_ms: number;
}

export type BondGraphRequest = AnalyseRequest | SimulateRequest | ExportRequest;

export interface SimulateProgressEvent {
  kind: 'sim-progress';
  id: number;
  t_s: number;
  t_end_s: number;
  steps: number;
  bondNumbers: number[];
  effort: Float64Array;
  flow: Float64Array;
}

/** A simulation as sent: the sampled series as typed arrays (transferred, not cloned). */
export type WireSimulation = Omit<SimulationResult, 't_s' | 'stateSeries' | 'outputSeries'> & {
  t_s: Float64Array;
  stateSeries: Float64Array[];
  outputSeries: Float64Array[];
};

export interface SimulateDone {
  kind: 'done';
  request: 'simulate';
  id: number;
  result: WireSimulation;
  elapsed_ms: number;
}

export function packSimulation(r: SimulationResult): { wire: WireSimulation; transfer: ArrayBuffer[] } {
  const t_s = Float64Array.from(r.t_s);
  const stateSeries = r.stateSeries.map((s) => Float64Array.from(s));
  const outputSeries = r.outputSeries.map((s) => Float64Array.from(s));
  return { wire: { ...r, t_s, stateSeries, outputSeries }, transfer: [t_s, ...stateSeries, ...outputSeries].map((a) => a.buffer as ArrayBuffer) };
}

export interface ProgressEvent {
  kind: 'progress';
  id: number;
  stage: string;
  done: number;
  total: number;
}

export interface AnalyseDone {
  kind: 'done';
  request: 'analyse';
  id: number;
  analysis: WireAnalysis;
  elapsed_ms: number;
}

/** A dense matrix as one transferable buffer: cloning nested arrays of 10⁵ numbers costs 100s of ms. */
export interface PackedMatrix {
  rows: number;
  cols: number;
  data: Float64Array;
}

const MATRICES = ['A', 'B', 'C', 'D', 'effectiveInertia'] as const;
type MatrixKey = (typeof MATRICES)[number];

/**
 * The analysis as sent: matrices packed, and the document left out when the parsed graph is there
 * (it is the same elements and bonds again; the page rebuilds it with docFromGraph).
 */
export type WireAnalysis = Omit<GraphAnalysis, 'stateSpace' | 'doc'> & {
  doc?: GraphAnalysis['doc'];
  stateSpace?: Omit<StateSpace, MatrixKey> & Record<MatrixKey, PackedMatrix>;
};

function pack(m: Matrix, cols: number): PackedMatrix {
  const data = new Float64Array(m.length * cols);
  m.forEach((r, i) => data.set(r, i * cols));
  return { rows: m.length, cols, data };
}

function unpack(p: PackedMatrix): Matrix {
  const out: Matrix = new Array(p.rows);
  for (let i = 0; i < p.rows; i++) out[i] = Array.from(p.data.subarray(i * p.cols, (i + 1) * p.cols));
  return out;
}

/** The analysis as sent, with the buffers to transfer. */
export function packAnalysis(a: GraphAnalysis): { wire: WireAnalysis; transfer: ArrayBuffer[] } {
  const { doc, stateSpace: ss, ...rest } = a;
  const base: WireAnalysis = a.graph ? rest : { ...rest, doc };
  if (!ss) return { wire: base, transfer: [] };
  const n = ss.states.length;
  const m = ss.inputs.length;
  const cols: Record<MatrixKey, number> = { A: n, B: m, C: n, D: m, effectiveInertia: n };
  const packed = Object.fromEntries(MATRICES.map((k) => [k, pack(ss[k], cols[k])])) as Record<MatrixKey, PackedMatrix>;
  return { wire: { ...base, stateSpace: { ...ss, ...packed } }, transfer: MATRICES.map((k) => packed[k].data.buffer as ArrayBuffer) };
}

export function unpackAnalysis(w: WireAnalysis): GraphAnalysis {
  const doc = w.doc ?? docFromGraph(w.graph!);
  const ss = w.stateSpace;
  if (!ss) return { ...w, doc } as GraphAnalysis;
  const matrices = Object.fromEntries(MATRICES.map((k) => [k, unpack(ss[k])])) as Record<MatrixKey, Matrix>;
  return { ...w, doc, stateSpace: { ...ss, ...matrices } };
}

export type FailureReason = 'limit' | 'budget' | 'error';

export interface FailedEvent {
  kind: 'failed';
  id: number;
  reason: FailureReason;
  message: string;
  /** For reason 'limit': which limit (limits.ts key). */
  limit?: string;
  /** The element or bond the problem is about (a BondGraphError's subject), for marking it. */
  subject?: string;
}

/**
 * A large part of a result sent ahead of its `done` (graph, causality, steps, stateSpace): each
 * message is deserialized in a task of its own on the page, so no single one is long.
 */
export interface PartEvent {
  kind: 'part';
  id: number;
  name: WirePart;
  value: unknown;
}

export const WIRE_PARTS = ['graph', 'causality', 'steps', 'stateSpace'] as const;
export type WirePart = (typeof WIRE_PARTS)[number];

export type BondGraphEvent = ProgressEvent | PartEvent | AnalyseDone | FailedEvent | SimulateProgressEvent | SimulateDone | ExportDone;
