/**
 * Grade from elevation. Input: horizontal distance x (m, non-decreasing) and
 * elevation h (m) at each point. Output: the plant's grade table (routes.ts).
 *
 * 1. Resample h on a uniform grid, x_i = i·step_m (the last node is the route's
 *    end), by linear interpolation, so the smoothing weighs metres, not points:
 *    a GPS logging every second puts more points where the bike is slow.
 * 2. Smooth twice with a centred moving average over 2k+1 nodes,
 *    k = round(window_m / (4·step_m)): a triangular kernel about window_m wide.
 *    Within k nodes of an end, the least-squares line through the nearest full
 *    window stands in for the average (Savitzky–Golay order 1), so slopes are not
 *    flattened there. A monotone stretch stays monotone, so a step keeps its
 *    height; the net climb changes only by the smoothing of the end values.
 * 3. θ_i = atan((h_{i+1} − h_{i−1})/(x_{i+1} − x_{i−1})) at each node (one-sided at
 *    the ends), clamped to |θ| ≤ maxAngle_rad, linear between nodes: a continuous
 *    grade, one table point per node, nodes inside runs of equal angle dropped.
 *    (Not a constant angle per interval: short constant segments are where the
 *    plant's adaptive integrator currently goes wrong, see docs/elevation.md.)
 * 4. The road is flat after the last point (a step to 0 there).
 *
 * The table's distance is along the road, s_{i+1} = s_i + √(Δx² + Δh²), because the
 * plant's x is what the wheel rolls and it climbs ∫ sin θ ds, which then matches
 * the profile's Σ Δh to second order in the grid step. It exceeds the horizontal
 * distance by 1/cos θ − 1: 0.02 % at 2 % grade, 0.5 % at 10 %.
 *
 * window_m = 0 means no smoothing: steps 1–2 are skipped and θ = atan(Δh/Δx) is held
 * constant on each interval between distinct input points (a step at each point),
 * which reproduces the input profile exactly.
 */
import type { GradeTable } from '../routes.ts';

/** 200 m: GPS elevation noise of a few metres becomes < 1 % of grade, a 100 m ramp keeps most of its height. */
export const DEFAULT_GRADE_WINDOW_M = 200;
export const DEFAULT_GRADE_STEP_M = 10;

export interface GradeOptions {
  window_m?: number;
  step_m?: number;
}

export interface Profile {
  distance_m: ArrayLike<number>;
  elevation_m: ArrayLike<number>;
}

export interface GradeResult {
  grade: GradeTable;
  /** The profile the angles were taken from (smoothed unless window_m = 0). */
  profile: { distance_m: Float64Array; elevation_m: Float64Array };
  /** Intervals steeper than the plant accepts, clamped. */
  clamped: number;
}

function checkProfile(p: Profile, step_m: number, window_m: number): void {
  const n = p.distance_m.length;
  if (n !== p.elevation_m.length) throw new RangeError(`profile: ${n} distances but ${p.elevation_m.length} elevations`);
  if (n < 2) throw new RangeError(`profile: ${n} point(s); at least two are needed`);
  for (let k = 0; k < n; k++) {
    if (!Number.isFinite(p.distance_m[k]) || !Number.isFinite(p.elevation_m[k])) throw new RangeError(`profile: point ${k} is not finite`);
    if (k > 0 && p.distance_m[k] < p.distance_m[k - 1]) throw new RangeError(`profile: distance decreases at point ${k}`);
  }
  if (!(step_m > 0) || !Number.isFinite(step_m)) throw new RangeError(`step_m must be a positive number (got ${step_m})`);
  if (!(window_m >= 0) || !Number.isFinite(window_m)) throw new RangeError(`window_m must be zero or positive (got ${window_m})`);
}

/** Linear interpolation of h on x_i = x_0 + i·step, with the last node at the end of the route. */
export function resampleUniform(p: Profile, step_m: number): { distance_m: Float64Array; elevation_m: Float64Array } {
  const n = p.distance_m.length;
  const x0 = p.distance_m[0];
  const span = p.distance_m[n - 1] - x0;
  const m = Math.max(1, Math.ceil(span / step_m - 1e-9)) + 1;
  const x = new Float64Array(m);
  const h = new Float64Array(m);
  let j = 0;
  for (let i = 0; i < m; i++) {
    const xi = i === m - 1 ? p.distance_m[n - 1] : x0 + i * step_m;
    while (j < n - 2 && p.distance_m[j + 1] <= xi) j++;
    const xa = p.distance_m[j];
    const xb = p.distance_m[j + 1];
    const t = xb > xa ? Math.min(1, Math.max(0, (xi - xa) / (xb - xa))) : 1;
    x[i] = xi;
    h[i] = p.elevation_m[j] + t * (p.elevation_m[j + 1] - p.elevation_m[j]);
  }
  return { distance_m: x, elevation_m: h };
}

/** Value at node i of the least-squares line through nodes a … b−1 (equal spacing, so x is the index). */
function lineFit(h: Float64Array, a: number, b: number): (i: number) => number {
  const m = b - a;
  const xMean = a + (m - 1) / 2;
  let hMean = 0;
  for (let i = a; i < b; i++) hMean += h[i];
  hMean /= m;
  let sxy = 0;
  let sxx = 0;
  for (let i = a; i < b; i++) {
    sxy += (i - xMean) * (h[i] - hMean);
    sxx += (i - xMean) * (i - xMean);
  }
  const slope = sxx > 0 ? sxy / sxx : 0;
  return (i) => hMean + slope * (i - xMean);
}

