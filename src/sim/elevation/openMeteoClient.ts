/**
 * Elevations from Open-Meteo's elevation API (Copernicus DEM GLO-90, metres):
 *
 *   GET https://api.open-meteo.com/v1/elevation?latitude=φ1,φ2,…&longitude=λ1,λ2,…
 *   200 {"elevation":[h1,h2,…]}   400 {"error":true,"reason":"…"}   429 rate limited
 *
 * Bounded on every side: at most 100 points a request (the API's limit), a cap on
 * points per call, a few requests in flight, a timeout per request
 * (AbortController), and a total request budget for the client's life, retries
 * included. Cached by rounded coordinates (elevationCache.ts) in a Map, optionally
 * backed by a persistent store. fetch is injected: the tests replay recorded
 * responses and nothing here reaches the network unless the caller's fetch does.
 *
 * Rate: requests start at least minInterval_ms apart (default 100 ms, so at most
 * 600 a minute, the free API's per-minute limit), whatever maxConcurrent allows.
 *
 * Retry policy: HTTP 429 and 503 are retried up to maxRetries times (default 2),
 * waiting Retry-After seconds when the response gives them, else 1 s then 2 s
 * (doubling), each wait capped at maxRetryWait_ms; then the error names the status
 * and the API's reason. Any other HTTP error, a timeout, a malformed body or a
 * wrong number of elevations fails at once: retrying would not change them.
 */
import { elevationKey, KEY_DECIMALS, type ElevationStore } from './elevationCache.ts';
import { ElevationError } from './elevationError.ts';

export const OPEN_METEO_ELEVATION_URL = 'https://api.open-meteo.com/v1/elevation';
export const MAX_POINTS_PER_REQUEST = 100;

export interface ResponseLike {
  status: number;
  headers?: { get(name: string): string | null };
  text(): Promise<string>;
}
export type FetchLike = (url: string, init: { signal: AbortSignal }) => Promise<ResponseLike>;

export interface ElevationClientOptions {
  fetch: FetchLike;
  endpoint?: string;
  /** Points per request, 1…100. */
  batchSize?: number;
  /** Points one call may ask for (after the cache): a GPS track should be thinned first (fillRoute does). */
  maxPoints?: number;
  maxConcurrent?: number;
  timeout_ms?: number;
  /** Requests this client may ever send, retries included. */
  requestBudget?: number;
  maxRetries?: number;
  retryBase_ms?: number;
  maxRetryWait_ms?: number;
  /** Least time between the starts of two requests. */
  minInterval_ms?: number;
  /** Injected so tests need not wait; must reject when the signal aborts. */
  sleep?: (ms: number, signal: AbortSignal) => Promise<void>;
  store?: ElevationStore;
  keyDecimals?: number;
}

export interface LatLon {
  lat_deg: number;
  lon_deg: number;
}

const DEFAULTS = {
  endpoint: OPEN_METEO_ELEVATION_URL,
  batchSize: MAX_POINTS_PER_REQUEST,
  maxPoints: 2000,
  maxConcurrent: 2,
  timeout_ms: 10_000,
  requestBudget: 200,
  maxRetries: 2,
  retryBase_ms: 1000,
  maxRetryWait_ms: 30_000,
  minInterval_ms: 100,
  keyDecimals: KEY_DECIMALS,
};

const defaultSleep = (ms: number, signal: AbortSignal): Promise<void> =>
  new Promise((resolve, reject) => {
    const timer = setTimeout(resolve, ms);
    signal.addEventListener('abort', () => (clearTimeout(timer), reject(signal.reason)), { once: true });
  });

const API = 'Open-Meteo elevation API';

export class OpenMeteoElevationClient {
  readonly stats = { requests: 0, cacheHits: 0, pointsFetched: 0 };
  private readonly cache = new Map<string, number>();
  private readonly o: typeof DEFAULTS & ElevationClientOptions;
  /** When the next request may start (performance.now() ms). */
  private nextSlot_ms = -Infinity;

  constructor(options: ElevationClientOptions) {
    this.o = { ...DEFAULTS, ...options };
    const { batchSize, maxConcurrent } = this.o;
    if (!Number.isInteger(batchSize) || batchSize < 1 || batchSize > MAX_POINTS_PER_REQUEST) {
      throw new ElevationError('bad-input', `batchSize must be an integer from 1 to ${MAX_POINTS_PER_REQUEST} (got ${batchSize})`);
    }
    if (!Number.isInteger(maxConcurrent) || maxConcurrent < 1) {
      throw new ElevationError('bad-input', `maxConcurrent must be a positive integer (got ${maxConcurrent})`);
    }
  }

