/**
 * Where elevations are looked up along a line (sampleLine.ts) and how a drawn route is
 * filled (fillRouteElevation.ts): the spacing, the great-circle positions, batching
 * into requests of at most 100, the request rate, the cap for long routes and the
 * offline fallback. Expectations are closed forms: distance along a meridian is R·Δφ,
 * and a point on the great circle from A to B satisfies d(A,P) + d(P,B) = d(A,B).
 */
import { describe, expect, it } from 'vitest';
import { fillRouteElevation } from '../src/sim/elevation/fillRouteElevation.ts';
import { OpenMeteoElevationClient, type FetchLike } from '../src/sim/elevation/openMeteoClient.ts';
import { greatCirclePoint, MAX_SAMPLES, SAMPLE_SPACING_M, sampleLine, type LinePoint } from '../src/sim/elevation/sampleLine.ts';
import { importRoute } from '../src/sim/routeImport/importRoute.ts';
import { xmldomParser } from '../src/sim/routeImport/xmldomParser.ts';

const R = 6_371_008.8;
const RAD = Math.PI / 180;

/** Haversine, written out here rather than imported, as the independent reference. */
function dist_m(a: { lat_deg: number; lon_deg: number }, b: { lat_deg: number; lon_deg: number }): number {
  const s1 = Math.sin(((b.lat_deg - a.lat_deg) * RAD) / 2);
  const s2 = Math.sin(((b.lon_deg - a.lon_deg) * RAD) / 2);
  const h = s1 * s1 + Math.cos(a.lat_deg * RAD) * Math.cos(b.lat_deg * RAD) * s2 * s2;
  return 2 * R * Math.asin(Math.sqrt(h));
}

function line(vertices: [number, number][]): LinePoint[] {
  let d = 0;
  return vertices.map(([lat_deg, lon_deg], k) => {
    if (k > 0) d += dist_m({ lat_deg: vertices[k - 1][0], lon_deg: vertices[k - 1][1] }, { lat_deg, lon_deg });
    return { lat_deg, lon_deg, distance_m: d };
  });
}

function drawnRoute(vertices: [number, number][]) {
  return importRoute(JSON.stringify({ type: 'LineString', coordinates: vertices.map(([lat, lon]) => [lon, lat]) }), { fileName: 'drawn.geojson', xml: xmldomParser });
}

const query = (url: string) => {
  const q = new URL(url).searchParams;
  return { lat: q.get('latitude')!.split(',').map(Number), lon: q.get('longitude')!.split(',').map(Number) };
};

/** An API over a terrain h(lat, lon), recording every request. */
function terrainApi(h: (lat: number, lon: number) => number) {
  const urls: string[] = [];
  const fetch: FetchLike = async (url) => {
    urls.push(url);
    const { lat, lon } = query(url);
    const body = JSON.stringify({ elevation: lat.map((la, k) => h(la, lon[k])) });
    return { status: 200, text: async () => body };
  };
  return { fetch, urls };
}

