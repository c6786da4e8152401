/**
 * The derived ẋ = A·x + B·u and y = C·x + D·u written out row by row as expression trees
 * (ṗ₃ = −0.0100243·p₃ + … ), so a view can typeset them next to the matrices.
 */
import type { StateSpace } from './derive.ts';
import { eq, linear, variable, type Equation, type Expr } from './equationTerms.ts';

/** Only the non-zero terms are built: a row of a large sparse A has a handful among hundreds. */
function row(coefA: number[], names: string[], coefB: number[], inputs: string[]): Expr {
  const terms: [number, Expr][] = [];
  coefA.forEach((c, j) => c !== 0 && terms.push([c, variable(names[j])]));
  coefB.forEach((c, j) => c !== 0 && terms.push([c, variable(inputs[j])]));
  return linear(terms);
}

export function stateEquationRows(ss: StateSpace): Equation[] {
  return ss.states.map((s, i) => eq(variable(s, true), row(ss.A[i], ss.states, ss.B[i], ss.inputs)));
}

export function outputEquationRows(ss: StateSpace): Equation[] {
  return ss.outputs.map((o, i) => eq(variable(o), row(ss.C[i], ss.states, ss.D[i], ss.inputs)));
}
