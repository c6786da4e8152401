/** Grade from elevation (smoothing), profile statistics, the Open-Meteo client on recorded responses, the flat fallback. */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { flatElevation } from '../src/sim/elevation/applyElevations.ts';
import { elevationKey, type ElevationStore } from '../src/sim/elevation/elevationCache.ts';
import { ElevationError } from '../src/sim/elevation/elevationError.ts';
import { fillRouteElevation } from '../src/sim/elevation/fillRouteElevation.ts';
import { DEFAULT_GRADE_WINDOW_M, gradeFromElevation, movingAverage } from '../src/sim/elevation/gradeFromElevation.ts';
import { OpenMeteoElevationClient, type FetchLike, type ResponseLike } from '../src/sim/elevation/openMeteoClient.ts';
import { profileStats } from '../src/sim/elevation/profileStats.ts';
import { checkGradeTable, MAX_ANGLE_RAD } from '../src/sim/routes.ts';
import { routeGradeTable } from '../src/sim/routeImport/gradeTable.ts';
import { importRoute } from '../src/sim/routeImport/importRoute.ts';
import { xmldomParser } from '../src/sim/routeImport/xmldomParser.ts';

/** Seeded, so the noise is the same on every run: LCG uniforms, Box–Muller normals. */
function noise(seed: number): () => number {
  let s = seed >>> 0;
  const u = () => (s = (Math.imul(s, 1664525) + 1013904223) >>> 0) / 2 ** 32;
  return () => Math.sqrt(-2 * Math.log(1 - u())) * Math.cos(2 * Math.PI * u());
}

/** What the plant climbs over the table: ∫ sin θ ds with θ linear between points (trapezoid, exact enough here). */
function plantRise_m(g: { distance_m: number[]; angle_rad: number[] }): number {
  let rise = 0;
  for (let k = 0; k + 1 < g.distance_m.length; k++) {
    rise += ((Math.sin(g.angle_rad[k]) + Math.sin(g.angle_rad[k + 1])) / 2) * (g.distance_m[k + 1] - g.distance_m[k]);
  }
  return rise;
}

const grade = (x: number[], h: number[], window_m?: number) =>
  gradeFromElevation({ distance_m: x, elevation_m: h }, MAX_ANGLE_RAD, window_m === undefined ? {} : { window_m });

