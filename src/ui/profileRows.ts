/**
 * Which rows of an elevation/grade profile the profile plot draws. Linear in the rows.
 */

export interface Profile {
  distance_m: number[];
  elevation_m: number[];
  grade_pct: number[];
}

/**
 * The plot is about a thousand pixels wide: more points only cost Plotly time (about
 * 480 ms for 20 000 on a loaded machine, in one task). A longer profile is drawn by
 * buckets, each keeping its lowest and highest elevation and its steepest grade, so
 * the climbs, dips and steep pieces still show; hover and drag map back to profile rows.
 */
export const MAX_DRAWN_PROFILE_POINTS = 2000;

/** Indices (ascending) of the profile rows drawn: all of them up to the bound, else per bucket its extremes. */
export function drawnRows(p: Profile, max = MAX_DRAWN_PROFILE_POINTS): number[] {
  const n = p.distance_m.length;
  if (n <= max) return Array.from({ length: n }, (_, k) => k);
  const buckets = Math.floor((max - 2) / 3);
  const keep = new Set<number>([0, n - 1]);
  for (let b = 0; b < buckets; b++) {
    const from = Math.floor((b * n) / buckets);
    const to = Math.floor(((b + 1) * n) / buckets);
    let lo = from, hi = from, steep = from;
    for (let k = from + 1; k < to; k++) {
      if (p.elevation_m[k] < p.elevation_m[lo]) lo = k;
      if (p.elevation_m[k] > p.elevation_m[hi]) hi = k;
      if (Math.abs(p.grade_pct[k]) > Math.abs(p.grade_pct[steep])) steep = k;
    }
    keep.add(lo).add(hi).add(steep);
  }
  return [...keep].sort((a, b) => a - b);
}
