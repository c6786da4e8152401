/**
 * Summary of an elevation profile, as ride apps and the thesis's Table 7.1 give it:
 *
 *   climb = Σ max(0, h_{i+1} − h_i),   descent = Σ max(0, h_i − h_{i+1})      (m)
 *
 * Taken on the smoothed profile (gradeFromElevation.ts) unless window_m = 0:
 * on raw GPS elevations the sums mostly count noise.
 */
import { smoothedProfile, type GradeOptions, type Profile } from './gradeFromElevation.ts';

export interface ProfileStats {
  distance_m: number;
  min_m: number;
  max_m: number;
  climb_m: number;
  descent_m: number;
}

export function profileStats(p: Profile, options: GradeOptions = {}): ProfileStats {
  const { distance_m: x, elevation_m: h } = smoothedProfile(p, options);
  let min_m = h[0];
  let max_m = h[0];
  let climb_m = 0;
  let descent_m = 0;
  for (let i = 1; i < h.length; i++) {
    const dh = h[i] - h[i - 1];
    if (dh > 0) climb_m += dh;
    else descent_m -= dh;
    min_m = Math.min(min_m, h[i]);
    max_m = Math.max(max_m, h[i]);
  }
  return { distance_m: x[x.length - 1] - x[0], min_m, max_m, climb_m, descent_m };
}