describe('grade from elevation', () => {
  // A GPS logging at 1 Hz at 18 km/h: a point every 5 m, 5 km of a steady 2 % climb,
  // elevation noise σ = 1 m clipped at ±2 m.
  const x: number[] = [];
  const h: number[] = [];
  const n01 = noise(2012);
  for (let d = 0; d <= 5000; d += 5) {
    x.push(d);
    h.push(0.02 * d + Math.max(-2, Math.min(2, n01())));
  }
  const angles = (window_m?: number) => {
    const { grade: g } = grade(x, h, window_m);
    checkGradeTable(g, 'noisy slope');
    return g.angle_rad.slice(0, -1); // the last point is the flat run-out after the route
  };

  it(`±2 m noise on a 2 % slope: every smoothed angle within 0.012 rad of atan(0.02), RMS < 0.004 (default window ${DEFAULT_GRADE_WINDOW_M} m)`, () => {
    const a = angles();
    const err = a.map((v) => v - Math.atan(0.02));
    expect(Math.max(...err.map(Math.abs))).toBeLessThan(0.012);
    expect(Math.sqrt(err.reduce((s, e) => s + e * e, 0) / err.length)).toBeLessThan(0.004);
    // Unsmoothed, the same data has grades of ±60 % and more.
    expect(Math.max(...angles(0).map((v) => Math.abs(v - Math.atan(0.02))))).toBeGreaterThan(0.4);
  });
  it('a wider window gives smaller errors', () => {
    const worst = (w: number) => Math.max(...angles(w).map((v) => Math.abs(v - Math.atan(0.02))));
    expect(worst(400)).toBeLessThan(worst(200));
    expect(worst(200)).toBeLessThan(worst(100));
  });
  it('the table is what the plant accepts: non-decreasing, ≤ 2 points a distance, |θ| ≤ 0.6, flat after the end', () => {
    const { grade: g } = grade(x, h);
    checkGradeTable(g, 'noisy slope');
    expect(g.distance_m[0]).toBe(0);
    expect(g.distance_m[g.distance_m.length - 1]).toBeCloseTo(5000 * Math.hypot(1, 0.02), -1); // along the road
    expect(g.angle_rad[g.angle_rad.length - 1]).toBe(0);
  });
  it('a step profile keeps its total climb and descent (within 0.5 %)', () => {
    // Flat, +20 m within 10 m, flat, +15 m, flat, −10 m: 35 m up, 10 m down.
    const xs: number[] = [];
    const hs: number[] = [];
    for (let d = 0; d <= 6000; d += 5) {
      xs.push(d);
      hs.push(100 + (d >= 1000 ? 20 : d > 990 ? (d - 990) * 2 : 0) + (d >= 3000 ? 15 : 0) - (d >= 5000 ? 10 : 0));
    }
    const stats = profileStats({ distance_m: xs, elevation_m: hs });
    expect(stats.climb_m).toBeCloseTo(35, 1);
    expect(stats.descent_m).toBeCloseTo(10, 1);
    expect(Math.abs(stats.climb_m - 35) / 35).toBeLessThan(0.005);
    // The plant integrates ḣ = v·sin θ along the road: the table's own climb matches too.
    const { grade: g } = grade(xs, hs);
    expect(plantRise_m(g)).toBeCloseTo(25, 1);
    // The step is spread over about the window, not left as a 63 % wall.
    expect(Math.max(...g.angle_rad)).toBeLessThan(0.25);
  });
  it('window 0 means no smoothing: one angle per pair of input points, atan(Δh/Δx) exactly', () => {
    const xs = [0, 10, 10, 30, 50];
    const hs = [0, 1, 1, 1, -1];
    const { grade: g } = grade(xs, hs, 0);
    // Distances along the road: √(Δx² + Δh²) per interval.
    const a = Math.hypot(10, 1);
    const b = a + 20;
    const c = b + Math.hypot(20, 2);
    g.distance_m.forEach((d, k) => expect(d).toBeCloseTo([0, a, a, b, b, c, c][k], 9));
    expect(g.angle_rad).toEqual([Math.atan(0.1), Math.atan(0.1), 0, 0, Math.atan(-0.1), Math.atan(-0.1), 0]);
  });
  it('a straight slope survives smoothing exactly, ends included', () => {
    const line = Float64Array.from({ length: 50 }, (_, i) => 3 + 0.5 * i);
    const out = movingAverage(line, 7);
    out.forEach((v, i) => expect(v).toBeCloseTo(line[i], 10));
  });
  it('steeper than the plant accepts is clamped to ±0.6 rad and counted', () => {
    const r = grade([0, 10, 20], [0, 100, 100], 0);
    expect(r.grade.angle_rad[0]).toBe(MAX_ANGLE_RAD);
    expect(r.clamped).toBe(1);
  });
  it('a route without elevation gets a flat profile from the fallback: grade 0 everywhere', () => {
    const text = '{"type":"LineString","coordinates":[[-81.69,41.50],[-81.68,41.50],[-81.67,41.51]]}';
    const r = importRoute(text, { fileName: 'drawn.geojson' });
    expect(r.needsElevation).toBe(true);
    const flat = flatElevation(r);
    expect(flat.needsElevation).toBe(false);
    expect(flat.points.every((p) => p.elevation_m === 0)).toBe(true);
    expect(flat.warnings.join(' ')).toMatch(/flat profile/);
    expect(routeGradeTable(flat).grade.angle_rad.every((a) => a === 0)).toBe(true);
  });
});

