/**
 * The symbolic worker's client (src/sim/bondgraph/symbolic/client.ts) against a fake worker that
 * answers only when told: figure 4.15's symbolic transfer function takes over a minute of mathjs
 * CPU, so a request must not hold up the next one (superseding terminates the busy worker), the
 * symbols section and the analysis must not supersede each other (one channel each), and a request
 * over the time limit is stopped with the reason.
 */
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { symbolicClient, type SymbolicWorkerLike } from '../src/sim/bondgraph/symbolic/client.ts';
import type { SymbolicReply, SymbolicRequest } from '../src/sim/bondgraph/symbolic/protocol.ts';

class FakeWorker implements SymbolicWorkerLike {
  onmessage: ((ev: MessageEvent<SymbolicReply>) => void) | null = null;
  onerror: ((ev: ErrorEvent) => void) | null = null;
  received: SymbolicRequest[] = [];
  terminated = false;
  postMessage(req: SymbolicRequest): void {
    this.received.push(req);
  }
  terminate(): void {
    this.terminated = true;
  }
  /** The worker's answer to its last request (a terminated worker says nothing). */
  answer(extra: Partial<SymbolicReply> = {}): void {
    if (this.terminated) return;
    this.onmessage?.({ data: { id: this.received.at(-1)!.id, ok: true, ...extra } } as MessageEvent<SymbolicReply>);
  }
}

describe('the symbolic client', () => {
  let workers: FakeWorker[];
  let derive: ReturnType<typeof symbolicClient>;
  beforeEach(() => {
    vi.useFakeTimers();
    workers = [];
    derive = symbolicClient(() => {
      const w = new FakeWorker();
      workers.push(w);
      return w;
    }, 20_000);
  });
  afterEach(() => vi.useRealTimers());

  it('a newer transfer request terminates the busy worker and is answered by a fresh one at once', async () => {
    const first = derive('{}', 'fig4-15.json', [[0, 1]]);
    expect(workers.length).toBe(1);
    const second = derive('{}', 'fig4-15.json', [[0, 2]]);
    expect(await first).toMatchObject({ ok: false, error: 'superseded' });
    expect(workers[0].terminated).toBe(true);
    expect(workers.length).toBe(2);
    expect(workers[1].received.map((r) => r.transfers)).toEqual([[[0, 2]]]);
    workers[1].answer({ cpu_ms: 5 });
    expect(await second).toMatchObject({ ok: true, cpu_ms: 5 });
    // An idle worker is kept for the next request.
    void derive('{}', 'fig4-15.json', [[1, 1]]);
    expect(workers.length).toBe(2);
    expect(workers[1].terminated).toBe(false);
  });

  it('the symbols section and the analysis do not supersede each other', async () => {
    const transfer = derive('{}', 'fig4-15.json', [[0, 1]]);
    const space = derive('{}', 'fig4-15.json', []);
    expect(workers.length).toBe(2);
    workers[1].answer({ states: ['p3', 'q16'] });
    expect(await space).toMatchObject({ ok: true, states: ['p3', 'q16'] });
    workers[0].answer({ transfers: [] });
    expect(await transfer).toMatchObject({ ok: true });
    expect(workers.some((w) => w.terminated)).toBe(false);
  });

  it('a request over the time limit is stopped and answered with the reason; the next one gets a fresh worker', async () => {
    const slow = derive('{}', 'fig4-15.json', [[0, 1]]);
    vi.advanceTimersByTime(19_999);
    let settled = false;
    void slow.then(() => (settled = true));
    await Promise.resolve();
    expect(settled).toBe(false);
    vi.advanceTimersByTime(1);
    const r = await slow;
    expect(r.ok).toBe(false);
    expect(r.error).toBe('mathjs did not finish simplifying within 20 s, so it was stopped (the numeric form is exact without it)');
    expect(workers[0].terminated).toBe(true);
    // A late answer from the stopped worker changes nothing; the next request runs on a new worker.
    workers[0].answer();
    const next = derive('{}', 'fig4-11.json', [[0, 1]]);
    expect(workers.length).toBe(2);
    workers[1].answer();
    expect((await next).ok).toBe(true);
  });

  it('a worker that fails answers its request with the failure and is replaced', async () => {
    const p = derive('{}', 'x.json', []);
    workers[0].onerror?.({ message: 'out of memory' } as ErrorEvent);
    expect(await p).toMatchObject({ ok: false, error: 'the symbolic worker failed: out of memory' });
    void derive('{}', 'x.json', []);
    expect(workers.length).toBe(2);
  });
});