  /** What the in-memory cache already holds for each point (undefined: not fetched yet); sends nothing. */
  cached(points: readonly LatLon[]): (number | undefined)[] {
    return points.map((p) => this.cache.get(elevationKey(p.lat_deg, p.lon_deg, this.o.keyDecimals)));
  }

  /** Elevations (m) of the points, in order. */
  async elevations(points: readonly LatLon[], signal?: AbortSignal): Promise<number[]> {
    const keys = points.map((p, k) => {
      if (!(Math.abs(p.lat_deg) <= 90) || !(Math.abs(p.lon_deg) <= 180)) {
        throw new ElevationError('bad-input', `point ${k + 1}: latitude ${p.lat_deg}°, longitude ${p.lon_deg}° is not a place`);
      }
      return elevationKey(p.lat_deg, p.lon_deg, this.o.keyDecimals);
    });
    const missing: string[] = [];
    for (const key of new Set(keys)) {
      if (this.cache.has(key)) {
        this.stats.cacheHits++;
        continue;
      }
      const stored = this.o.store ? await this.o.store.get(key) : undefined;
      if (typeof stored === 'number' && Number.isFinite(stored)) {
        this.cache.set(key, stored);
        this.stats.cacheHits++;
      } else missing.push(key);
    }
    if (missing.length > this.o.maxPoints) {
      throw new ElevationError(
        'too-many-points',
        `${missing.length} points to look up is more than the limit of ${this.o.maxPoints}; thin the route first`,
      );
    }
    const batches: string[][] = [];
    for (let k = 0; k < missing.length; k += this.o.batchSize) batches.push(missing.slice(k, k + this.o.batchSize));
    const left = this.o.requestBudget - this.stats.requests;
    if (batches.length > left) {
      throw new ElevationError('budget', `${batches.length} requests needed but only ${left} of the budget of ${this.o.requestBudget} are left`);
    }
    await this.runBatches(batches, signal);
    return keys.map((key) => this.cache.get(key) as number);
  }

  private async runBatches(batches: string[][], outer?: AbortSignal): Promise<void> {
    // One failure stops the rest: the route cannot be completed anyway.
    const stop = new AbortController();
    const onOuter = () => stop.abort(new ElevationError('aborted', `${API}: request aborted by the caller`));
    if (outer?.aborted) onOuter();
    outer?.addEventListener('abort', onOuter, { once: true });
    let next = 0;
    let failure: unknown;
    const worker = async (): Promise<void> => {
      while (failure === undefined && next < batches.length) {
        const batch = batches[next++];
        try {
          await this.fetchBatch(batch, stop.signal);
        } catch (e) {
          failure ??= e;
          stop.abort(e);
        }
      }
    };
    try {
      await Promise.all(Array.from({ length: Math.min(this.o.maxConcurrent, batches.length) }, worker));
    } finally {
      outer?.removeEventListener('abort', onOuter);
    }
    if (failure !== undefined) throw failure;
  }

  private async fetchBatch(keys: string[], stop: AbortSignal): Promise<void> {
    const lat = keys.map((k) => k.split(',')[0]);
    const lon = keys.map((k) => k.split(',')[1]);
    const url = `${this.o.endpoint}?latitude=${lat.join(',')}&longitude=${lon.join(',')}`;
    for (let attempt = 0; ; attempt++) {
      // A retry has just waited a second or more: the rate is kept already.
      const response = await this.send(url, stop, attempt > 0);
      if (response.status === 429 || response.status === 503) {
        const reason = await reasonOf(response);
        const what = `HTTP ${response.status} (${response.status === 429 ? 'rate limited' : 'unavailable'}${reason ? `: ${reason}` : ''})`;
        if (attempt >= this.o.maxRetries) {
          throw new ElevationError('rate-limited', `${API}: ${what}, still after ${attempt + 1} attempts`, response.status, reason);
        }
        if (this.stats.requests >= this.o.requestBudget) {
          throw new ElevationError('budget', `${API}: ${what}, and the request budget of ${this.o.requestBudget} is spent`, response.status, reason);
        }
        const sleep = this.o.sleep ?? defaultSleep;
        await sleep(this.retryWait_ms(response, attempt), stop);
        continue;
      }
      if (response.status < 200 || response.status > 299) {
        const reason = await reasonOf(response);
        throw new ElevationError('http', `${API}: HTTP ${response.status}${reason ? `: ${reason}` : ''}`, response.status, reason);
      }
      const elevations = await parseElevations(response, keys.length);
      keys.forEach((key, k) => this.cache.set(key, elevations[k]));
      this.stats.pointsFetched += keys.length;
      if (this.o.store) {
        try {
          for (const [k, key] of keys.entries()) await this.o.store.set(key, elevations[k]);
        } catch {
          // A store that cannot write only costs a later lookup; the elevations are good.
        }
      }
      return;
    }
  }

