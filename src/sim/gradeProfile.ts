/**
 * The elevation profile a grade table implies: h(x) = ∫ sin θ(x) dx, with θ
 * piecewise linear in x (a repeated x is a step). Each segment is integrated by
 * Simpson's rule over sub-intervals short enough for the views; for constant θ it
 * is exact.
 */
import type { GradeTable } from './routes.ts';

export interface ProfilePoints {
  distance_m: number[];
  elevation_m: number[];
  grade_pct: number[];
}

/** Samples the profile from 0 to length_m, at every breakpoint and at most step_m apart. */
export function gradeProfile(grade: GradeTable, length_m: number, step_m = 100): ProfilePoints {
  const { distance_m: gx, angle_rad: ga } = grade;
  const angleAt = (x: number, k: number) => {
    if (gx.length === 0) return 0;
    if (k < 0) return ga[0];
    if (k >= gx.length - 1) return ga[gx.length - 1];
    return ga[k] + ((ga[k + 1] - ga[k]) * (x - gx[k])) / (gx[k + 1] - gx[k]);
  };
  // Segment boundaries inside [0, length]: each piece has one linear θ.
  const cuts = [0, ...gx.filter((x) => x > 0 && x < length_m), length_m];
  const out: ProfilePoints = { distance_m: [], elevation_m: [], grade_pct: [] };
  let h = 0;
  for (let c = 0; c + 1 < cuts.length; c++) {
    const a = cuts[c], b = cuts[c + 1];
    if (b <= a) continue;
    // The table segment holding the open interval (a, b).
    let k = -1;
    while (k + 1 < gx.length && gx[k + 1] <= a) k++;
    const n = Math.max(1, Math.ceil((b - a) / step_m));
    for (let j = 0; j <= n; j++) {
      const x = a + ((b - a) * j) / n;
      if (j > 0) {
        const x0 = a + ((b - a) * (j - 1)) / n;
        const xm = 0.5 * (x0 + x);
        h += ((x - x0) / 6) * (Math.sin(angleAt(x0, k)) + 4 * Math.sin(angleAt(xm, k)) + Math.sin(angleAt(x, k)));
      }
      out.distance_m.push(x);
      out.elevation_m.push(h);
      out.grade_pct.push(100 * Math.tan(angleAt(x, k)));
    }
  }
  return out;
}
