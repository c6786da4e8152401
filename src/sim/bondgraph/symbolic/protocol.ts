/**
 * What the symbolic worker answers: every entry as mathjs's text of a tree this project built
 * (internal names k0, k1 … only, so the page may parse it back: no file text is in it), with the
 * parameters that name them, or the reason there is no symbolic form.
 */
import { parse, type MathNode } from 'mathjs';
import type { Parameter, SymbolicStateSpace } from './stateSpace.ts';
import type { SymbolicTransfer } from './transfer.ts';

export interface SymbolicRequest {
  id: number;
  /** The graph document as JSON text (parsed and checked again in the worker). */
  json: string;
  fileName: string;
  /** Transfer functions wanted, [input, output] index pairs. */
  transfers: [number, number][];
}

export interface SymbolicReply {
  id: number;
  ok: boolean;
  error?: string;
  subject?: string;
  states?: string[];
  inputs?: string[];
  outputs?: string[];
  A?: string[][];
  B?: string[][];
  C?: string[][];
  D?: string[][];
  parameters?: Parameter[];
  transfers?: { input: number; output: number; numerator: string[]; denominator: string[]; error?: string }[];
  cpu_ms?: number;
}

const SAFE = /^[0-9a-z_ .+\-*/^()e]*$/i;

/** Back to trees; refuses anything but numbers, k-names and arithmetic (the worker's own output). */
export function revive(text: string): MathNode {
  if (!SAFE.test(text)) throw new Error(`unexpected symbolic text: ${text.slice(0, 40)}`);
  return parse(text);
}

export function reviveSpace(r: SymbolicReply): SymbolicStateSpace {
  const m = (x: string[][] | undefined) => (x ?? []).map((row) => row.map(revive));
  return {
    states: r.states ?? [],
    inputs: r.inputs ?? [],
    outputs: r.outputs ?? [],
    A: m(r.A),
    B: m(r.B),
    C: m(r.C),
    D: m(r.D),
    parameters: r.parameters ?? [],
    scope: Object.fromEntries((r.parameters ?? []).map((p) => [p.name, p.value])),
    unsimplified: 0,
  };
}

export function reviveTransfer(t: { numerator: string[]; denominator: string[] }): SymbolicTransfer {
  return { numerator: t.numerator.map(revive), denominator: t.denominator.map(revive) };
}