// ---- the elevation client, on recorded responses ---------------------------------

interface Recorded {
  request: { latitude: number[]; longitude: number[] };
  status: number;
  headers?: Record<string, string>;
  body?: unknown;
  bodyText?: string;
}
const recorded = (name: string): Recorded =>
  JSON.parse(readFileSync(new URL(`./fixtures/elevation/${name}.json`, import.meta.url), 'utf8')) as Recorded;

const respond = (r: Omit<Recorded, 'request'>): ResponseLike => ({
  status: r.status,
  headers: { get: (k: string) => r.headers?.[k.toLowerCase()] ?? null },
  text: async () => r.bodyText ?? JSON.stringify(r.body),
});

function query(url: string): { latitude: number[]; longitude: number[] } {
  const q = new URL(url).searchParams;
  const list = (k: string) => (q.get(k) ?? '').split(',').map(Number);
  return { latitude: list('latitude'), longitude: list('longitude') };
}

/** Replays the given responses in order and records every URL asked for. */
function replay(...responses: Recorded[]): FetchLike & { urls: string[] } {
  const urls: string[] = [];
  const f = async (url: string) => {
    urls.push(url);
    const r = responses[Math.min(urls.length - 1, responses.length - 1)];
    return respond(r);
  };
  return Object.assign(f, { urls });
}

/** A stand-in API for batches of any size: h = 200 m + 1000·(lat − 41.5). */
function synthetic(): FetchLike & { urls: string[]; inFlight: number; maxInFlight: number } {
  const f = Object.assign(
    async (url: string) => {
      f.urls.push(url);
      f.inFlight++;
      f.maxInFlight = Math.max(f.maxInFlight, f.inFlight);
      await new Promise((r) => setTimeout(r, 2));
      f.inFlight--;
      const { latitude } = query(url);
      return respond({ status: 200, body: { elevation: latitude.map((lat) => 200 + 1000 * (lat - 41.5)) } });
    },
    { urls: [] as string[], inFlight: 0, maxInFlight: 0 },
  );
  return f;
}

const pointsOf = (r: Recorded) => r.request.latitude.map((lat_deg, k) => ({ lat_deg, lon_deg: r.request.longitude[k] }));

async function failure(p: Promise<unknown>): Promise<ElevationError> {
  try {
    await p;
  } catch (e) {
    expect(e).toBeInstanceOf(ElevationError);
    return e as ElevationError;
  }
  throw new Error('expected an ElevationError');
}

