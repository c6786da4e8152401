/**
 * The worker's simulate and export request kinds without a browser: progress events carry every
 * bond's effort and flow as the run advances, the result (its series transferred as Float64Arrays)
 * is what simulateBondGraph gives, a refusal names its element (subject), the budget stops a long
 * run with that said, and export answers with the script.
 */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseBondGraph } from '../src/sim/bondgraph/parse.ts';
import { simulateBondGraph } from '../src/sim/bondgraph/simulate/index.ts';
import type { BondGraphEvent, BondGraphRequest, WireSimulateOptions } from '../src/sim/worker/bondGraphProtocol.ts';
import { handleBondGraphRequest } from '../src/sim/worker/bondGraphService.ts';
import { chainGraph } from './fixtures/bondgraphs/generateChain.ts';

const fig411 = readFileSync(fileURLToPath(new URL('../public/bondgraphs/fig4-11.json', import.meta.url)), 'utf8');
const options: WireSimulateOptions = { t_end_s: 2, samples: 200, sources: { Se1: { kind: 'constant', value: 12 } } };

function run(req: Partial<BondGraphRequest> & { kind: 'simulate' | 'export' }, now?: () => number): BondGraphEvent[] {
  const events: BondGraphEvent[] = [];
  handleBondGraphRequest({ id: 3, source: fig411, fileName: 'fig4-11.json', budget_ms: 60_000, options, ...req } as BondGraphRequest, (e) => events.push(e), now);
  return events;
}

describe('bond-graph worker: simulate', () => {
  it('progress with bond values, then the same result as in Node', () => {
    let clock = 0;
    const events = run({ kind: 'simulate' }, () => (clock += 10));
    const progress = events.filter((e) => e.kind === 'sim-progress');
    expect(progress.length).toBeGreaterThan(3);
    const last = events.at(-1)!;
    expect(last.kind === 'done' && last.request === 'simulate').toBe(true);
    if (last.kind !== 'done' || last.request !== 'simulate') return;
    const direct = simulateBondGraph(parseBondGraph(fig411, 'fig4-11.json'), options);
    expect(last.result.final.states).toEqual(direct.final.states);
    expect(last.result.t_s).toBeInstanceOf(Float64Array);
    expect(Array.from(last.result.stateSeries[1])).toEqual(direct.stateSeries[1]);
    // the last progress event is the end of the run, its bond values the final ones
    const p = progress.at(-1)!;
    if (p.kind !== 'sim-progress') return;
    expect(p.t_s).toBe(2);
    expect(p.bondNumbers).toEqual(direct.bondNumbers);
    expect(Array.from(p.flow)).toEqual(direct.final.flow);
  });

  it('a refusal names its element', () => {
    const doc = JSON.parse(fig411);
    doc.elements.find((e: { id: string }) => e.id === 'R3').law = 'sqrt(f) * 0 + e';
    const last = run({ kind: 'simulate', source: doc }).at(-1)!;
    expect(last).toMatchObject({ kind: 'failed', reason: 'error', subject: 'R3' });
    if (last.kind === 'failed') expect(last.message).toMatch(/R3/);
  });

  it('the budget stops a long run and says so', () => {
    let clock = 0;
    const last = run({ kind: 'simulate', source: chainGraph(200), fileName: 'ladder.json', budget_ms: 1000, options: { t_end_s: 86_400, sources: { Se: { kind: 'constant', value: 1 } } } }, () => (clock += 1)).at(-1)!;
    expect(last).toMatchObject({ kind: 'failed', reason: 'budget' });
    if (last.kind === 'failed') expect(last.message).toMatch(/^ladder\.json: the simulation stopped after 1\.0 s while integrating.*, the time allowed for one run; try a shorter end time$/);
  });

  it('export answers with the script', () => {
    const last = run({ kind: 'export', format: 'python' } as never).at(-1)!;
    expect(last.kind === 'done' && last.request === 'export' && last.text.startsWith('#!/usr/bin/env python3')).toBe(true);
  });
});
