/**
 * The data model of a bond graph file (public/bondgraphs/*.json, format "ebike-bondgraph/1").
 * Elements carry numbers as parameters, so the linear derivation needs no expression evaluator;
 * a bond's half-arrow is from → to, the direction in which e·f counts as positive power, exactly as
 * figure 4.15 draws it (docs/bondgraph.md). For simulation an element may add a nonlinear `law`
 * (an expression in the rules language, src/sim/rules) and a source a `source` signal; the graph
 * may add `simulation` (end time, initial states). The derivation ignores all three: it linearises
 * at the nominal parameters, as it always did for MTF and MSe.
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
  /**
   * A nonlinear law, an expression of the rules language (docs/bondgraph.md, "Simulation"):
   *   R: the effort as a function of the flow into it, `f` (or, with lawOf "e", the flow from `e`);
   *   I: the flow from the momentum `p`;  C: the effort from the displacement `q`;
   *   TF, MTF, GY: the modulus (a modulated TF/MTF, or an MGY);  Se, MSe, Sf: the source's value.
   * It may read `t` (s), the element's own parameters by name, `e`/`f` of its own bond (one-ports),
   * and any bond's e<k>, f<k> and any state p<k>/q<k>.
   */
  law?: string;
  /** R only: which bond variable the law is a function of; "f" (default) gives e = law(f). */
  lawOf?: 'e' | 'f';
  /** Se, MSe, Sf: the signal it delivers when simulated (the derivation still treats it as input u). */
  source?: SourceSignal;
}

/**
 * A source's signal over time t (s). Values are in the bond's units (N·m, N, V; rad/s, m/s, A).
 * plant: a column of a plant run (the C plant's output names, e.g. "rear_friction_torque_nm"),
 * times `scale`, read from the run the simulation is given, linearly interpolated.
 */
export type SourceSignal =
  | { kind: 'constant'; value: number }
  | { kind: 'step'; at_s: number; before: number; after: number }
  | { kind: 'ramp'; at_s: number; start: number; slope_per_s: number }
  | { kind: 'sine'; amplitude: number; frequency_hz: number; phase_rad?: number; offset?: number }
  | { kind: 'table'; t_s: number[]; values: number[]; interpolation?: 'linear' | 'hold' }
  | { kind: 'plant'; output: string; scale?: number };

export const SOURCE_KINDS: readonly SourceSignal['kind'][] = ['constant', 'step', 'ramp', 'sine', 'table', 'plant'];

/** Defaults for a simulation of the graph; every field can be overridden by the caller. */
export interface SimulationSpec {
  /** End time (s). */
  t_end_s?: number;
  /** Initial values of states by name ("p3", "q16"); those not named start at 0. */
  initial?: Record<string, number>;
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
  simulation?: SimulationSpec;
}

/** A bond after causality assignment: the causal stroke is at the element that receives effort. */
export interface CausalBond extends Bond {
  strokeAt: string;
}
