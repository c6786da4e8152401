/**
 * The Worker protocols' plumbing: each posted event carries its own transfer list (the ride
 * session's snapshots their buffers, everything else none), and the pool's batch session
 * answers init, streams one outcome a point then idle, and refuses what it cannot do.
 */
import { describe, expect, it } from 'vitest';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { findScenario } from '../src/sim/scenarios.ts';
import { Outgoing, SchedulerSession, type SnapshotEvent } from '../src/sim/schedulerProtocol.ts';
import { nodeRoads } from '../src/sim/sweep/nodePool.ts';
import { planSweep } from '../src/sim/sweep/plan.ts';
import { runSweepPoint } from '../src/sim/sweep/runPoint.ts';
import type { SweepSpec } from '../src/sim/sweep/types.ts';
import { BatchSession, type BatchEvent } from '../src/sim/worker/batchSession.ts';
import { core } from './helpers.ts';

describe('Worker protocol transfer lists', () => {
  it('a snapshot carries exactly its own buffers; a status carries none', () => {
    const scenario = findScenario('thesis-s1-battery-70')!;
    const session = new SchedulerSession(core);
    const out = session.handle({ type: 'load', id: 1, settings: scenario.settings, grade: loadLibraryRoute(scenario.routeId).grade });
    expect(out).toBeInstanceOf(Outgoing);
    const snap = out.posts.find((p) => p.event.type === 'snapshot')!;
    const status = out.posts.find((p) => p.event.type === 'status')!;
    const e = snap.event as SnapshotEvent;
    expect(snap.transfer).toEqual([e.data.buffer, e.outputs.buffer]);
    expect(status.transfer).toEqual([]);
    const step = session.handle({ type: 'step', id: 2 });
    for (const p of step.posts) {
      if (p.event.type === 'snapshot') expect(p.transfer).toEqual([p.event.data.buffer, p.event.outputs.buffer]);
      else expect(p.transfer).toEqual([]);
    }
  });
});

describe('batch session', () => {
  const spec: SweepSpec = { version: 1, base: { scenario: 'thesis-s3-regen' }, sampling: { kind: 'grid', axes: [{ name: 'gear_ratio', values: [1.4, 2.8, 9] }] } };
  const roads = nodeRoads(spec);
  const run = (session: BatchSession, msg: unknown) => {
    const events: BatchEvent[] = [];
    session.handle(msg, (out) => events.push(...out.events));
    return events;
  };
  it('answers init, then one outcome a point as it finishes, then idle', () => {
    const session = new BatchSession(core);
    expect(run(session, { type: 'jobs', points: [] })).toEqual([{ type: 'error', message: 'jobs before init' }]);
    expect(run(session, { type: 'init', spec, roads })).toEqual([{ type: 'ready' }]);
    const points = planSweep(spec);
    const events = run(session, { type: 'jobs', points });
    expect(events.map((e) => e.type)).toEqual(['outcome', 'outcome', 'outcome', 'idle']);
    const outcomes = events.flatMap((e) => (e.type === 'outcome' ? [e.outcome] : []));
    expect(outcomes).toEqual(points.map((p) => runSweepPoint(core, spec, p, roads)));
    expect(outcomes[2]).toMatchObject({ ok: false, field: 'gear_ratio' });
    expect(events.every((e) => e.type !== 'outcome' || e.run_ms >= 0)).toBe(true);
    expect(run(session, { type: 'dance' })).toEqual([{ type: 'error', message: 'not a batch command (type "dance")' }]);
  });
});
