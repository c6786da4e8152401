/**
 * Transfer functions in symbols, G(s) = C(sI − A)⁻¹B + D = N(s)/Δ(s), from determinants of
 * polynomial matrices in s (see symbolicTransfer), each coefficient simplified by mathjs
 * `rationalize`. (LeVerrier's recurrence, which ../transfer.ts uses on numbers, divides by k at
 * each step and left mathjs with nested fractions it could not reduce.) Laplace expansion is n!
 * products, so this is done for up to SYMBOLIC_TRANSFER_STATES states; beyond, the numeric
 * polynomial stands alone. Δ is monic only after dividing by nothing: its leading coefficient is 1.
 */
import { ConstantNode, rationalize, simplify, type MathNode } from 'mathjs';
import { nodeCount, plus, times, constant, type Coef } from './linearForm.ts';
import type { SymbolicStateSpace } from './stateSpace.ts';

export const SYMBOLIC_TRANSFER_STATES = 4;

export interface SymbolicTransfer {
  /** Highest power of s first, as in ../transfer.ts. */
  numerator: MathNode[];
  denominator: MathNode[];
}

const isZero = (c: Coef) => c.type === 'ConstantNode' && Number((c as ConstantNode).value) === 0;

/** rationalize puts the coefficient over one denominator; simplify then collects the like monomials it leaves (LA²·Rb·J − Rb·LA²·J). */
function tidy(c: Coef): MathNode {
  if (nodeCount(c) > 4000) return c;
  try {
    return simplify(rationalize(c));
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

type Poly = Coef[]; // lowest power of s first

const ZERO = (): Coef => new ConstantNode(0);
function polyAdd(a: Poly, b: Poly, sign: 1 | -1 = 1): Poly {
  return Array.from({ length: Math.max(a.length, b.length) }, (_, k) => {
    const x = a[k] ?? ZERO();
    const y = b[k] ?? ZERO();
    return sign > 0 ? add(x, y) : add(x, mul(constant(-1), y));
  });
}
function polyMul(a: Poly, b: Poly): Poly {
  const out: Poly = Array.from({ length: a.length + b.length - 1 }, ZERO);
  a.forEach((x, i) => b.forEach((y, j) => (out[i + j] = add(out[i + j], mul(x, y)))));
  return out;
}

/** det of a matrix of polynomials by Laplace expansion along the first row (n ≤ 4: at most 24 products). */
function det(m: Poly[][]): Poly {
  const n = m.length;
  if (n === 0) return [constant(1)];
  if (n === 1) return m[0][0];
  let total: Poly = [ZERO()];
  for (let j = 0; j < n; j++) {
    const minor = m.slice(1).map((row) => row.filter((_, c) => c !== j));
    total = polyAdd(total, polyMul(m[0][j], det(minor)), j % 2 === 0 ? 1 : -1);
  }
  return total;
}

/**
 * Δ(s) = det(sI − A) and N(s) = det(sI − A + b·c) − Δ(s) + d·Δ(s) (the matrix determinant lemma:
 * det(sI − A + b c) = Δ(s)·(1 + c(sI − A)⁻¹b)), with b = B's column, c = C's row, d = D's entry,
 * expanded as polynomials in s whose coefficients are trees in the parameters, each rationalized.
 */
export function symbolicTransfer(sym: SymbolicStateSpace, input: number, output: number): SymbolicTransfer {
  const n = sym.A.length;
  if (n > SYMBOLIC_TRANSFER_STATES) throw new Error(`${n} states: symbolic transfer functions are written for up to ${SYMBOLIC_TRANSFER_STATES}`);
  const entry = (i: number, j: number, extra?: Coef): Poly => {
    let c0: Coef = mul(constant(-1), sym.A[i][j]);
    if (extra) c0 = add(c0, extra);
    return i === j ? [c0, constant(1)] : [c0];
  };
  const sIA = sym.A.map((row, i) => row.map((_, j) => entry(i, j)));
  const coupled = sym.A.map((row, i) => row.map((_, j) => entry(i, j, mul(sym.B[i][input], sym.C[output][j]))));
  const delta = det(sIA);
  const num = polyAdd(polyAdd(det(coupled), delta, -1), delta.map((c) => mul(sym.D[output][input], c)));
  const high = (p: Poly) => {
    const t = p.map(tidy).reverse();
    while (t.length > 1 && isZero(t[0])) t.shift();
    return t;
  };
  return { numerator: high(num), denominator: high(delta) };
}