describe('sampleLine: spacing along great circles', () => {
  it('a meridian leg: n = ⌈d/30⌉ equal pieces, latitude linear, d = R·Δφ', () => {
    const pts = line([[41.5, -81.6], [41.53, -81.6]]);
    const d = R * 0.03 * RAD;
    expect(pts[1].distance_m).toBeCloseTo(d, 6);
    const { spacing_m, samples } = sampleLine(pts);
    expect(spacing_m).toBe(SAMPLE_SPACING_M);
    const n = Math.ceil(d / 30);
    expect(samples).toHaveLength(n + 1);
    samples.forEach((s, i) => {
      expect(s.lat_deg).toBeCloseTo(41.5 + (0.03 * i) / n, 10);
      expect(s.lon_deg).toBeCloseTo(-81.6, 10);
      expect(s.distance_m).toBeCloseTo((d * i) / n, 6);
    });
    expect(samples[0].vertex).toBe(0);
    expect(samples[n].vertex).toBe(1);
  });

  it('a diagonal leg: every sample on the great circle, at t·d from A and (1 − t)·d from B', () => {
    const A = { lat_deg: 41.45, lon_deg: -81.75 };
    const B = { lat_deg: 41.52, lon_deg: -81.55 };
    const d = dist_m(A, B);
    const { samples } = sampleLine(line([[A.lat_deg, A.lon_deg], [B.lat_deg, B.lon_deg]]));
    const n = samples.length - 1;
    expect(n).toBe(Math.ceil(d / 30));
    samples.forEach((s, i) => {
      expect(dist_m(A, s)).toBeCloseTo((d * i) / n, 4);
      expect(dist_m(s, B)).toBeCloseTo((d * (n - i)) / n, 4);
    });
    // The great circle bows towards the pole relative to the straight lat/lon line.
    const mid = greatCirclePoint(A, B, 0.5);
    expect(mid.lat_deg).toBeGreaterThan((A.lat_deg + B.lat_deg) / 2);
  });

  it('a three-vertex route: both legs sampled at d_i/⌈d_i/30⌉, the corner a sample, no gap over 30 m', () => {
    const V: [number, number][] = [[41.48, -81.7], [41.5, -81.66], [41.47, -81.63]];
    const pts = line(V);
    const { samples } = sampleLine(pts);
    const corner = samples.findIndex((s) => s.vertex === 1);
    expect(corner).toBeGreaterThan(0);
    for (const [from, to, a, b] of [[0, corner, 0, 1], [corner, samples.length - 1, 1, 2]] as const) {
      const d = dist_m({ lat_deg: V[a][0], lon_deg: V[a][1] }, { lat_deg: V[b][0], lon_deg: V[b][1] });
      const n = Math.ceil(d / 30);
      expect(to - from).toBe(n);
      for (let i = from; i < to; i++) expect(dist_m(samples[i], samples[i + 1])).toBeCloseTo(d / n, 4);
    }
    expect(samples.at(-1)!.vertex).toBe(2);
  });

  it('a dense track: only its own points, none inserted, every gap at most 30 m', () => {
    const pts = line(Array.from({ length: 2001 }, (_, k) => [41.5 + k * 7e-5 + 2e-5 * Math.sin(k), -81.6 + 3e-5 * Math.cos(k / 3)] as [number, number]));
    const { samples } = sampleLine(pts);
    expect(samples.every((s) => s.vertex >= 0)).toBe(true);
    for (let i = 1; i < samples.length; i++) expect(samples[i].distance_m - samples[i - 1].distance_m).toBeLessThanOrEqual(30);
    // Points ~8 m apart: about every fourth is kept.
    expect(samples.length).toBeLessThan(pts.length / 3);
  });

  it('the cap: a 100 km line gets a larger spacing and at most 2000 samples, still evenly spread', () => {
    const pts = line([[41.0, -81.6], [41.0 + 100_000 / (R * RAD), -81.6]]);
    const { spacing_m, samples } = sampleLine(pts);
    expect(samples.length).toBeLessThanOrEqual(MAX_SAMPLES);
    // The smallest spacing that fits, to 1 %: 1999 gaps of 100 km / 1999 = 50.03 m.
    expect(samples.length).toBeGreaterThan(MAX_SAMPLES * 0.99);
    expect(spacing_m).toBeGreaterThanOrEqual(100_000 / (MAX_SAMPLES - 1));
    expect(spacing_m).toBeLessThan((1.01 * 100_000) / (MAX_SAMPLES - 1));
    for (let i = 1; i < samples.length; i++) expect(samples[i].distance_m - samples[i - 1].distance_m).toBeLessThanOrEqual(spacing_m + 1e-9);
  });

  it('refuses a spacing that is not positive', () => {
    expect(() => sampleLine(line([[41.5, -81.6], [41.6, -81.6]]), { spacing_m: 0 })).toThrow(/spacing must be positive/);
  });
});

