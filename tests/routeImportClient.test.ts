/**
 * The page's route-work client with a scripted worker: a job over its budget is
 * stopped (the worker terminated) with a message that says so, Cancel and a newer job
 * stop it too, a fresh worker takes the next job, and late words from a stopped job
 * are ignored. The real Worker runs in tests/browser/import.test.ts.
 */
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { RouteImportClient, RouteWorkError, type WorkerLike } from '../src/ui/routeImportClient.ts';
import { packRoad, type RouteJobMessage, type RouteWorkerEvent } from '../src/sim/worker/routeProtocol.ts';
import type { PreparedRoad } from '../src/sim/worker/routeJob.ts';

class ScriptedWorker implements WorkerLike {
  onmessage: ((e: MessageEvent<RouteWorkerEvent>) => void) | null = null;
  onerror: ((e: ErrorEvent) => void) | null = null;
  received: RouteJobMessage[] = [];
  terminated = false;
  postMessage(m: RouteJobMessage): void {
    this.received.push(m);
  }
  terminate(): void {
    this.terminated = true;
  }
  say(e: RouteWorkerEvent): void {
    this.onmessage?.({ data: e } as MessageEvent<RouteWorkerEvent>);
  }
}

const road: PreparedRoad = {
  name: 'r',
  grade: { distance_m: [0, 10, 10], angle_rad: [0.01, 0.02, 0] },
  length_m: 10,
  profile: { distance_m: [0, 10], elevation_m: [200, 200.15], grade_pct: [1, 2] },
  geometry: [{ lat_deg: 41.5, lon_deg: -81.6, distance_m: 0 }, { lat_deg: 41.50009, lon_deg: -81.6, distance_m: 10 }],
  notes: ['n'],
  geo: { name: 'r', source: 's', licence: 'l', format: 'gpx', needsElevation: false, warnings: [], points: [{ lat_deg: 41.5, lon_deg: -81.6, elevation_m: 200, distance_m: 0 }, { lat_deg: 41.50009, lon_deg: -81.6, elevation_m: 200.2, distance_m: 10 }] },
  pointCount: 2,
};
const done = (id: number): RouteWorkerEvent => ({ id, type: 'done', packed: packRoad(road).packed, elapsed_ms: 1 });
const job = { kind: 'library' as const, id: 'x', text: '{}' };

describe('RouteImportClient', () => {
  let workers: ScriptedWorker[];
  let progress: (string | undefined)[];
  let client: RouteImportClient;
  beforeEach(() => {
    vi.useFakeTimers();
    workers = [];
    progress = [];
    client = new RouteImportClient({
      createWorker: () => {
        const w = new ScriptedWorker();
        workers.push(w);
        return w;
      },
      onProgress: (p) => progress.push(p?.stage),
    });
  });
  afterEach(() => vi.useRealTimers());

  it('resolves with the road and reports each stage, then the end', async () => {
    const result = client.run(job, 'Loading x');
    workers[0].say({ id: 1, type: 'progress', stage: 'parsing' });
    workers[0].say(done(1));
    vi.advanceTimersByTime(0); // the road is handed over in a task of its own
    await expect(result).resolves.toEqual(road); // packed into columns and back, unchanged
    expect(progress).toEqual(['starting', 'parsing', undefined]);
    expect(client.busy).toBe(false);
  });

  it('a job over its budget is stopped, named, and the next job gets a fresh worker', async () => {
    const slow = client.run(job, 'Importing huge.gpx', 5000);
    vi.advanceTimersByTime(4999);
    expect(workers[0].terminated).toBe(false);
    vi.advanceTimersByTime(1);
    const err = await slow.catch((e: RouteWorkError) => e);
    expect(err).toBeInstanceOf(RouteWorkError);
    expect((err as RouteWorkError).kind).toBe('budget');
    expect((err as RouteWorkError).message).toBe('Importing huge.gpx took longer than 5 s and was stopped; the route you had stays');
    expect(workers[0].terminated).toBe(true);
    const next = client.run(job, 'Loading x');
    expect(workers).toHaveLength(2);
    workers[1].say(done(2));
    vi.advanceTimersByTime(0);
    await expect(next).resolves.toEqual(road);
  });

  it('Cancel stops the job; a newer job supersedes the one running; late words are ignored', async () => {
    const first = client.run(job, 'Importing a.gpx');
    const second = client.run(job, 'Importing b.gpx');
    await expect(first).rejects.toMatchObject({ kind: 'superseded', message: 'Importing a.gpx was superseded by importing b.gpx' });
    expect(workers[0].terminated).toBe(true);
    workers[0].say(done(1)); // from the terminated worker: nobody listens
    client.cancel();
    await expect(second).rejects.toMatchObject({ kind: 'cancelled', message: 'Importing b.gpx was cancelled; the route you had stays' });
    expect(workers[1].terminated).toBe(true);
    expect(client.busy).toBe(false);
  });

  it("the worker's refusal is the job's error, word for word; a crash is named", async () => {
    const bad = client.run(job, 'Importing bad.gpx');
    workers[0].say({ id: 1, type: 'error', message: 'bad.gpx: the file is empty', name: 'RouteImportError' });
    await expect(bad).rejects.toMatchObject({ kind: 'failed', message: 'bad.gpx: the file is empty' });
    const crash = client.run(job, 'Importing c.gpx');
    workers[0].onerror?.({ message: 'out of memory', preventDefault() {} } as ErrorEvent);
    await expect(crash).rejects.toMatchObject({ kind: 'crashed', message: 'the route worker failed (out of memory); the route you had stays' });
  });
});
