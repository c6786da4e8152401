/**
 * Elevations for a route drawn or imported without them. The lookups are placed
 * by sampleLine.ts: every SAMPLE_SPACING_M (30 m) along the line, inside each leg
 * of a drawn route as well as at its vertices, at most MAX_SAMPLES (2000) lookups
 * (a longer route gets a larger spacing, said in the note). The points inserted
 * inside legs become points of the route, so the hills between two clicks are in
 * its profile; the route's own points between samples get the elevation linear in
 * distance between the samples on either side.
 *
 * Offline (or any failure of the elevation API), the route stays usable: the
 * elevations the client fetched earlier are used where it has them, linear between
 * them, the ends held, and 0 m (flat) where it has none. The result carries one
 * note in plain words saying which of these happened.
 */
import { NEEDS_ELEVATION_WARNING, type GeoPoint, type GeoRoute } from '../routeImport/geoRoute.ts';
import { ElevationError } from './elevationError.ts';
import type { OpenMeteoElevationClient } from './openMeteoClient.ts';
import { MAX_SAMPLES, SAMPLE_SPACING_M, sampleLine, type LineSample } from './sampleLine.ts';

export interface FilledRoute {
  route: GeoRoute;
  /** Whether the elevation API answered; when false the note says what stands in. */
  fetched: boolean;
  note: string;
  /** The samples looked up, in order (what the requests asked for). */
  samples: LineSample[];
  spacing_m: number;
}

export async function fillRouteElevation(
  route: GeoRoute,
  client: Pick<OpenMeteoElevationClient, 'elevations' | 'cached'>,
  options: { spacing_m?: number; maxSamples?: number; signal?: AbortSignal } = {},
): Promise<FilledRoute> {
  const requested_m = options.spacing_m ?? SAMPLE_SPACING_M;
  const { spacing_m, samples } = sampleLine(route.points, { spacing_m: requested_m, maxSamples: options.maxSamples ?? MAX_SAMPLES });
  const every = `every ${formatSpacing(spacing_m)}${spacing_m > requested_m * 1.0001 ? ` (not ${requested_m} m: a route this long is limited to ${options.maxSamples ?? MAX_SAMPLES} lookups)` : ''}`;
  let heights: (number | undefined)[];
  let fetched = true;
  let note: string;
  try {
    heights = await client.elevations(samples, options.signal);
    note = `Elevations from Open-Meteo (Copernicus DEM), ${every} along the route: ${samples.length} points.`;
  } catch (e) {
    if (e instanceof ElevationError && e.kind === 'aborted' && options.signal?.aborted) throw e;
    fetched = false;
    heights = client.cached(samples);
    const known = heights.filter((h) => h !== undefined).length;
    const why = plainReason(e);
    note =
      known === 0
        ? `No elevations: ${why}, so this route is flat for now. Draw it again when online, or edit the profile by hand.`
        : `Not all elevations: ${why}. ${known} of ${samples.length} points use elevations fetched earlier; the rest are filled in between them.`;
  }
  const points = merged(route.points, samples, fillGaps(heights));
  return {
    // The importer's "needs elevation" is answered by this note: one sentence, not two.
    route: { ...route, points, needsElevation: false, warnings: [...route.warnings.filter((w) => w !== NEEDS_ELEVATION_WARNING), note] },
    fetched,
    note,
    samples,
    spacing_m,
  };
}

const formatSpacing = (s_m: number): string => (s_m < 1000 ? `${Math.round(s_m)} m` : `${(s_m / 1000).toFixed(1)} km`);

/** What went wrong, for someone who has never heard of an API. */
function plainReason(e: unknown): string {
  const kind = e instanceof ElevationError ? e.kind : 'network';
  switch (kind) {
    case 'network':
    case 'timeout':
    case 'aborted':
      return 'the elevation service could not be reached (no internet connection?)';
    case 'rate-limited':
    case 'budget':
      return 'the elevation service is refusing more requests for now';
    default:
      return 'the elevation service gave an answer that could not be used';
  }
}

/** Unknown heights linear in sample order between known ones, the ends held; none known: 0 m. */
function fillGaps(h: readonly (number | undefined)[]): number[] {
  const out = new Array<number>(h.length);
  let prev = -1;
  for (let k = 0; k <= h.length; k++) {
    if (k < h.length && h[k] === undefined) continue;
    for (let j = prev + 1; j < k; j++) {
      const a = prev >= 0 ? (h[prev] as number) : undefined;
      const b = k < h.length ? (h[k] as number) : undefined;
      out[j] = a !== undefined && b !== undefined ? a + ((b - a) * (j - prev)) / (k - prev) : (a ?? b ?? 0);
    }
    if (k < h.length) out[k] = h[k] as number;
    prev = k;
  }
  return out;
}

/** The route's points and the inserted samples, in distance order, each with an elevation. */
function merged(points: readonly GeoPoint[], samples: readonly LineSample[], h: readonly number[]): GeoPoint[] {
  const out: GeoPoint[] = [];
  let s = 0; // next sample
  for (let k = 0; k < points.length; k++) {
    while (s < samples.length && samples[s].vertex === -1 && samples[s].distance_m < points[k].distance_m) {
      const q = samples[s];
      out.push({ lat_deg: q.lat_deg, lon_deg: q.lon_deg, distance_m: q.distance_m, elevation_m: h[s] });
      s++;
    }
    const p = points[k];
    if (s < samples.length && samples[s].vertex === k) {
      out.push({ ...p, elevation_m: h[s] });
      s++;
      continue;
    }
    // A point between samples: linear in distance between the last sample and the next.
    const a = s - 1;
    const b = Math.min(s, samples.length - 1);
    const xa = samples[a].distance_m;
    const xb = samples[b].distance_m;
    const t = xb > xa ? (p.distance_m - xa) / (xb - xa) : 0;
    out.push({ ...p, elevation_m: h[a] + t * (h[b] - h[a]) });
  }
  return out;
}
