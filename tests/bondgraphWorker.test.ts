/**
 * The bond-graph worker's protocol without a browser: the service (what the worker runs) answers
 * with progress, a result that survives packing, or a failure naming a limit or the budget; the
 * client, wired to the service through a fake Worker, cancels by terminating, lets a newer request
 * supersede an older one, and gives up on a silent worker after its budget. The saved-state reader
 * drops what is over a limit and says so.
 */
import { describe, expect, it, vi } from 'vitest';
import { assignCausality } from '../src/sim/bondgraph/causality.ts';
import { deriveStateSpace } from '../src/sim/bondgraph/derive.ts';
import { BOND_GRAPH_LIMITS } from '../src/sim/bondgraph/limits.ts';
import { parseBondGraph } from '../src/sim/bondgraph/parse.ts';
import { BondGraphClient, BondGraphRequestFailed, type WorkerLike } from '../src/sim/worker/bondGraphClient.ts';
import { packAnalysis, unpackAnalysis, type BondGraphEvent, type BondGraphRequest } from '../src/sim/worker/bondGraphProtocol.ts';
import { handleBondGraphRequest } from '../src/sim/worker/bondGraphService.ts';
import { loadStored } from '../src/ui/bondgraph/graphStore.ts';
import { chainGraph } from './fixtures/bondgraphs/generateChain.ts';

const run = (req: Omit<BondGraphRequest, 'id' | 'kind'>, now?: () => number) => {
  const events: BondGraphEvent[] = [];
  handleBondGraphRequest({ kind: 'analyse', id: 7, ...req } as BondGraphRequest, (e) => events.push(e), now);
  return events;
};

describe('bond-graph worker service', () => {
  it('analyses a graph file at the limit: progress, then the same state space the core derives, through packing', () => {
    const doc = chainGraph(BOND_GRAPH_LIMITS.elements, { rigidEvery: 4 });
    const events = run({ source: JSON.stringify(doc), fileName: 'ladder.json', budget_ms: 60_000 });
    const done = events.at(-1)!;
    expect(done.kind).toBe('done');
    expect(events.filter((e) => e.kind === 'progress').map((e) => (e as { stage: string }).stage)).toContain('elimination');
    if (done.kind !== 'done' || done.request !== 'analyse') return;
    // The large parts come ahead of done, one message each; reassembled and unpacked they are
    // what deriving directly gives.
    const parts = events.filter((e) => e.kind === 'part');
    expect(parts.map((e) => (e as { name: string }).name)).toEqual(['graph', 'causality', 'steps', 'stateSpace']);
    const a = unpackAnalysis(structuredClone({ ...done.analysis, ...Object.fromEntries(parts.map((e) => [(e as { name: string }).name, (e as { value: unknown }).value])) }));
    const g = parseBondGraph(doc, 'ladder.json');
    const ss = deriveStateSpace(g, assignCausality(g));
    expect(a.stateSpace!.A).toEqual(ss.A);
    expect(a.stateSpace!.C).toEqual(ss.C);
    expect(a.stateSpace!.effectiveInertia).toEqual(ss.effectiveInertia);
    expect(a.doc.elements.map((e) => e.id)).toEqual(doc.elements.map((e) => e.id));
    expect(done.id).toBe(7);
  });

  it('a graph over a limit fails with reason "limit", naming it', () => {
    const e = run({ source: JSON.stringify(chainGraph(3000)), fileName: 'big.json', budget_ms: 60_000 }).at(-1);
    expect(e).toEqual({ kind: 'failed', id: 7, reason: 'limit', limit: 'elements', message: `big.json: the graph has 3,000 elements; the limit is ${BOND_GRAPH_LIMITS.elements} elements` });
  });

  it('work past the budget is stopped with reason "budget", saying during what', () => {
    // A clock that advances 10 ms per reading: a 25 ms budget runs out after a few checks.
    let t = 0;
    const events = run({ source: chainGraph(300), fileName: 'slow.json', budget_ms: 25 }, () => (t += 10));
    const last = events.at(-1)!;
    expect(last.kind).toBe('failed');
    if (last.kind !== 'failed') return;
    expect(last.reason).toBe('budget');
    expect(last.message).toMatch(/^slow\.json: stopped after 0\.0 s during [a-z ]+, the time allowed for one analysis; the graph is too costly to derive here$/);
  });

  it('a graph with a problem is an answer, not a failure: the problem is named', () => {
    const doc = chainGraph(12);
    doc.bonds[2].to = 'nowhere';
    const done = run({ source: doc, fileName: 'bad.json', budget_ms: 60_000 }).at(-1)!;
    expect(done.kind).toBe('done');
    if (done.kind === 'done' && done.request === 'analyse') {
      expect(done.analysis.problem).toMatchObject({ kind: 'parse', subject: 'bond 3' });
      expect(done.analysis.doc!.bonds[2].to).toBe('nowhere');
    }
  });

  it('packing transfers the matrices as buffers and loses nothing', () => {
    const g = parseBondGraph(chainGraph(40, { rigidEvery: 2 }), 'p.json');
    const c = assignCausality(g);
    const analysis = { doc: { format: 'ebike-bondgraph/1' as const, name: g.name, notes: '', elements: g.elements, bonds: g.bonds }, graph: g, causality: c, steps: [], symbols: new Map(), stateSpace: deriveStateSpace(g, c) };
    const { wire, transfer } = packAnalysis(analysis);
    expect(transfer.length).toBe(5);
    expect(wire.doc).toBeUndefined();
    expect(unpackAnalysis(wire).stateSpace).toEqual(analysis.stateSpace);
  });
});

