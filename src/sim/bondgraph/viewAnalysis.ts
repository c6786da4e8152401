/**
 * Everything the bond-graph view shows about one document, computed in one place: the parsed
 * graph, its causality and walkthrough steps, the state equations, the mapping onto the running
 * plant, and the first problem (parse error, causal conflict or derivation error) with the element
 * or bond it names. Nothing throws: a broken graph is still drawn with its problem stated.
 */
import { assignCausality, type Causality } from './causality.ts';
import { deriveStateSpace, type DeriveOptions, type StateSpace } from './derive.ts';
import { docFromGraph, toEditable, type EditableDoc } from './editableGraph.ts';
import { BondGraphError } from './errors.ts';
import { BondGraphLimitError } from './limits.ts';
import type { ElementLedger } from './ledger.ts';
import { parseBondGraph } from './parse.ts';
import { mapToPlant, type BondSource, type Domain, type LiveMapping } from './plantBonds.ts';
import { parameterSymbols, type MathSymbol } from './symbols.ts';
import type { BondGraph } from './types.ts';
import { walkthroughSteps, type WalkStep } from './walkthrough.ts';

export interface ViewProblem {
  kind: 'parse' | 'conflict' | 'derive';
  message: string;
  /** Element id or "bond k". */
  subject?: string;
}

export interface ViewAnalysis {
  doc: EditableDoc;
  graph?: BondGraph;
  causality?: Causality;
  stateSpace?: StateSpace;
  steps: WalkStep[];
  symbols: Map<string, MathSymbol>;
  mapping?: LiveMapping;
  problem?: ViewProblem;
}

/**
 * What the running plant is, for the live mapping: its graph, the bonds it has values for and
 * where those come from (the thesis plant's e_k, f_k by default), or why nothing is live.
 */
export interface LiveTarget {
  graph: BondGraph;
  known?: readonly number[];
  source?: BondSource;
  domainOf?: (k: number) => Domain | undefined;
  ledger?: Readonly<Record<number, ElementLedger>>;
}

function mappingFor(graph: BondGraph, target: LiveTarget | BondGraph | string | undefined): LiveMapping {
  if (target === undefined) return { live: false, reason: 'the plant graph is not loaded' };
  if (typeof target === 'string') return { live: false, reason: target };
  const t: LiveTarget = 'elements' in target ? { graph: target } : target;
  const m = mapToPlant(graph, t.graph, t.known);
  if (!m.live) return m;
  return { ...m, ...(t.source ? { source: t.source } : {}), ...(t.domainOf ? { domainOf: t.domainOf } : {}), ...(t.ledger ? { ledger: t.ledger } : {}) };
}

/** What the worker can compute and send: everything but the live mapping (which holds functions). */
export type GraphAnalysis = Omit<ViewAnalysis, 'mapping'>;

export interface AnalyseOptions extends DeriveOptions {
  /** Progress of the stages before the elimination (parse, causality), as DeriveOptions.onProgress. */
  onProgress?(stage: string, done: number, total: number): void;
}

/**
 * Parse, causality, walkthrough, symbols and state equations: the part of the view's analysis
 * that grows with the graph, so the panel runs it in the bond-graph worker for large graphs.
 * A limit or budget error (BondGraphLimitError, or anything `check` throws) is rethrown, not
 * turned into a problem: the caller must refuse the graph, not show it.
 */
export function analyseGraph(doc: EditableDoc | unknown, fileName: string, opt: AnalyseOptions = {}): GraphAnalysis {
  opt.onProgress?.('reading the graph', 0, 1);
  let graph: BondGraph;
  try {
    graph = parseBondGraph(doc, fileName);
  } catch (e) {
    if (e instanceof BondGraphLimitError || !(e instanceof BondGraphError)) throw e;
    const edit = isEditable(doc) ? doc : toEditable(typeof doc === 'string' ? safeJson(doc) : doc);
    return { doc: edit ?? emptyDoc(), steps: [], symbols: new Map(), problem: { kind: 'parse', message: e.message, subject: e.subject } };
  }
  const base = { doc: typeof doc === 'string' || !isEditable(doc) ? docFromGraph(graph) : doc };
  opt.check?.();
  opt.onProgress?.('causality', 0, 1);
  const symbols = parameterSymbols(graph);
  const causality = assignCausality(graph);
  const steps = walkthroughSteps(causality);
  opt.check?.();
  const out: GraphAnalysis = { ...base, graph, causality, steps, symbols };
  if (causality.conflicts.length > 0) {
    const c = causality.conflicts[0];
    return { ...out, problem: { kind: 'conflict', message: `${fileName}: causal conflict at ${c.element}: ${c.explanation}`, subject: c.element } };
  }
  try {
    return { ...out, stateSpace: deriveStateSpace(graph, causality, opt) };
  } catch (e) {
    if (e instanceof BondGraphLimitError || !(e instanceof BondGraphError)) throw e;
    return { ...out, problem: { kind: 'derive', message: e.message, subject: e.subject } };
  }
}

function safeJson(text: string): unknown {
  try {
    return JSON.parse(text);
  } catch {
    return undefined;
  }
}

const isEditable = (doc: unknown): doc is EditableDoc =>
  typeof doc === 'object' && doc !== null && Array.isArray((doc as EditableDoc).elements) && Array.isArray((doc as EditableDoc).bonds);

const emptyDoc = (): EditableDoc => ({ format: 'ebike-bondgraph/1', name: 'unreadable graph', notes: '', elements: [], bonds: [] });

/** The live mapping added on the page (it holds the plant's callbacks, which a worker cannot send). */
export function withMapping(analysis: GraphAnalysis, target: LiveTarget | BondGraph | string | undefined): ViewAnalysis {
  return analysis.graph ? { ...analysis, mapping: mappingFor(analysis.graph, target) } : analysis;
}

/** target: the running plant's graph, a LiveTarget, or the reason no graph is live. */
export function analyseForView(doc: EditableDoc, fileName: string, target: LiveTarget | BondGraph | string | undefined): ViewAnalysis {
  return withMapping(analyseGraph(doc, fileName), target);
}