describe('Open-Meteo elevation client (recorded responses, no network)', () => {
  it('success: one request with the rounded coordinates, elevations in order', async () => {
    const rec = recorded('success-batch');
    const fetch = replay(rec);
    const client = new OpenMeteoElevationClient({ fetch });
    expect(await client.elevations(pointsOf(rec))).toEqual(rec.body && (rec.body as { elevation: number[] }).elevation);
    expect(fetch.urls).toHaveLength(1);
    expect(fetch.urls[0]).toMatch(/^https:\/\/api\.open-meteo\.com\/v1\/elevation\?latitude=41\.4995,41\.5017,/);
    expect(query(fetch.urls[0])).toEqual(rec.request);
  });
  it('cache hits: the same points again send no request; nearby points (same rounding) share an entry', async () => {
    const rec = recorded('success-batch');
    const fetch = replay(rec);
    const client = new OpenMeteoElevationClient({ fetch });
    const first = await client.elevations(pointsOf(rec));
    const again = await client.elevations(pointsOf(rec).map((p) => ({ lat_deg: p.lat_deg + 1e-6, lon_deg: p.lon_deg })));
    expect(again).toEqual(first);
    expect(fetch.urls).toHaveLength(1);
    expect(client.stats).toMatchObject({ requests: 1, cacheHits: 5 });
  });
  it('a persistent store is read before asking and written after', async () => {
    const rec = recorded('success-batch');
    const saved = new Map<string, number>();
    const store: ElevationStore = { get: async (k) => saved.get(k), set: async (k, v) => void saved.set(k, v) };
    await new OpenMeteoElevationClient({ fetch: replay(rec), store }).elevations(pointsOf(rec));
    expect(saved.get(elevationKey(41.4995, -81.6937))).toBe(201);
    const fetch = replay(rec);
    const fresh = new OpenMeteoElevationClient({ fetch, store }); // e.g. after a page reload
    expect(await fresh.elevations(pointsOf(rec))).toEqual([201, 204, 199, 208, 315]);
    expect(fetch.urls).toHaveLength(0);
  });
  it('batching: 250 points are 3 requests of ≤ 100, at most maxConcurrent in flight', async () => {
    const fetch = synthetic();
    const client = new OpenMeteoElevationClient({ fetch, maxConcurrent: 2, minInterval_ms: 0 }); // the rate is tested in elevationSampling
    const pts = Array.from({ length: 250 }, (_, k) => ({ lat_deg: 41.5 + k * 1e-3, lon_deg: -81.6 }));
    const h = await client.elevations(pts);
    expect(fetch.urls.map((u) => query(u).latitude.length)).toEqual([100, 100, 50]);
    expect(fetch.maxInFlight).toBe(2);
    h.forEach((v, k) => expect(v).toBeCloseTo(200 + k, 6));
  });
  it('HTTP 400: the error names the status and the API reason, with no retry', async () => {
    const rec = recorded('error-400');
    const fetch = replay(rec);
    const e = await failure(new OpenMeteoElevationClient({ fetch }).elevations([{ lat_deg: 41.4995, lon_deg: -81.6937 }]));
    expect(e.kind).toBe('http');
    expect(e.status).toBe(400);
    expect(e.message).toBe('Open-Meteo elevation API: HTTP 400: Latitude must be in range of -90 to 90°. Given: 91.0.');
    expect(fetch.urls).toHaveLength(1);
  });
  it('HTTP 429: retried after Retry-After, then succeeds', async () => {
    const waits: number[] = [];
    const fetch = replay(recorded('rate-limit-429'), { ...recorded('success-batch'), body: { elevation: [201] } });
    const client = new OpenMeteoElevationClient({ fetch, sleep: async (ms) => void waits.push(ms) });
    expect(await client.elevations([{ lat_deg: 41.4995, lon_deg: -81.6937 }])).toEqual([201]);
    expect(waits).toEqual([2000]);
    expect(client.stats.requests).toBe(2);
  });
  it('HTTP 429 that persists: backoff doubles (no Retry-After), then a clear error after maxRetries', async () => {
    const rec = recorded('rate-limit-429');
    const waits: number[] = [];
    const fetch = replay({ ...rec, headers: {} });
    const client = new OpenMeteoElevationClient({ fetch, sleep: async (ms) => void waits.push(ms) });
    const e = await failure(client.elevations([{ lat_deg: 41.4995, lon_deg: -81.6937 }]));
    expect(e.kind).toBe('rate-limited');
    expect(e.status).toBe(429);
    expect(e.message).toMatch(/HTTP 429 \(rate limited: Minutely API request limit exceeded\. .*\), still after 3 attempts/);
    expect(waits).toEqual([1000, 2000]);
    expect(fetch.urls).toHaveLength(3);
  });
  it('timeout: a request that never answers is aborted after timeout_ms', async () => {
    const hang: FetchLike = (_url, { signal }) =>
      new Promise((_, reject) => signal.addEventListener('abort', () => reject(new Error('aborted')), { once: true }));
    const t0 = performance.now();
    const e = await failure(new OpenMeteoElevationClient({ fetch: hang, timeout_ms: 30 }).elevations([{ lat_deg: 41.5, lon_deg: -81.6 }]));
    expect(e.kind).toBe('timeout');
    expect(e.message).toBe('Open-Meteo elevation API: no response within 30 ms');
    expect(performance.now() - t0).toBeLessThan(5000);
  });
  it('malformed JSON: named as such', async () => {
    const rec = recorded('malformed');
    const e = await failure(new OpenMeteoElevationClient({ fetch: replay(rec) }).elevations(pointsOf(rec)));
    expect(e.kind).toBe('malformed');
    expect(e.message).toMatch(/^Open-Meteo elevation API: HTTP 200 but the body is not JSON/);
  });
  it('fewer elevations than asked for: named with both counts, nothing cached', async () => {
    const rec = recorded('short-response');
    const client = new OpenMeteoElevationClient({ fetch: replay(rec) });
    const e = await failure(client.elevations(pointsOf(rec)));
    expect(e.kind).toBe('wrong-length');
    expect(e.message).toBe('Open-Meteo elevation API: asked for 3 elevations, got 2');
    const fetch = replay(recorded('success-batch'));
    await failure(new OpenMeteoElevationClient({ fetch, maxPoints: 0 }).elevations(pointsOf(rec)));
    expect(fetch.urls).toHaveLength(0);
  });
  it('a non-number elevation and a body without "elevation" are malformed', async () => {
    const one = [{ lat_deg: 41.5, lon_deg: -81.6 }];
    const bad = await failure(new OpenMeteoElevationClient({ fetch: replay({ ...recorded('success-batch'), body: { elevation: [null] } }) }).elevations(one));
    expect(bad.message).toMatch(/elevation 1 of 1 is not a number \(null\)/);
    const none = await failure(new OpenMeteoElevationClient({ fetch: replay({ ...recorded('success-batch'), body: { foo: 1 } }) }).elevations(one));
    expect(none.message).toMatch(/no "elevation" array/);
  });
  it('bounds: points per call, the request budget, batch size; refused before any request', async () => {
    const fetch = synthetic();
    const pts = Array.from({ length: 301 }, (_, k) => ({ lat_deg: 41.5 + k * 1e-3, lon_deg: -81.6 }));
    expect((await failure(new OpenMeteoElevationClient({ fetch, maxPoints: 300 }).elevations(pts))).kind).toBe('too-many-points');
    const budget = await failure(new OpenMeteoElevationClient({ fetch, requestBudget: 3 }).elevations(pts));
    expect(budget.message).toBe('4 requests needed but only 3 of the budget of 3 are left');
    expect(fetch.urls).toHaveLength(0);
    expect(() => new OpenMeteoElevationClient({ fetch, batchSize: 101 })).toThrow(/batchSize must be an integer from 1 to 100/);
    expect((await failure(new OpenMeteoElevationClient({ fetch }).elevations([{ lat_deg: 91, lon_deg: 0 }]))).kind).toBe('bad-input');
  });
  it('a network failure and a caller abort are named', async () => {
    const down: FetchLike = async () => {
      throw new TypeError('fetch failed');
    };
    const e = await failure(new OpenMeteoElevationClient({ fetch: down }).elevations([{ lat_deg: 41.5, lon_deg: -81.6 }]));
    expect(e.message).toBe('Open-Meteo elevation API: request failed (fetch failed)');
    const abort = new AbortController();
    abort.abort();
    const a = await failure(new OpenMeteoElevationClient({ fetch: synthetic() }).elevations([{ lat_deg: 41.5, lon_deg: -81.6 }], abort.signal));
    expect(a.kind).toBe('aborted');
  });
  it('fillRoute: a dense track (points ~10 m apart) is looked up about every 30 m, filled, and gets a grade', async () => {
    const coords = Array.from({ length: 1001 }, (_, k) => [-81.6, 41.5 + k * 9e-5]); // ~10 m apart, ~10 km
    const route = importRoute(JSON.stringify({ type: 'LineString', coordinates: coords }), { fileName: 'drawn.geojson', xml: xmldomParser });
    const fetch = synthetic();
    const filled = await fillRouteElevation(route, new OpenMeteoElevationClient({ fetch, minInterval_ms: 0 }));
    // No gap over 30 m: at least ⌈10 008 m / 30 m⌉ lookups; each kept point is at most 30 m past the last, so fewer than 1 in 1.
    const gaps = filled.samples.slice(1).map((p, k) => p.distance_m - filled.samples[k].distance_m);
    expect(Math.max(...gaps)).toBeLessThanOrEqual(30);
    expect(filled.samples.length).toBeGreaterThanOrEqual(Math.ceil(route.points.at(-1)!.distance_m / 30));
    expect(filled.samples.length).toBeLessThanOrEqual(route.points.length / 2 + 1);
    expect(fetch.urls.length).toBe(Math.ceil(filled.samples.length / 100));
    expect(filled.fetched).toBe(true);
    expect(filled.route.points).toHaveLength(route.points.length); // nothing inserted: no leg over 30 m
    expect(filled.route.needsElevation).toBe(false);
    filled.route.points.forEach((p) => expect(p.elevation_m).toBeCloseTo(200 + 1000 * (p.lat_deg - 41.5), 0));
    checkGradeTable(routeGradeTable(filled.route).grade, 'filled');
  });
});

