/**
 * Number.parseFloat, faster for the plain decimals GPX files hold ("41.4123456",
 * "-81.7", "203.25"), and equal to it on every input:
 *
 * A string of the form -?d+(.d+)? with at most 15 digits is m / 10^k with m < 10^15
 * < 2^53 and k ≤ 15, both exact doubles, so one IEEE division rounds the exact
 * quotient once: the correctly rounded value, which is what parseFloat returns. Any
 * other string (white space, an exponent, more digits, trailing text) goes to
 * parseFloat itself. parseFloat costs ~90 ns a call in V8; three a point were a
 * seventh of a 1 000 000-point import.
 */
const POW10 = [1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15];
const MAX_DIGITS = 15;

export function parseDecimal(s: string): number {
  const n = s.length;
  let at = 0;
  let negative = false;
  if (n > 0 && s.charCodeAt(0) === 45 /* - */) {
    negative = true;
    at = 1;
  }
  let m = 0;
  let digits = 0;
  let fraction = -1; // digits after the point, -1 before it
  for (; at < n; at++) {
    const c = s.charCodeAt(at);
    if (c >= 48 && c <= 57) {
      m = m * 10 + (c - 48);
      digits++;
      if (fraction >= 0) fraction++;
    } else if (c === 46 /* . */ && fraction < 0 && digits > 0) {
      fraction = 0;
    } else {
      return Number.parseFloat(s);
    }
  }
  if (digits === 0 || digits > MAX_DIGITS || fraction === 0) return Number.parseFloat(s);
  const v = fraction > 0 ? m / POW10[fraction] : m;
  return negative ? -v : v;
}
