/**
 * Elevations for a route drawn without them. A GPS track has a point every few
 * metres, the DEM a cell every 90 m: the client is asked only for points at least
 * sampleSpacing_m apart (and both ends), and the rest are interpolated linearly in
 * distance, so a 20 km route costs about 400 lookups (4 requests), not 20 000.
 */
import type { GeoRoute } from '../routeImport/geoRoute.ts';
import { withElevations } from './applyElevations.ts';
import type { OpenMeteoElevationClient } from './openMeteoClient.ts';

export const DEFAULT_SAMPLE_SPACING_M = 50;

export function sampleIndices(distance_m: ArrayLike<number>, spacing_m: number): number[] {
  const n = distance_m.length;
  const picked = [0];
  for (let k = 1; k < n - 1; k++) {
    if (distance_m[k] - distance_m[picked[picked.length - 1]] >= spacing_m) picked.push(k);
  }
  if (n > 1) picked.push(n - 1);
  return picked;
}

export async function fillRouteElevation(
  route: GeoRoute,
  client: OpenMeteoElevationClient,
  options: { sampleSpacing_m?: number; signal?: AbortSignal } = {},
): Promise<GeoRoute> {
  const x = route.points.map((p) => p.distance_m);
  const picked = sampleIndices(x, options.sampleSpacing_m ?? DEFAULT_SAMPLE_SPACING_M);
  const sampled = await client.elevations(
    picked.map((k) => route.points[k]),
    options.signal,
  );
  const h = new Float64Array(x.length);
  for (let s = 0; s + 1 < picked.length; s++) {
    const a = picked[s];
    const b = picked[s + 1];
    for (let k = a; k <= b; k++) {
      const t = x[b] > x[a] ? (x[k] - x[a]) / (x[b] - x[a]) : 0;
      h[k] = sampled[s] + t * (sampled[s + 1] - sampled[s]);
    }
  }
  if (picked.length === 1) h[0] = sampled[0];
  return withElevations(route, h, `elevations from Open-Meteo (Copernicus DEM GLO-90) at ${picked.length} points, interpolated between`);
}
