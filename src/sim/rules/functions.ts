/**
 * The functions an expression may call. Each is total on the values it accepts and names the
 * value it refuses, so no NaN or infinity leaves an evaluation:
 *
 *   min(a, b, …), max(a, b, …)      at least two arguments, one dimension
 *   abs(x), sign(x) ∈ {−1, 0, 1}
 *   sqrt(x)  x ≥ 0        exp(x)  finite result     log(x)  x > 0 (natural)
 *   tanh(x)
 *   clamp(x, lo, hi)  lo ≤ hi           sat(x, limit) = clamp(x, −limit, limit), limit ≥ 0
 *   if(condition, a, b)                 only the chosen branch is evaluated
 *
 * (if is handled by the evaluator itself; it is listed here for its arity.)
 */
import { describeDimension, type Dimension } from './units.ts';

export interface FunctionDef {
  readonly minArgs: number;
  readonly maxArgs: number;
  /** 'same': arguments share one dimension and so does the result; 'keep': result has the first
   * argument's dimension; 'plain': result is a plain number. */
  readonly dims: 'same' | 'keep' | 'plain' | 'branch';
  /** Returns the value, or a string naming why the arguments are refused. */
  readonly apply: (args: readonly number[]) => number | string;
}

const fn = (minArgs: number, maxArgs: number, dims: FunctionDef['dims'], apply: FunctionDef['apply']): FunctionDef => ({
  minArgs,
  maxArgs,
  dims,
  apply,
});

export const FUNCTIONS: ReadonlyMap<string, FunctionDef> = new Map<string, FunctionDef>([
  ['min', fn(2, 8, 'same', (a) => Math.min(...a))],
  ['max', fn(2, 8, 'same', (a) => Math.max(...a))],
  ['abs', fn(1, 1, 'keep', ([x]) => Math.abs(x))],
  ['sign', fn(1, 1, 'plain', ([x]) => (x > 0 ? 1 : x < 0 ? -1 : 0))],
  ['sqrt', fn(1, 1, 'plain', ([x]) => (x >= 0 ? Math.sqrt(x) : `sqrt of a negative number (${x})`))],
  ['exp', fn(1, 1, 'plain', ([x]) => Math.exp(x))],
  ['log', fn(1, 1, 'plain', ([x]) => (x > 0 ? Math.log(x) : `log of a number that is not positive (${x})`))],
  ['tanh', fn(1, 1, 'plain', ([x]) => Math.tanh(x))],
  ['clamp', fn(3, 3, 'same', ([x, lo, hi]) => (lo <= hi ? Math.min(Math.max(x, lo), hi) : `clamp with lo ${lo} above hi ${hi}`))],
  ['sat', fn(2, 2, 'same', ([x, lim]) => (lim >= 0 ? Math.min(Math.max(x, -lim), lim) : `sat with a negative limit (${lim})`))],
  ['if', fn(3, 3, 'branch', () => 'if is evaluated lazily')],
]);

export function dimensionWords(dim: Dimension): string {
  return describeDimension(dim);
}
