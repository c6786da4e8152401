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
 *
 * Resolution and bounds (docs/route-format.md). The grid has at most MAX_GRID_NODES
 * nodes: a route longer than (MAX_GRID_NODES − 1)·step_m gets a coarser step, and the
 * window widens to at least 4 steps so it still smooths. With tolerance_rad > 0 the
 * node table keeps only the rows a piecewise-linear θ needs to stay within
 * tolerance_rad of every node's angle (mergeRows: one pass, O(n)); 0 keeps every node
 * whose angle differs from a neighbour's (the library routes, pinned bit for bit).
 * So a smoothed table has at most 1000/step_m rows a kilometre and MAX_GRID_NODES + 1
 * in all; an unsmoothed one at most two rows per distinct input point. Every step is
 * O(points + nodes).
 */
import type { GradeTable } from '../routeTypes.ts';

/** 200 m: GPS elevation noise of a few metres becomes < 1 % of grade, a 100 m ramp keeps most of its height. */
export const DEFAULT_GRADE_WINDOW_M = 200;
export const DEFAULT_GRADE_STEP_M = 10;
/** 2 000 km at the 10 m step; 20 000 km get a 100 m step. */
export const MAX_GRID_NODES = 200_001;

export interface GradeOptions {
  window_m?: number;
  step_m?: number;
  /** Rows are merged while θ stays within this of every dropped node (rad); 0: only equal angles. */
  tolerance_rad?: number;
}

export interface Profile {
  distance_m: ArrayLike<number>;
  elevation_m: ArrayLike<number>;
}

export interface GradeResult {
  grade: GradeTable;
  /** The grid step and window used: larger than asked for on a route too long for MAX_GRID_NODES. */
  step_m: number;
  window_m: number;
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

/** The grid step and window for a route of this span: the asked ones, coarsened to keep MAX_GRID_NODES. */
export function gridFor(span_m: number, options: GradeOptions = {}): { step_m: number; window_m: number } {
  const window_m = options.window_m ?? DEFAULT_GRADE_WINDOW_M;
  const asked = options.step_m ?? DEFAULT_GRADE_STEP_M;
  // resampleUniform makes ceil(span/step) + 1 nodes.
  if (!(Math.ceil(span_m / asked - 1e-9) + 1 > MAX_GRID_NODES)) return { step_m: asked, window_m };
  const step_m = span_m / (MAX_GRID_NODES - 1);
  return { step_m, window_m: window_m === 0 ? 0 : Math.max(window_m, 4 * step_m) };
}

/** The profile grades are taken from: resampled and smoothed, or the distinct input points for window 0. */
export function smoothedProfile(p: Profile, options: GradeOptions = {}): { distance_m: Float64Array; elevation_m: Float64Array } {
  checkProfile(p, options.step_m ?? DEFAULT_GRADE_STEP_M, options.window_m ?? DEFAULT_GRADE_WINDOW_M);
  const n = p.distance_m.length;
  const { step_m, window_m } = gridFor(p.distance_m[n - 1] - p.distance_m[0], options);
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
  const tolerance_rad = options.tolerance_rad ?? 0;
  if (!(tolerance_rad >= 0) || !Number.isFinite(tolerance_rad)) throw new RangeError(`tolerance_rad must be zero or positive (got ${tolerance_rad})`);
  const profile = smoothedProfile(p, options);
  const grid = gridFor(p.distance_m[p.distance_m.length - 1] - p.distance_m[0], options);
  const clamp = { count: 0 };
  const limit = (theta: number): number => {
    if (Math.abs(theta) <= maxAngle_rad) return theta;
    clamp.count++;
    return Math.sign(theta) * maxAngle_rad;
  };
  const grade = grid.window_m === 0 ? stepTable(profile, limit) : nodeTable(profile, limit, tolerance_rad);
  return { grade, profile, clamped: clamp.count, ...grid };
}

type Limit = (theta: number) => number;

/** Smoothed profile: θ at each node from the centred difference, linear between nodes. */
function nodeTable({ distance_m: x, elevation_m: h }: GradeResult['profile'], limit: Limit, tolerance_rad: number): GradeTable {
  const n = x.length;
  const theta = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    const a = Math.max(0, i - 1);
    const b = Math.min(n - 1, i + 1);
    theta[i] = limit(Math.atan((h[b] - h[a]) / (x[b] - x[a])));
  }
  const distance: number[] = [];
  const angle: number[] = [];
  if (tolerance_rad > 0) {
    const s = new Float64Array(n); // along the road
    s[0] = x[0];
    for (let i = 1; i < n; i++) s[i] = s[i - 1] + Math.hypot(x[i] - x[i - 1], h[i] - h[i - 1]);
    for (const i of mergeRows(s, theta, tolerance_rad)) {
      distance.push(s[i]);
      angle.push(theta[i]);
    }
    return flatAfterEnd(distance, angle);
  }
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

/**
 * The nodes to keep so that θ drawn straight between kept nodes is within tol of θ at
 * every dropped node (and so, θ being linear between nodes, everywhere). Greedy from
 * each kept node a: the slopes of the lines from a that pass within tol of the nodes
 * seen so far form an interval [lo, hi]; node j can end the segment while the line
 * a → j has a slope in it. Each node enters the interval once: O(n). x increasing.
 */
export function mergeRows(x: ArrayLike<number>, theta: ArrayLike<number>, tol: number): number[] {
  const n = x.length;
  const kept = [0];
  let a = 0;
  let lo = -Infinity;
  let hi = Infinity;
  for (let j = 1; j < n; j++) {
    const dx = x[j] - x[a];
    const slope = (theta[j] - theta[a]) / dx;
    if (j > a + 1 && !(slope >= lo && slope <= hi)) {
      // j is out of reach from a: the segment ends at j − 1, which starts the next.
      a = j - 1;
      kept.push(a);
      lo = -Infinity;
      hi = Infinity;
      j--;
      continue;
    }
    lo = Math.max(lo, (theta[j] - tol - theta[a]) / dx);
    hi = Math.min(hi, (theta[j] + tol - theta[a]) / dx);
  }
  if (kept[kept.length - 1] !== n - 1) kept.push(n - 1);
  return kept;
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
