/**
 * Number.parseFloat, faster for the plain decimals GPX files hold ("41.4123456",
 * "-81.7", "203.25", "-89.82035066714288"), and equal to it on every input:
 *
 * A string of the form -?d+(.d+)? whose digits, read as one integer m, make m < 2^53,
 * with k ≤ 22 digits after the point, is m / 10^k where m and 10^k are both exact
 * doubles (10^22 is the largest power of ten that is), so one IEEE division rounds the
 * exact quotient once: the correctly rounded value, which is what parseFloat returns.
 * m is summed digit by digit in doubles, exactly while it stays below 2^53; a sum that
 * reaches 2^53 may be inexact, and goes to parseFloat with every other string (white
 * space, an exponent, trailing text). So do the 16-digit coordinates JavaScript's own
 * String(number) writes, whenever m < 2^53. parseFloat costs ~90 ns a call in V8;
 * three a point were a seventh of a 1 000 000-point import.
 */
const POW10 = [1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22];
const MAX_FRACTION_DIGITS = 22;
const TWO_53 = 2 ** 53;

export function parseDecimal(s: string): number {
  const n = s.length;
  let at = 0;
  let negative = false;
  if (n > 0 && s.charCodeAt(0) === 45 /* - */) {
    negative = true;
    at = 1;
  }
  let m = 0;
  const first = at;
  // Integer part.
  for (; at < n; at++) {
    const d = s.charCodeAt(at) - 48;
    if (d < 0 || d > 9) break;
    m = m * 10 + d;
  }
  if (at === first) return Number.parseFloat(s); // no digit before the point ('.5', '-', '')
  let fraction = 0;
  if (at < n) {
    if (s.charCodeAt(at) !== 46 /* . */) return Number.parseFloat(s);
    at++;
    const start = at;
    for (; at < n; at++) {
      const d = s.charCodeAt(at) - 48;
      if (d < 0 || d > 9) return Number.parseFloat(s);
      m = m * 10 + d;
    }
    fraction = at - start;
    if (fraction === 0 || fraction > MAX_FRACTION_DIGITS) return Number.parseFloat(s); // '5.', or 10^k inexact
  }
  if (!(m < TWO_53)) return Number.parseFloat(s);
  const v = fraction > 0 ? m / POW10[fraction] : m;
  return negative ? -v : v;
}
