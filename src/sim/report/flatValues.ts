/**
 * Values equal but for floating-point noise are drawn as equal. Two results of the same ride
 * computed along different paths (a setting that does not act, a different order of sums)
 * differ by round-off: about 1e-12 relative after the integrator's thousands of steps (rtol 1e-10,
 * each step adding ~1e-16). Plotted as they are, a chart zooms into that noise: five y ticks all
 * reading "14.19", a zigzag, a gain map coloured deep red and blue on a ±1e-11 % scale.
 *
 * Tolerance: a relative 1e-9 (SAME_REL_TOL). It is a thousand times the round-off above, and a
 * hundred thousand times below the 4 significant digits a chart or table shows (1e-4), so a
 * difference it hides is one no display could show and no ride could measure (1e-9 of 14 mi is
 * 23 µm). Values within it of each other are one value: a flat line with a y range around it,
 * and a gain of exactly 0 % on a neutral colour scale.
 */
export const SAME_REL_TOL = 1e-9;

/** a and b are the same value but for round-off (both zero counts as the same). */
export function sameValue(a: number, b: number): boolean {
  return Math.abs(a - b) <= SAME_REL_TOL * Math.max(Math.abs(a), Math.abs(b));
}

/**
 * The values' common value when all are the same within SAME_REL_TOL (their mean), else undefined.
 * Nulls (no run, a failed run) are skipped; no values at all is undefined.
 */
export function flatValue(values: readonly (number | null)[]): number | undefined {
  const xs = values.filter((v): v is number => v !== null && Number.isFinite(v));
  if (xs.length === 0) return undefined;
  const lo = Math.min(...xs), hi = Math.max(...xs);
  if (!sameValue(lo, hi)) return undefined;
  return xs.reduce((s, x) => s + x, 0) / xs.length;
}

/** A flat value's axis range: ±5 % of it (±1 around 0), so its ticks read as distinct numbers around the line. */
export function flatRange(v: number): [number, number] {
  const d = v === 0 ? 1 : Math.abs(v) * 0.05;
  return [v - d, v + d];
}

/**
 * How a series is drawn: its values with a flat one snapped to its common value, and the axis
 * range to fix (undefined: the chart's own autorange, for values that really differ).
 */
export function drawnSeries(values: readonly (number | null)[]): { values: (number | null)[]; range?: [number, number] } {
  const flat = flatValue(values);
  if (flat === undefined) return { values: [...values] };
  return { values: values.map((v) => (v === null || !Number.isFinite(v) ? v : flat)), range: flatRange(flat) };
}

/** The gain of `with` over `without` in %: exactly 0 when the two are the same within SAME_REL_TOL. */
export function gainPct(withValue: number, without: number): number {
  if (sameValue(withValue, without)) return 0;
  return ((withValue - without) / Math.abs(without)) * 100;
}

/**
 * A gain map's colour range: symmetric about 0 (0 % is the scale's neutral middle) out to the
 * largest gain shown; when every gain is 0 %, a ±1 % scale, so the map is the neutral colour.
 */
export function gainColourRange(gains: readonly (number | null)[]): [number, number] {
  const m = Math.max(0, ...gains.filter((g): g is number => g !== null && Number.isFinite(g)).map(Math.abs));
  return m === 0 ? [-1, 1] : [-m, m];
}
