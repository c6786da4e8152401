/**
 * A small expression tree for the equations the view typesets: bond variables (e₃, ṗ₃),
 * parameter symbols (Jr, α), numbers, sums, products and fractions. It knows nothing of MathML,
 * so the laws and equations can be built and unit-tested here and rendered by any view.
 */
import type { MathSymbol } from './symbols.ts';

export type Expr =
  | { kind: 'id'; base: string; sub?: string; dot?: boolean }
  | { kind: 'num'; value: number }
  | { kind: 'sum'; terms: { sign: 1 | -1; expr: Expr }[] }
  | { kind: 'prod'; factors: Expr[] }
  | { kind: 'frac'; num: Expr; den: Expr }
  /** Σ over an index, for the general junction laws (Σₖ sₖ·eₖ = 0). */
  | { kind: 'sumOver'; index: string; body: Expr };

/** lhs = rhs, or a chain lhs = rhs = more[0] = … (junction equalities). */
export interface Equation {
  lhs: Expr;
  rhs: Expr;
  more?: Expr[];
}

export const id = (base: string, sub?: string | number, dot = false): Expr => ({
  kind: 'id',
  base,
  ...(sub === undefined ? {} : { sub: String(sub) }),
  ...(dot ? { dot } : {}),
});
export const sym = (s: MathSymbol): Expr => id(s.base, s.sub);
export const num = (value: number): Expr => ({ kind: 'num', value });
export const prod = (...factors: Expr[]): Expr => ({ kind: 'prod', factors });
export const frac = (a: Expr, b: Expr): Expr => ({ kind: 'frac', num: a, den: b });
export const sumOver = (index: string, body: Expr): Expr => ({ kind: 'sumOver', index, body });
export const sum = (terms: { sign: 1 | -1; expr: Expr }[]): Expr => (terms.length ? { kind: 'sum', terms } : num(0));
/** −x, or x when sign is +1. */
export const signed = (sign: number, x: Expr): Expr => (sign < 0 ? sum([{ sign: -1, expr: x }]) : x);
export const eq = (lhs: Expr, rhs: Expr, ...more: Expr[]): Equation => (more.length ? { lhs, rhs, more } : { lhs, rhs });

/** "p3" → p with subscript 3; "e12" → e with subscript 12. */
export function variable(name: string, dot = false): Expr {
  const m = /^([a-z]+)(\d+)$/.exec(name);
  return m ? id(m[1], m[2], dot) : id(name, undefined, dot);
}

/** A linear combination Σ c·x with zero coefficients dropped; numbers carry the sign. */
export function linear(terms: [number, Expr][]): Expr {
  const kept = terms.filter(([c]) => c !== 0);
  return sum(kept.map(([c, x]) => ({ sign: c < 0 ? -1 : 1, expr: Math.abs(c) === 1 ? x : prod(num(Math.abs(c)), x) })));
}

/** Plain text of an expression (for tests, titles and accessible labels). */
export function exprText(x: Expr): string {
  switch (x.kind) {
    case 'id':
      return `${x.dot ? 'd' : ''}${x.base}${x.sub ?? ''}${x.dot ? '/dt' : ''}`;
    case 'num':
      return String(x.value);
    case 'sum':
      return x.terms.map((t, i) => `${t.sign < 0 ? (i ? ' − ' : '−') : i ? ' + ' : ''}${exprText(t.expr)}`).join('');
    case 'prod':
      return x.factors.map((f) => (f.kind === 'sum' && f.terms.length > 1 ? `(${exprText(f)})` : exprText(f))).join('·');
    case 'frac':
      return `${wrap(x.num)}/${wrap(x.den)}`;
    case 'sumOver':
      return `Σ_${x.index} ${exprText(x.body)}`;
  }
}

const wrap = (x: Expr) => (x.kind === 'id' || x.kind === 'num' ? exprText(x) : `(${exprText(x)})`);

export function equationText(e: Equation): string {
  return [e.lhs, e.rhs, ...(e.more ?? [])].map(exprText).join(' = ');
}
