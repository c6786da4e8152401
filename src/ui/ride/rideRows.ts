/** Pure look-ups of the ride view: snapshot rows as chart samples, and positions along a route by distance. */
import type { SnapshotEvent } from '../../sim/schedulerProtocol.ts';
import type { Sample } from '../liveCharts.ts';

/** The index in `sorted` (ascending) of the value nearest x: a binary search, O(log n). */
export function nearestByDistance(sorted: ArrayLike<number>, x: number): number {
  let lo = 0, hi = sorted.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (sorted[mid] <= x) lo = mid;
    else hi = mid;
  }
  return Math.abs(sorted[hi] - x) < Math.abs(sorted[lo] - x) ? hi : lo;
}

const SAMPLE_KEYS = ['time_s', 'distance_m', 'speed_mps', 'pedal_rpm', 'voltage_v', 'current_a', 'soc', 'motor_temp_c', 'rider_state'] as const;

export function samplesOf(snap: SnapshotEvent): Sample[] {
  const n = snap.columns.length;
  // A column the model does not record reads as 0 (the thesis variants have no charge or motor temperature).
  const idx = SAMPLE_KEYS.map((k) => snap.columns.indexOf(k as never));
  const out: Sample[] = [];
  for (let r = 0; r < snap.rows; r++) {
    const base = r * n;
    const s = {} as Record<(typeof SAMPLE_KEYS)[number], number>;
    SAMPLE_KEYS.forEach((k, j) => (s[k] = idx[j] >= 0 ? snap.data[base + idx[j]] : 0));
    out.push(s as Sample);
  }
  return out;
}

export interface GeometryPoint {
  lat_deg: number;
  lon_deg: number;
  distance_m: number;
}

/** Where along the route's geometry the bike is at x_m, interpolated; undefined without geometry. */
export function pointAt(g: readonly GeometryPoint[] | undefined, x_m: number): { lat_deg: number; lon_deg: number } | undefined {
  if (!g || g.length < 2) return undefined;
  let lo = 0, hi = g.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (g[mid].distance_m <= x_m) lo = mid;
    else hi = mid;
  }
  const a = g[lo], b = g[hi];
  const t = b.distance_m > a.distance_m ? Math.min(1, Math.max(0, (x_m - a.distance_m) / (b.distance_m - a.distance_m))) : 0;
  return { lat_deg: a.lat_deg + t * (b.lat_deg - a.lat_deg), lon_deg: a.lon_deg + t * (b.lon_deg - a.lon_deg) };
}