  private retryWait_ms(response: ResponseLike, attempt: number): number {
    const header = Number(response.headers?.get('retry-after') ?? NaN);
    const wait = Number.isFinite(header) && header >= 0 ? header * 1000 : this.o.retryBase_ms * 2 ** attempt;
    return Math.min(wait, this.o.maxRetryWait_ms);
  }

  private async send(url: string, stop: AbortSignal, retry: boolean): Promise<ResponseLike> {
    if (stop.aborted) throw stop.reason;
    const now = performance.now();
    const wait_ms = retry ? 0 : this.nextSlot_ms - now;
    this.nextSlot_ms = Math.max(now, retry ? now : this.nextSlot_ms) + this.o.minInterval_ms;
    if (wait_ms > 0) await (this.o.sleep ?? defaultSleep)(wait_ms, stop);
    this.stats.requests++;
    const timeout = new AbortController();
    const timedOut = new ElevationError('timeout', `${API}: no response within ${this.o.timeout_ms} ms`);
    const timer = setTimeout(() => timeout.abort(timedOut), this.o.timeout_ms);
    const onStop = () => timeout.abort(stop.reason);
    stop.addEventListener('abort', onStop, { once: true });
    try {
      return await this.o.fetch(url, { signal: timeout.signal });
    } catch (e) {
      if (timeout.signal.aborted) {
        const reason: unknown = timeout.signal.reason;
        throw reason instanceof ElevationError ? reason : new ElevationError('aborted', `${API}: request aborted`);
      }
      throw new ElevationError('network', `${API}: request failed (${e instanceof Error ? e.message : String(e)})`);
    } finally {
      clearTimeout(timer);
      stop.removeEventListener('abort', onStop);
    }
  }
}

async function bodyText(response: ResponseLike): Promise<string> {
  try {
    return await response.text();
  } catch (e) {
    throw new ElevationError('network', `${API}: HTTP ${response.status}, but the body could not be read (${(e as Error).message})`);
  }
}

/** The API's {"error":true,"reason":"…"}, or a short excerpt of whatever came instead. */
async function reasonOf(response: ResponseLike): Promise<string | undefined> {
  const text = await bodyText(response).catch(() => '');
  try {
    const body: unknown = JSON.parse(text);
    const reason = (body as { reason?: unknown } | null)?.reason;
    if (typeof reason === 'string') return reason;
  } catch {
    // Not JSON: an HTML page from a proxy, say; quote its start.
  }
  const excerpt = text.trim().slice(0, 80);
  return excerpt === '' ? undefined : excerpt;
}

async function parseElevations(response: ResponseLike, expected: number): Promise<number[]> {
  const text = await bodyText(response);
  let body: unknown;
  try {
    body = JSON.parse(text);
  } catch (e) {
    throw new ElevationError('malformed', `${API}: HTTP ${response.status} but the body is not JSON (${(e as Error).message})`, response.status);
  }
  const elevation = (body as { elevation?: unknown } | null)?.elevation;
  if (!Array.isArray(elevation)) {
    throw new ElevationError('malformed', `${API}: the response has no "elevation" array (${text.slice(0, 80)})`, response.status);
  }
  if (elevation.length !== expected) {
    throw new ElevationError('wrong-length', `${API}: asked for ${expected} elevations, got ${elevation.length}`, response.status);
  }
  elevation.forEach((h, k) => {
    if (typeof h !== 'number' || !Number.isFinite(h)) {
      throw new ElevationError('malformed', `${API}: elevation ${k + 1} of ${expected} is not a number (${JSON.stringify(h)})`, response.status);
    }
  });
  return elevation as number[];
}
