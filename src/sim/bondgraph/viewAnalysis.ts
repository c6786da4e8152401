/**
 * Everything the bond-graph view shows about one document, computed in one place: the parsed
 * graph, its causality and walkthrough steps, the state equations, the mapping onto the running
 * plant, and the first problem (parse error, causal conflict or derivation error) with the element
 * or bond it names. Nothing throws: a broken graph is still drawn with its problem stated.
 */
import { assignCausality, type Causality } from './causality.ts';
import { deriveStateSpace, type StateSpace } from './derive.ts';
import type { EditableDoc } from './editableGraph.ts';
import { BondGraphError } from './errors.ts';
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

/** target: the running plant's graph, a LiveTarget, or the reason no graph is live. */
export function analyseForView(doc: EditableDoc, fileName: string, target: LiveTarget | BondGraph | string | undefined): ViewAnalysis {
  const base = { doc, steps: [] as WalkStep[] };
  let graph: BondGraph;
  try {
    graph = parseBondGraph(doc, fileName);
  } catch (e) {
    const err = e as BondGraphError;
    return { ...base, symbols: new Map(), problem: { kind: 'parse', message: err.message, subject: err.subject } };
  }
  const symbols = parameterSymbols(graph);
  const causality = assignCausality(graph);
  const steps = walkthroughSteps(causality);
  const mapping = mappingFor(graph, target);
  const out: ViewAnalysis = { ...base, graph, causality, steps, symbols, mapping };
  if (causality.conflicts.length > 0) {
    const c = causality.conflicts[0];
    return { ...out, problem: { kind: 'conflict', message: `${fileName}: causal conflict at ${c.element}: ${c.explanation}`, subject: c.element } };
  }
  try {
    return { ...out, stateSpace: deriveStateSpace(graph, causality) };
  } catch (e) {
    const err = e as BondGraphError;
    return { ...out, problem: { kind: 'derive', message: err.message, subject: err.subject } };
  }
}