describe('fillRouteElevation on a drawn route', () => {
  // A hill of 60 m (Gaussian, σ = 250 m) in the middle of the first leg, on ground at 200 m.
  const V: [number, number][] = [[41.48, -81.7], [41.5, -81.66], [41.47, -81.63]];
  const top = greatCirclePoint({ lat_deg: V[0][0], lon_deg: V[0][1] }, { lat_deg: V[1][0], lon_deg: V[1][1] }, 0.5);
  const hill = (lat: number, lon: number) => 200 + 60 * Math.exp(-((dist_m(top, { lat_deg: lat, lon_deg: lon }) / 250) ** 2) / 2);

  it('asks for every sample, in order, in requests of at most 100, and the hill between the clicks is in the route', async () => {
    const api = terrainApi(hill);
    const route = drawnRoute(V);
    const filled = await fillRouteElevation(route, new OpenMeteoElevationClient({ fetch: api.fetch, minInterval_ms: 0 }));
    const asked = api.urls.flatMap((u) => {
      const { lat, lon } = query(u);
      expect(lat.length).toBeLessThanOrEqual(100);
      return lat.map((la, k) => ({ lat_deg: la, lon_deg: lon[k] }));
    });
    expect(api.urls).toHaveLength(Math.ceil(filled.samples.length / 100));
    expect(asked).toHaveLength(filled.samples.length);
    // Sent rounded to 4 decimals (elevationCache.ts): within 5.6 m north–south and 4.2 m east–west of each sample.
    asked.forEach((p, i) => expect(dist_m(p, filled.samples[i])).toBeLessThan(7));
    // The route now has every sample as a point, the clicked vertices among them.
    expect(filled.route.points).toHaveLength(filled.samples.length);
    const h = filled.route.points.map((p) => p.elevation_m!);
    expect(Math.max(...h)).toBeGreaterThan(259);
    expect(h[0]).toBeCloseTo(200, 3);
    expect(filled.note).toMatch(/every 30 m along the route/);
  });

  it('starts requests at least minInterval_ms apart', async () => {
    const api = terrainApi(hill);
    const waits: number[] = [];
    const client = new OpenMeteoElevationClient({ fetch: api.fetch, sleep: async (ms) => void waits.push(ms) });
    const filled = await fillRouteElevation(drawnRoute(V), client);
    const requests = Math.ceil(filled.samples.length / 100);
    expect(requests).toBeGreaterThan(2);
    // The sleep is injected and returns at once, so request k is scheduled k·100 ms after the first.
    expect(waits).toHaveLength(requests - 1);
    waits.forEach((w, k) => expect(w).toBeGreaterThan(100 * (k + 1) - 50));
  });

  it('offline with nothing fetched before: flat, usable, one plain note', async () => {
    const down: FetchLike = async () => {
      throw new TypeError('Failed to fetch');
    };
    const filled = await fillRouteElevation(drawnRoute(V), new OpenMeteoElevationClient({ fetch: down }));
    expect(filled.fetched).toBe(false);
    expect(filled.route.points.every((p) => p.elevation_m === 0)).toBe(true);
    expect(filled.route.warnings).toEqual([filled.note]);
    expect(filled.note).toBe('No elevations: the elevation service could not be reached (no internet connection?), so this route is flat for now. Draw it again when online, or edit the profile by hand.');
  });

  it('offline after an earlier lookup: the elevations fetched before are used, the rest filled between', async () => {
    let online = true;
    const api = terrainApi(hill);
    const fetch: FetchLike = async (url, init) => {
      if (!online) throw new TypeError('Failed to fetch');
      return api.fetch(url, init);
    };
    const client = new OpenMeteoElevationClient({ fetch, minInterval_ms: 0 });
    await fillRouteElevation(drawnRoute(V.slice(0, 2)), client);
    online = false;
    const filled = await fillRouteElevation(drawnRoute(V), client);
    expect(filled.fetched).toBe(false);
    expect(filled.note).toMatch(/^Not all elevations: the elevation service could not be reached .*\. \d+ of \d+ points use elevations fetched earlier; the rest are filled in between them\.$/);
    const h = filled.route.points.map((p) => p.elevation_m!);
    expect(Math.max(...h)).toBeGreaterThan(259); // the first leg's hill, from the cache
    expect(h.every(Number.isFinite)).toBe(true);
  });
});
