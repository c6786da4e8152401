/**
 * A linear combination Σ cₖ·vₖ whose coefficients are mathjs expression trees in the parameter
 * symbols, the unit the symbolic derivation works in: every bond effort and flow is such a form over
 * the states x, the inputs u and the state derivatives ẋ (which derivative causality brings in).
 * A missing key is a structural zero, so what is exactly zero stays exactly zero. Trees are built
 * node by node (never parsed from text), so no file content ever reaches the mathjs parser.
 */
import { ConstantNode, OperatorNode, type MathNode } from 'mathjs';

export type Coef = MathNode;
export type LinearForm = Map<string, Coef>;

export const one = (): Coef => new ConstantNode(1);
export const constant = (v: number): Coef => (v < 0 ? neg(new ConstantNode(-v)) : new ConstantNode(v));

export function isOne(c: Coef): boolean {
  return c.type === 'ConstantNode' && (c as unknown as { value: number }).value === 1;
}

export function neg(c: Coef): Coef {
  if (c.type === 'OperatorNode' && (c as OperatorNode).fn === 'unaryMinus') return (c as OperatorNode).args[0];
  return new OperatorNode('-', 'unaryMinus', [c]);
}

export function times(a: Coef, b: Coef): Coef {
  if (isOne(a)) return b;
  if (isOne(b)) return a;
  return new OperatorNode('*', 'multiply', [a, b]);
}

export function over(a: Coef, b: Coef): Coef {
  if (isOne(b)) return a;
  return new OperatorNode('/', 'divide', [a, b]);
}

export function plus(a: Coef, b: Coef): Coef {
  if (b.type === 'OperatorNode' && (b as OperatorNode).fn === 'unaryMinus') return new OperatorNode('-', 'subtract', [a, (b as OperatorNode).args[0]]);
  return new OperatorNode('+', 'add', [a, b]);
}

/** The form `coef·key`. */
export const term = (key: string, coef: Coef = one()): LinearForm => new Map([[key, coef]]);

/** Σ signs[i]·forms[i]·factor. */
export function combine(parts: { form: LinearForm; factor?: Coef; sign?: 1 | -1 }[]): LinearForm {
  const out: LinearForm = new Map();
  for (const { form, factor, sign = 1 } of parts) {
    for (const [k, c0] of form) {
      let c = factor ? times(factor, c0) : c0;
      if (sign < 0) c = neg(c);
      const prev = out.get(k);
      out.set(k, prev ? plus(prev, c) : c);
    }
  }
  return out;
}

export const scaled = (form: LinearForm, factor: Coef, sign: 1 | -1 = 1): LinearForm => combine([{ form, factor, sign }]);

/** Number of nodes in a tree, to bound what simplify is given. */
export function nodeCount(c: Coef): number {
  let n = 0;
  c.traverse(() => {
    n++;
  });
  return n;
}