/**
 * Savitzky–Golay smoothing of order 1 over 2k+1 nodes: the centred moving average
 * in the interior (prefix sums, O(n)); within k nodes of an end, where the window
 * would stick out, the least-squares line through the 2k+1 nodes nearest that end.
 * Either way a straight profile comes out unchanged, so a steady slope is not
 * flattened at the ends and a flat end stays exactly flat.
 */
export function movingAverage(h: Float64Array, k: number): Float64Array {
  const n = h.length;
  const w = 2 * k + 1;
  if (k === 0 || n < 3) return h.slice();
  const out = new Float64Array(n);
  if (n <= w) {
    const line = lineFit(h, 0, n);
    for (let i = 0; i < n; i++) out[i] = line(i);
    return out;
  }
  const sum = new Float64Array(n + 1);
  for (let i = 0; i < n; i++) sum[i + 1] = sum[i] + h[i];
  for (let i = k; i < n - k; i++) out[i] = (sum[i + k + 1] - sum[i - k]) / w;
  const head = lineFit(h, 0, w);
  const tail = lineFit(h, n - w, n);
  for (let i = 0; i < k; i++) {
    out[i] = head(i);
    out[n - 1 - i] = tail(n - 1 - i);
  }
  return out;
}

/** The profile grades are taken from: resampled and smoothed, or the distinct input points for window 0. */
export function smoothedProfile(p: Profile, options: GradeOptions = {}): { distance_m: Float64Array; elevation_m: Float64Array } {
  const window_m = options.window_m ?? DEFAULT_GRADE_WINDOW_M;
  const step_m = options.step_m ?? DEFAULT_GRADE_STEP_M;
  checkProfile(p, step_m, window_m);
  if (window_m === 0) {
    const xs: number[] = [];
    const hs: number[] = [];
    for (let k = 0; k < p.distance_m.length; k++) {
      // Of points at one distance the last is kept: the elevation the road leaves with.
      if (xs.length > 0 && p.distance_m[k] === xs[xs.length - 1]) hs[hs.length - 1] = p.elevation_m[k];
      else {
        xs.push(p.distance_m[k]);
        hs.push(p.elevation_m[k]);
      }
    }
    return { distance_m: Float64Array.from(xs), elevation_m: Float64Array.from(hs) };
  }
  const grid = resampleUniform(p, step_m);
  const k = Math.round(window_m / (4 * step_m));
  if (k === 0) return grid;
  return { distance_m: grid.distance_m, elevation_m: movingAverage(movingAverage(grid.elevation_m, k), k) };
}

export function gradeFromElevation(p: Profile, maxAngle_rad: number, options: GradeOptions = {}): GradeResult {
  const profile = smoothedProfile(p, options);
  const clamp = { count: 0 };
  const limit = (theta: number): number => {
    if (Math.abs(theta) <= maxAngle_rad) return theta;
    clamp.count++;
    return Math.sign(theta) * maxAngle_rad;
  };
  const grade = (options.window_m ?? DEFAULT_GRADE_WINDOW_M) === 0 ? stepTable(profile, limit) : nodeTable(profile, limit);
  return { grade, profile, clamped: clamp.count };
}

type Limit = (theta: number) => number;

/** Smoothed profile: θ at each node from the centred difference, linear between nodes. */
function nodeTable({ distance_m: x, elevation_m: h }: GradeResult['profile'], limit: Limit): GradeTable {
  const n = x.length;
  const theta = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    const a = Math.max(0, i - 1);
    const b = Math.min(n - 1, i + 1);
    theta[i] = limit(Math.atan((h[b] - h[a]) / (x[b] - x[a])));
  }
  const distance: number[] = [];
  const angle: number[] = [];
  let s = x[0]; // along the road
  for (let i = 0; i < n; i++) {
    if (i > 0) s += Math.hypot(x[i] - x[i - 1], h[i] - h[i - 1]);
    // Inside a run of equal angles a node says nothing the line does not.
    if (i > 0 && i < n - 1 && theta[i - 1] === theta[i] && theta[i] === theta[i + 1]) continue;
    distance.push(s);
    angle.push(theta[i]);
  }
  return flatAfterEnd(distance, angle);
}

/** Unsmoothed profile: θ constant on each interval between input points, a step at each point. */
function stepTable({ distance_m: x, elevation_m: h }: GradeResult['profile'], limit: Limit): GradeTable {
  const distance: number[] = [x[0]];
  const angle: number[] = [];
  let last = 0;
  let s = x[0]; // along the road
  for (let i = 0; i + 1 < x.length; i++) {
    const dx = x[i + 1] - x[i];
    const theta = limit(Math.atan((h[i + 1] - h[i]) / dx));
    if (angle.length === 0) angle.push(theta);
    else if (theta !== last) {
      distance.push(s, s);
      angle.push(last, theta);
    }
    s += dx / Math.cos(theta);
    last = theta;
  }
  distance.push(s);
  angle.push(last);
  return flatAfterEnd(distance, angle);
}

/** The plant holds the last angle beyond the table; past the route's end the road is flat. */
function flatAfterEnd(distance: number[], angle: number[]): GradeTable {
  if (angle[angle.length - 1] !== 0) {
    distance.push(distance[distance.length - 1]);
    angle.push(0);
  }
  return { distance_m: distance, angle_rad: angle };
}
