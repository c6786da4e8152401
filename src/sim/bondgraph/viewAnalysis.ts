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
import { parseBondGraph } from './parse.ts';
import { mapToPlant, type LiveMapping } from './plantBonds.ts';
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

export function analyseForView(doc: EditableDoc, fileName: string, plant: BondGraph | undefined): ViewAnalysis {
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
  const mapping = plant ? mapToPlant(graph, plant) : { live: false as const, reason: 'the plant graph is not loaded' };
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
