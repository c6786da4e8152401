/**
 * The sweep form's value lists as typed: "50:120:5" (from, to, step, both ends included),
 * "1.2, 1.8, 2.4" or "off, always, stops". Numbers stay numbers, names stay names; a range
 * is rounded to its step's decimals so 1.2:1.8:0.2 gives 1.2, 1.4, 1.6, 1.8 and not 1.5999….
 * A mistake is a message naming it, never a guess.
 */
import type { SweepValue } from '../../sim/sweep/types.ts';

/** A single axis typed as a range may ask for at most this many values. */
export const MAX_AXIS_VALUES = 10_000;

const decimals = (s: string) => (s.includes('.') ? s.split('.')[1].replace(/e.*$/i, '').length : 0);
const isNumber = (s: string) => /^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$/i.test(s);

export function parseAxisValues(text: string): SweepValue[] | string {
  const t = text.trim();
  if (t === '') return 'give values: a list (1, 2, 3) or a range from:to:step (50:120:5)';
  const range = /^([^:,]+):([^:,]+):([^:,]+)$/.exec(t);
  if (range) {
    const [a, b, s] = range.slice(1).map((x) => x.trim());
    if (![a, b, s].every(isNumber)) return `"${t}" is not from:to:step with three numbers`;
    const from = Number(a), to = Number(b), step = Number(s);
    if (!(step > 0)) return `the step of "${t}" must be above 0`;
    if (to < from) return `"${t}" runs backwards: from must not be above to`;
    const n = Math.floor((to - from) / step + 1e-9) + 1;
    if (n > MAX_AXIS_VALUES) return `"${t}" gives ${n} values; at most ${MAX_AXIS_VALUES} on one axis`;
    const d = Math.max(decimals(a), decimals(s));
    return Array.from({ length: n }, (_, k) => Number((from + k * step).toFixed(Math.min(d, 12))));
  }
  const parts = t.split(',').map((x) => x.trim());
  if (parts.some((p) => p === '')) return `"${t}" has an empty item`;
  if (parts.length > MAX_AXIS_VALUES) return `${parts.length} values; at most ${MAX_AXIS_VALUES} on one axis`;
  const values = parts.map((p) => (isNumber(p) ? Number(p) : p));
  const names = values.filter((v) => typeof v === 'string') as string[];
  const bad = names.find((n) => !/^[a-z][\w:.%/+-]*$/i.test(n));
  if (bad !== undefined) return `"${bad}" is neither a number nor a name`;
  if (new Set(values).size !== values.length) return `"${t}" lists a value twice`;
  return values;
}

/** A range typed as "lo:hi" for random and Latin-hypercube samples. */
export function parseRange(text: string): { lo: number; hi: number } | string {
  const m = /^\s*([^:]+):([^:]+)\s*$/.exec(text);
  if (!m || !isNumber(m[1].trim()) || !isNumber(m[2].trim())) return `"${text.trim()}" is not lo:hi with two numbers`;
  const lo = Number(m[1]), hi = Number(m[2]);
  if (hi < lo) return `"${text.trim()}": lo must not be above hi`;
  return { lo, hi };
}

/** The inverse, for a form filled from a share link: a list as typed. */
export const axisText = (values: readonly SweepValue[]) => values.join(', ');
