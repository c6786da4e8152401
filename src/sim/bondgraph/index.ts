/**
 * The bond-graph toolkit in one import: parse a graph file, assign causality (SCAP, §3.4) and
 * derive ẋ = A·x + B·u, y = C·x + D·u. `analyseBondGraph` is what the CLI and a future view use.
 */
import { assignCausality, type Causality } from './causality.ts';
import { deriveStateSpace, type StateSpace } from './derive.ts';
import { parseBondGraph } from './parse.ts';
import type { BondGraph } from './types.ts';

export { BondGraphError } from './errors.ts';
export { BOND_GRAPH_LIMITS, BondGraphLimitError } from './limits.ts';
export { assignCausality, parseBondGraph, deriveStateSpace };
export type { BondGraph, Causality, StateSpace };
export type * from './types.ts';
export type { CausalProblem, CausalStep, CausalStepKind } from './causality.ts';

export interface Analysis {
  graph: BondGraph;
  causality: Causality;
  /** Undefined when the causality has conflicts: there are no equations to write. */
  stateSpace?: StateSpace;
}

/** Parses, assigns causality and derives; throws only BondGraphError. */
export function analyseBondGraph(json: unknown, fileName: string): Analysis {
  const graph = parseBondGraph(json, fileName);
  const causality = assignCausality(graph);
  const stateSpace = causality.conflicts.length === 0 ? deriveStateSpace(graph, causality) : undefined;
  return { graph, causality, stateSpace };
}
