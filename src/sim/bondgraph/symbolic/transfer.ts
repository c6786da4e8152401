/**
 * Transfer functions in symbols, G(s) = C(sI − A)⁻¹B + D = N(s)/Δ(s), by Faddeev–LeVerrier on the
 * symbolic A (the same recurrence as ../transfer.ts, on mathjs trees): M₁ = 1, cₖ = −tr(A·Mₖ)/k,
 * Mₖ₊₁ = A·Mₖ + cₖ·1; Δ(s) = sⁿ + c₁sⁿ⁻¹ + … + cₙ and N's coefficient of sⁿ⁻ᵏ is C·Mₖ·B + D·cₖ
 * (D alone for sⁿ). Each coefficient is simplified by mathjs `rationalize`. The expressions grow
 * with every power of n, so this is done for up to SYMBOLIC_TRANSFER_STATES states; beyond, the
 * numeric polynomial stands alone.
 */
import { ConstantNode, rationalize, simplify, type MathNode } from 'mathjs';
import { nodeCount, over, plus, times, constant, type Coef } from './linearForm.ts';
import type { SymbolicStateSpace } from './stateSpace.ts';

export const SYMBOLIC_TRANSFER_STATES = 4;

export interface SymbolicTransfer {
  /** Highest power of s first, as in ../transfer.ts. */
  numerator: MathNode[];
  denominator: MathNode[];
}

const isZero = (c: Coef) => c.type === 'ConstantNode' && Number((c as ConstantNode).value) === 0;

function tidy(c: Coef): MathNode {
  if (nodeCount(c) > 4000) return c;
  try {
    return rationalize(c);
  } catch {
    return simplify(c);
  }
}

function add(a: Coef, b: Coef): Coef {
  if (isZero(a)) return b;
  if (isZero(b)) return a;
  return plus(a, b);
}

function mul(a: Coef, b: Coef): Coef {
  if (isZero(a) || isZero(b)) return new ConstantNode(0);
  return times(a, b);
}

export function symbolicTransfer(sym: SymbolicStateSpace, input: number, output: number): SymbolicTransfer {
  const n = sym.A.length;
  if (n > SYMBOLIC_TRANSFER_STATES) throw new Error(`${n} states: symbolic transfer functions are written for up to ${SYMBOLIC_TRANSFER_STATES}`);
  const A = sym.A;
  const c: Coef[] = [constant(1)];
  const num: Coef[] = [sym.D[output][input]];
  let M: Coef[][] = Array.from({ length: n }, (_, i) => Array.from({ length: n }, (_, j) => constant(i === j ? 1 : 0)));
  for (let k = 1; k <= n; k++) {
    const AM = A.map((row, i) => M[0].map((_, j) => tidy(row.reduce<Coef>((s, a, l) => add(s, mul(a, M[l][j])), new ConstantNode(0)))));
    let tr: Coef = new ConstantNode(0);
    for (let i = 0; i < n; i++) tr = add(tr, AM[i][i]);
    const ck = tidy(mul(constant(-1), over(tr, constant(k))));
    // C·Mₖ·B + D·cₖ₋₁ pairs with sⁿ⁻ᵏ; here M is Mₖ and c[k−1] its partner from the step before.
    let v: Coef = mul(sym.D[output][input], ck);
    for (let i = 0; i < n; i++) for (let l = 0; l < n; l++) v = add(v, mul(mul(sym.C[output][i], M[i][l]), sym.B[l][input]));
    num.push(tidy(v));
    c.push(ck);
    M = AM.map((row, i) => row.map((x, j) => (i === j ? tidy(add(x, ck)) : x)));
  }
  return { numerator: num.map(tidy), denominator: c };
}