/** A Worker stand-in that runs the service on a later macrotask (or never, when `silent`). */
function fakeWorker(opts: { silent?: boolean } = {}) {
  const made: { terminated: boolean; requests: BondGraphRequest[] }[] = [];
  const spawn = (): WorkerLike => {
    const rec = { terminated: false, requests: [] as BondGraphRequest[] };
    made.push(rec);
    const w: WorkerLike = {
      onmessage: null,
      onerror: null,
      postMessage(m) {
        rec.requests.push(m);
        if (opts.silent) return;
        setTimeout(() => {
          if (rec.terminated) return;
          handleBondGraphRequest(m, (e) => !rec.terminated && w.onmessage?.({ data: structuredClone(e) } as MessageEvent<BondGraphEvent>));
        }, 5);
      },
      terminate() {
        rec.terminated = true;
      },
    };
    return w;
  };
  return { spawn, made };
}

describe('bond-graph worker client', () => {
  it('resolves with the analysis and reports progress', async () => {
    const f = fakeWorker();
    const client = new BondGraphClient(f.spawn);
    const stages: string[] = [];
    const a = await client.analyse(chainGraph(100), 'c.json', { onProgress: (s) => stages.push(s) });
    expect(a.stateSpace!.states.length).toBeGreaterThan(30);
    expect(stages[0]).toBe('reading the graph');
    expect(client.busy).toBe(false);
  });

  it('Cancel terminates the worker and rejects with reason "cancelled"; the next request starts a new worker', async () => {
    const f = fakeWorker();
    const client = new BondGraphClient(f.spawn);
    const p = client.analyse(chainGraph(100), 'c.json');
    client.cancel();
    await expect(p).rejects.toMatchObject({ reason: 'cancelled', message: expect.stringMatching(/^c\.json: cancelled during /) });
    expect(f.made[0].terminated).toBe(true);
    await client.analyse(chainGraph(20), 'd.json');
    expect(f.made.length).toBe(2);
  });

  it('a newer request supersedes an older one still running', async () => {
    const f = fakeWorker();
    const client = new BondGraphClient(f.spawn);
    const old = client.analyse(chainGraph(100), 'old.json');
    const fresh = client.analyse(chainGraph(20), 'new.json');
    await expect(old).rejects.toBeInstanceOf(BondGraphRequestFailed);
    await expect(old).rejects.toMatchObject({ reason: 'superseded' });
    expect((await fresh).graph!.elements.length).toBe(20);
  });

  it('a worker that never answers is terminated after its budget and a grace period', async () => {
    vi.useFakeTimers();
    try {
      const f = fakeWorker({ silent: true });
      const client = new BondGraphClient(f.spawn);
      const p = client.analyse(chainGraph(20), 'stuck.json', { budget_ms: 1000 });
      const settled = expect(p).rejects.toMatchObject({ reason: 'budget', message: expect.stringMatching(/^stuck\.json: stopped after 1\.0 s/) });
      await vi.advanceTimersByTimeAsync(1000 + 2000 + 1);
      await settled;
      expect(f.made[0].terminated).toBe(true);
    } finally {
      vi.useRealTimers();
    }
  });
});

/** A Storage holding one item. */
function storageWith(text: string): Storage {
  const map = new Map([['ebike-bondgraph/1', text]]);
  return { getItem: (k: string) => map.get(k) ?? null, setItem: (k: string, v: string) => void map.set(k, v) } as unknown as Storage;
}

describe('saved bond-graph state', () => {
  it('a saved graph within the limits is restored', () => {
    const doc = chainGraph(BOND_GRAPH_LIMITS.elements);
    const s = loadStored(storageWith(JSON.stringify({ selected: 'edited', edited: { basedOn: 'fig4-15', doc } })));
    expect(s.selected).toBe('edited');
    expect(s.edited!.doc.elements.length).toBe(BOND_GRAPH_LIMITS.elements);
    expect(s.dropped).toBeUndefined();
  });

  it('a saved graph over a limit is dropped, the limit named; the selection goes back to the default', () => {
    const s = loadStored(storageWith(JSON.stringify({ selected: 'edited', edited: { basedOn: 'fig4-15', doc: chainGraph(3000) } })));
    expect(s).toEqual({ selected: 'fig4-15', dropped: `the saved edited graph: the graph has 3,000 elements; the limit is ${BOND_GRAPH_LIMITS.elements} elements; it was dropped` });
    const label = chainGraph(10);
    label.elements[3].label = 'x'.repeat(1_000_000);
    expect(loadStored(storageWith(JSON.stringify({ selected: 'edited', edited: { basedOn: 'fig4-15', doc: label } }))).dropped).toBe(
      `the saved edited graph: element ${label.elements[3].id}: the label has 1,000,000 characters; the limit is ${BOND_GRAPH_LIMITS.labelChars} characters; it was dropped`,
    );
  });

  it('an oversized or unreadable saved state is dropped before it is parsed', () => {
    const huge = loadStored(storageWith(`{"selected":"edited","junk":"${'x'.repeat(2 * BOND_GRAPH_LIMITS.jsonChars)}"}`));
    expect(huge.selected).toBe('fig4-15');
    expect(huge.dropped).toMatch(/^the saved edited graph was dropped: it is [\d,]+ characters; the limit is 2,000,000 characters$/);
    expect(loadStored(storageWith('{"selected":'))).toEqual({ selected: 'fig4-15', dropped: 'the saved bond-graph state was not valid JSON and was dropped' });
  });
});
