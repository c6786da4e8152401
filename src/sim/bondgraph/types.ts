/**
 * The data model of a bond graph file (public/bondgraphs/*.json, format "ebike-bondgraph/1").
 * Elements carry only numbers as parameters so a graph can be derived numerically without an
 * expression evaluator; a bond's half-arrow is from → to, the direction in which e·f counts as
 * positive power, exactly as figure 4.15 draws it (docs/bondgraph.md).
 */

export type ElementType = 'Se' | 'Sf' | 'MSe' | 'I' | 'C' | 'R' | 'TF' | 'MTF' | 'GY' | '0' | '1';

export const ELEMENT_TYPES: readonly ElementType[] = ['Se', 'Sf', 'MSe', 'I', 'C', 'R', 'TF', 'MTF', 'GY', '0', '1'];

/** Types with exactly one bond. */
export const ONE_PORTS: readonly ElementType[] = ['Se', 'Sf', 'MSe', 'I', 'C', 'R'];
/** Types with exactly two bonds, one in and one out (the modulus is defined along the power direction). */
export const TWO_PORTS: readonly ElementType[] = ['TF', 'MTF', 'GY'];
export const JUNCTIONS: readonly ElementType[] = ['0', '1'];
export const SOURCES: readonly ElementType[] = ['Se', 'MSe', 'Sf'];
export const STORAGES: readonly ElementType[] = ['I', 'C'];

/**
 * The parameter each type needs. TF/MTF: modulus n = f_out/f_in = e_in/e_out. GY: modulus α with
 * e_out = α·f_in, e_in = α·f_out. Sources may carry a nominal "value" (not used by the derivation:
 * sources are the inputs u).
 */
export const REQUIRED_PARAMETER: Partial<Record<ElementType, string>> = {
  I: 'inertance',
  C: 'capacitance',
  R: 'resistance',
  TF: 'modulus',
  MTF: 'modulus',
  GY: 'modulus',
};

export interface Position {
  x: number;
  y: number;
}

export interface BondElement {
  id: string;
  type: ElementType;
  parameters: Record<string, number>;
  position: Position;
  /** What the thesis calls it, e.g. "SE2: −Tfr"; free text. */
  label?: string;
}

export interface Bond {
  number: number;
  /** Power flows from → to (the half-arrow end is at `to`). */
  from: string;
  to: string;
}

export interface BondGraph {
  fileName: string;
  name: string;
  notes: string;
  elements: BondElement[];
  bonds: Bond[];
  /** Output names for C, D: "e7", "f16" (bond variables) or "p3", "q16" (states). */
  outputs?: string[];
}

/** A bond after causality assignment: the causal stroke is at the element that receives effort. */
export interface CausalBond extends Bond {
  strokeAt: string;
}
