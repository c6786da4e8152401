/**
 * The names a student writes an equation with: the states (p2, q16: the momentum or displacement
 * of the storage on that bond, as derive.ts names them), the inputs (e1 for an effort source on
 * bond 1, f… for a flow source) and one plain-ASCII name per parameter, taken from the symbol the
 * panel typesets (symbols.ts: "LA", "Re", "α" → "alpha") so the exercise and the equations view
 * speak alike. The rules language (src/sim/rules) accepts only [A-Za-z_][A-Za-z0-9_]* names, hence
 * the transliteration; an exercise may override a name, and a clash falls back to the element id.
 */
import { REQUIRED_PARAMETER, type BondElement, type BondGraph } from '../types.ts';
import { parameterSymbols } from '../symbols.ts';
import type { StateSpace } from '../derive.ts';
import { KEYWORDS } from '../../rules/expression.ts';
import { FUNCTIONS } from '../../rules/functions.ts';

export interface ParameterName {
  element: string;
  /** The element's parameter key ("inertance", "modulus", …). */
  parameter: string;
  name: string;
  value: number;
}

export interface ExerciseNames {
  states: string[];
  inputs: string[];
  parameters: ParameterName[];
  /** Every name an answer may use, in the order shown to the student. */
  all: string[];
}

const GREEK: Record<string, string> = {
  α: 'alpha', β: 'beta', γ: 'gamma', δ: 'delta', ε: 'epsilon', ζ: 'zeta', η: 'eta', θ: 'theta', κ: 'kappa', λ: 'lambda',
  μ: 'mu', ν: 'nu', ξ: 'xi', π: 'pi_', ρ: 'rho', σ: 'sigma', τ: 'tau', φ: 'phi', χ: 'chi', ψ: 'psi', ω: 'omega',
};

const VALID = /^[A-Za-z_][A-Za-z0-9_]*$/;
/** The language's own words and functions cannot be variable names. */
const reserved = (name: string) => KEYWORDS.has(name) || FUNCTIONS.has(name);

/** A Greek letter's ASCII name ("α" → "alpha"; the micro sign µ as μ), or the character itself. */
export const asciiLetter = (c: string) => GREEK[c] ?? GREEK[c.toLowerCase()] ?? (c === 'µ' ? GREEK.μ : c);
const ascii = (s: string) => [...s].map(asciiLetter).join('');

export function exerciseNames(graph: BondGraph, ss: StateSpace, overrides: Readonly<Record<string, string>> = {}): ExerciseNames {
  const symbols = parameterSymbols(graph);
  const taken = new Set<string>([...ss.states, ...ss.inputs]);
  const parameters: ParameterName[] = [];
  const candidates = (e: BondElement): string[] => {
    const s = symbols.get(e.id);
    const out = [overrides[e.id]];
    if (s) out.push(ascii(s.sub ? `${s.base}${s.sub}` : s.base));
    out.push(e.id.replace(/[^A-Za-z0-9_]/g, '_'));
    return out.filter((x): x is string => !!x);
  };
  for (const e of graph.elements) {
    const parameter = REQUIRED_PARAMETER[e.type];
    if (!parameter) continue;
    const name = candidates(e).find((c) => VALID.test(c) && !reserved(c) && !taken.has(c)) ?? `par_${parameters.length + 1}`;
    taken.add(name);
    parameters.push({ element: e.id, parameter, name, value: e.parameters[parameter] });
  }
  return { states: ss.states, inputs: ss.inputs, parameters, all: [...ss.states, ...ss.inputs, ...parameters.map((p) => p.name)] };
}
