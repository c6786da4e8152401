/**
 * The elevation profile a grade table implies: h(x) = ∫ sin θ(x) dx, with θ
 * piecewise linear in x (a repeated x is a step). Each piece of one linear θ is
 * integrated by Simpson's rule over sub-intervals short enough that θ changes by at
 * most 0.005 rad across one (error below 1e-12 of the distance); for constant θ it is exact.
 *
 * Cost O(rows + points): one walk along the table, never a search from its start.
 * The points are for the views: at most maxPoints of them. While that allows, there
 * is one at every breakpoint (two at a step) and they are at most step_m apart;
 * otherwise they are evenly spaced and each carries the grade at its own distance.
 */
import type { GradeTable } from './routes.ts';

export interface ProfilePoints {
  distance_m: number[];
  elevation_m: number[];
  grade_pct: number[];
}

/** More than the plot has pixels across; Plotly's cost is mostly per redraw, not per point, below that. */
export const MAX_PROFILE_POINTS = 2000;
const MAX_SIMPSON_DTHETA_RAD = 0.005;

/** Samples the profile from 0 to length_m. */
export function gradeProfile(grade: GradeTable, length_m: number, step_m = 100, maxPoints = MAX_PROFILE_POINTS): ProfilePoints {
  const { distance_m: gx, angle_rad: ga } = grade;
  const rows = gx.length;
  let k = -1; // the table segment in use: gx[k] <= x < gx[k + 1]; only ever moves forward
  const angleAt = (x: number) => {
    if (rows === 0) return 0;
    if (k < 0) return ga[0];
    if (k >= rows - 1) return ga[rows - 1];
    return ga[k] + ((ga[k + 1] - ga[k]) * (x - gx[k])) / (gx[k + 1] - gx[k]);
  };
  /** ∫ sin θ over [u, v] inside segment k. */
  const rise = (u: number, v: number): number => {
    const tu = angleAt(u);
    const tv = angleAt(v);
    const parts = Math.max(1, Math.ceil(Math.abs(tv - tu) / MAX_SIMPSON_DTHETA_RAD));
    let sum = 0;
    for (let j = 0; j < parts; j++) {
      const x0 = u + ((v - u) * j) / parts;
      const x1 = u + ((v - u) * (j + 1)) / parts;
      sum += ((x1 - x0) / 6) * (Math.sin(angleAt(x0)) + 4 * Math.sin(angleAt(0.5 * (x0 + x1))) + Math.sin(angleAt(x1)));
    }
    return sum;
  };
  const out: ProfilePoints = { distance_m: [], elevation_m: [], grade_pct: [] };
  const emit = (x: number, h: number) => {
    out.distance_m.push(x);
    out.elevation_m.push(h);
    out.grade_pct.push(100 * Math.tan(angleAt(x)));
  };
  if (!(length_m > 0)) return out;
  let inner = 0;
  for (let r = 0; r < rows; r++) if (gx[r] > 0 && gx[r] < length_m) inner++;
  const dense = inner + Math.ceil(length_m / step_m) + 1 <= maxPoints;
  const spacing_m = length_m / Math.max(1, maxPoints - 1);
  let h = 0;
  let next = 0; // sparse: index of the next evenly spaced point
  let r = 0; // the next table row to pass
  while (r < rows && !(gx[r] > 0)) r++;
  let a = 0;
  while (a < length_m) {
    const b = r < rows && gx[r] < length_m ? gx[r] : length_m;
    while (k + 1 < rows && gx[k + 1] <= a) k++;
    if (b > a) {
      if (dense) {
        const n = Math.max(1, Math.ceil((b - a) / step_m));
        emit(a, h);
        for (let j = 1; j <= n; j++) {
          const x0 = a + ((b - a) * (j - 1)) / n;
          const x = a + ((b - a) * j) / n;
          h += rise(x0, x);
          emit(x, h);
        }
      } else {
        let at = a;
        while (next < maxPoints) {
          const x = next === maxPoints - 1 ? length_m : next * spacing_m;
          if (x > b) break;
          h += rise(at, x);
          at = x;
          emit(x, h);
          next++;
        }
        h += rise(at, b);
      }
    }
    a = b;
    r++;
    while (r < rows && gx[r] <= a) r++;
  }
  return out;
}