describe('dragging a profile point (manual fallback)', () => {
  it('moves the dragged point by Δh, tapers to the neighbours and leaves the rest alone', async () => {
    const { dragElevation } = await import('../src/sim/elevation/dragElevation.ts');
    const points = Array.from({ length: 11 }, (_, k) => ({ lat_deg: 41.5, lon_deg: -81.6 + k * 0.001, distance_m: k * 100, elevation_m: 200 }));
    const route = { name: 't', source: 't', licence: 'x', format: 'geojson' as const, points, needsElevation: false, warnings: [] };
    const out = dragElevation(route, 300, 500, 700, 20);
    const h = out.points.map((p) => p.elevation_m);
    expect(h).toEqual([200, 200, 200, 200, 210, 220, 210, 200, 200, 200, 200]);
    expect(route.points[5].elevation_m).toBe(200); // the original is not mutated
  });
  it('lands at the handle on a route with far-apart points: points are inserted at x₋, x₀, x₊ on the line', async () => {
    const { dragElevation } = await import('../src/sim/elevation/dragElevation.ts');
    // Two points 2.78 km apart on a meridian (a drawn leg); the edit at 1000 m, tapering to 700 m and 1300 m.
    const d = 6_371_008.8 * 0.025 * (Math.PI / 180);
    const points = [
      { lat_deg: 41.5, lon_deg: -81.6, distance_m: 0, elevation_m: 200 },
      { lat_deg: 41.525, lon_deg: -81.6, distance_m: d, elevation_m: 200 + d / 100 },
    ];
    const route = { name: 't', source: 't', licence: 'x', format: 'geojson' as const, points, needsElevation: false, warnings: [] };
    const out = dragElevation(route, 700, 1000, 1300, 30, '0.62 mi');
    expect(out.points.map((p) => p.distance_m)).toEqual([0, 700, 1000, 1300, d]);
    // On the meridian: latitude linear in distance; elevation linear between the ends, plus the hat.
    out.points.forEach((p) => expect(p.lat_deg).toBeCloseTo(41.5 + (0.025 * p.distance_m) / d, 9));
    expect(out.points.map((p) => p.elevation_m)).toEqual([200, 207, 240, 213, 200 + d / 100]);
    expect(out.warnings).toEqual(['Elevation edited by hand at 0.62 mi.']);
    const again = dragElevation(dragElevation(out, 0, 700, 1000, 5, '0.43 mi'), 1000, 1300, d, -5, '0.81 mi');
    expect(again.warnings).toEqual(['Elevation edited by hand at 3 places, the last at 0.81 mi.']);
  });
});
