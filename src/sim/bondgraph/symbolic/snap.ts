/**
 * Round-off zeros: the numeric elimination (derive.ts) leaves entries such as 3.6×10⁻¹² where the
 * exact answer is 0 (two paths of the same product cancel in floating point). The page shows an
 * entry as 0 when |a| ≤ ROUND_OFF_TOLERANCE · max|A| over the same matrix. Why 1e-10: elimination
 * round-off is a few ε ≈ 2.2e-16 times the largest product that cancels, so 1e-10 is about six
 * orders above it, while the smallest physical entry of the shipped graphs relative to its matrix
 * (figure 4.15's battery coupling, 2.8e-7 against 2.07) is three orders above the tolerance. The
 * symbolic form settles it where it exists: a structural zero there is an exact 0 (the tests check
 * that every structural zero falls under this tolerance).
 */
export const ROUND_OFF_TOLERANCE = 1e-10;

export interface Snapped {
  matrix: number[][];
  /** The entries set to 0, with the value they had. */
  snapped: { row: number; col: number; value: number }[];
}

export function snapRoundOff(a: readonly (readonly number[])[]): Snapped {
  let scale = 0;
  for (const r of a) for (const v of r) scale = Math.max(scale, Math.abs(v));
  const tol = ROUND_OFF_TOLERANCE * scale;
  const snapped: Snapped['snapped'] = [];
  const matrix = a.map((r, i) =>
    r.map((v, j) => {
      if (v !== 0 && Math.abs(v) <= tol) {
        snapped.push({ row: i, col: j, value: v });
        return 0;
      }
      return v;
    }),
  );
  return { matrix, snapped };
}
