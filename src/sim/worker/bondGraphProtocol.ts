/**
 * Messages between the page and the bond-graph worker (bondGraphWorker.ts). Every request has a
 * `kind` and an `id`; the worker answers with progress events and exactly one `done` or `failed`
 * carrying the same id. Only `analyse` exists now; issue 13's simulation of any graph, symbolic
 * equations and Bode plots are meant to be further request kinds with their own result types,
 * answered the same way (and cancelled the same way: the page terminates the worker).
 */
import type { StateSpace } from '../bondgraph/derive.ts';
import { docFromGraph } from '../bondgraph/editableGraph.ts';
import type { Matrix } from '../bondgraph/linalg.ts';
import type { GraphAnalysis } from '../bondgraph/viewAnalysis.ts';

export interface AnalyseRequest {
  kind: 'analyse';
  id: number;
  /** A graph file's text (an import) or a document object (an edit, a stored working copy). */
  source: string | unknown;
  fileName: string;
  /** Wall-clock budget in ms; past it the worker stops and answers `failed` with reason 'budget'. */
  budget_ms: number;
}

export type BondGraphRequest = AnalyseRequest;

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

export type BondGraphEvent = ProgressEvent | PartEvent | AnalyseDone | FailedEvent;
