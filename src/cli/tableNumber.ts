/** How the CLIs print a number in a table for a person to read. */
/**
 * Six significant figures for the table (39.99999999999999 reads 40); --json keeps every digit. Counts stay
 * whole, and a relative error such as 3.3e-12 keeps its exponent.
 */
export function tableNumber(x: number): string {
  if (!Number.isFinite(x) || Number.isInteger(x)) return String(x);
  const a = Math.abs(x);
  if (a !== 0 && (a < 1e-4 || a >= 1e9)) return x.toExponential(3).replace(/\.?0+e/, 'e');
  return String(Number(x.toPrecision(6)));
}
