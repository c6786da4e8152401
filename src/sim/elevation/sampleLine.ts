/**
 * Where along a line to look up elevations. A drawn route has a vertex at each
 * click, often kilometres apart; the ground between them is what the rider climbs.
 * So every leg longer than the spacing s gets interior points, equally spaced on the
 * great circle between its ends, and a dense GPS track is thinned to about one
 * lookup per s:
 *
 *   leg k → k+1 of length d > s:  n = ⌈d/s⌉ pieces, interior points at t = i/n, i = 1…n−1,
 *                                 spacing d/n ≤ s (both vertices are kept as samples)
 *   vertex k is a sample when it is the first or the last, or when skipping it would
 *   leave a gap over s (distance from the last sample to vertex k+1 > s).
 *
 * So no two consecutive samples are more than s apart. Points on the great circle:
 * the spherical interpolation of the two unit vectors (slerp) at fraction t of their
 * angle δ = d/R, which lies t·d along the haversine distance (geodesy.ts, same sphere):
 *
 *   p(t) = [sin((1−t)δ)·a + sin(tδ)·b] / sin δ
 *
 * Cap: at most maxSamples lookups (the client's maxPoints, 2000 by default = 20
 * requests). A longer line gets a larger spacing, s' = s·(count − 1)/(maxSamples − 1)
 * (and at least 1 % larger each try), until it fits; the spacing used is returned. O(n) per
 * try, a handful of tries.
 */

/** About a third of a 90 m DEM cell: hills as small as a cell are seen. */
export const SAMPLE_SPACING_M = 30;
export const MAX_SAMPLES = 2000;

export interface LinePoint {
  lat_deg: number;
  lon_deg: number;
  /** Cumulative distance along the line (haversine, m). */
  distance_m: number;
}

export interface LineSample extends LinePoint {
  /** The index of the line's point this sample is, or -1 for a point inserted inside a leg. */
  vertex: number;
}

export interface LineSampling {
  /** The spacing used: the one asked for, or larger where the cap made it so. */
  spacing_m: number;
  samples: LineSample[];
}

const RAD = Math.PI / 180;

/** The point at fraction t of the great-circle arc from a to b (slerp on the unit sphere). */
export function greatCirclePoint(a: { lat_deg: number; lon_deg: number }, b: { lat_deg: number; lon_deg: number }, t: number): { lat_deg: number; lon_deg: number } {
  const va = unit(a);
  const vb = unit(b);
  const cos = va[0] * vb[0] + va[1] * vb[1] + va[2] * vb[2];
  const delta = Math.acos(Math.min(1, Math.max(-1, cos)));
  if (delta < 1e-12) return { lat_deg: a.lat_deg, lon_deg: a.lon_deg };
  const wa = Math.sin((1 - t) * delta) / Math.sin(delta);
  const wb = Math.sin(t * delta) / Math.sin(delta);
  const x = wa * va[0] + wb * vb[0];
  const y = wa * va[1] + wb * vb[1];
  const z = wa * va[2] + wb * vb[2];
  return { lat_deg: Math.atan2(z, Math.hypot(x, y)) / RAD, lon_deg: Math.atan2(y, x) / RAD };
}

function unit(p: { lat_deg: number; lon_deg: number }): [number, number, number] {
  const phi = p.lat_deg * RAD;
  const lambda = p.lon_deg * RAD;
  return [Math.cos(phi) * Math.cos(lambda), Math.cos(phi) * Math.sin(lambda), Math.sin(phi)];
}

/** The samples at spacing s exactly (no cap). */
export function samplesAt(points: readonly LinePoint[], spacing_m: number): LineSample[] {
  const out: LineSample[] = [];
  walk(points, spacing_m, (sample) => void out.push(sample));
  return out;
}

/**
 * The one walk behind both counting and building: emit, when given, receives each
 * sample in order; the count is returned either way, so a try that is over the cap
 * costs no memory.
 */
function walk(points: readonly LinePoint[], spacing_m: number, emit?: (s: LineSample) => void): number {
  if (!(spacing_m > 0)) throw new RangeError(`sample spacing must be positive (got ${spacing_m} m)`);
  const n = points.length;
  if (n === 0) return 0;
  let count = 0;
  const vertex = (k: number) => {
    count++;
    emit?.({ lat_deg: points[k].lat_deg, lon_deg: points[k].lon_deg, distance_m: points[k].distance_m, vertex: k });
  };
  vertex(0);
  let last_m = points[0].distance_m;
  for (let k = 0; k + 1 < n; k++) {
    const a = points[k];
    const b = points[k + 1];
    const d = b.distance_m - a.distance_m;
    if (k > 0 && b.distance_m - last_m > spacing_m && last_m !== a.distance_m) {
      vertex(k);
      last_m = a.distance_m;
    }
    if (d > spacing_m) {
      const pieces = Math.ceil(d / spacing_m);
      count += pieces - 1;
      if (emit) {
        for (let i = 1; i < pieces; i++) {
          const t = i / pieces;
          emit({ ...greatCirclePoint(a, b, t), distance_m: a.distance_m + t * d, vertex: -1 });
        }
      }
      last_m = a.distance_m + ((pieces - 1) / pieces) * d;
    }
  }
  if (n > 1) vertex(n - 1);
  return count;
}

/** Samples at spacing_m, or at the smallest larger spacing that keeps them to maxSamples. */
export function sampleLine(points: readonly LinePoint[], options: { spacing_m?: number; maxSamples?: number } = {}): LineSampling {
  const maxSamples = options.maxSamples ?? MAX_SAMPLES;
  if (!(maxSamples >= 2)) throw new RangeError(`maxSamples must be at least 2 (got ${maxSamples})`);
  let spacing_m = options.spacing_m ?? SAMPLE_SPACING_M;
  // Gaps scale with the spacing, so the next try is the ratio of gaps (count − 1 of them), a hair over;
  // at least 1 % more each try: 2000 tries pass any line on Earth.
  for (let tries = 0; tries < 2000; tries++) {
    const count = walk(points, spacing_m);
    if (count <= maxSamples) return { spacing_m, samples: samplesAt(points, spacing_m) };
    spacing_m = Math.max(spacing_m * 1.01, ((spacing_m * (count - 1)) / (maxSamples - 1)) * 1.0001);
  }
  throw new RangeError(`no spacing keeps ${points.length} points to ${maxSamples} samples`);
}
