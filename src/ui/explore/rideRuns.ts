/** Rides scenario-set runs on their own Worker (started at the first comparison, ended at dispose). */
import type { RunSummary } from '../../sim/run.ts';
import type { RiddenSeries } from '../../sim/scenarioSets/rideRun.ts';
import type { ScenarioRun } from '../../sim/scenarioSets/schema.ts';
import type { SweepMetrics } from '../../sim/sweep/types.ts';
import type { RiddenRun } from './setsView.ts';

type Result = { ok: true; summary: RunSummary; metrics: SweepMetrics; series: RiddenSeries } | { ok: false; error: string; field?: string };

export class RunRider {
  private worker: Worker | undefined;
  private next = 1;
  private readonly waiting = new Map<number, (r: Result[]) => void>();

  ride = (runs: ScenarioRun[]): Promise<RiddenRun[]> => {
    this.worker ??= this.start();
    const id = this.next++;
    return new Promise<Result[]>((resolve) => {
      this.waiting.set(id, resolve);
      this.worker!.postMessage({ id, runs });
    }).then((results) =>
      results.map((r, k) => ({
        run: runs[k],
        outcome: r.ok ? { index: k, inputs: {}, ok: true as const, metrics: r.metrics, summary: r.summary } : { index: k, inputs: {}, ok: false as const, error: r.error, ...(r.field ? { field: r.field } : {}) },
        ...(r.ok ? { series: r.series } : {}),
      })),
    );
  };

  private start(): Worker {
    const w = new Worker(new URL('../../sim/scenarioSets/rideWorker.ts', import.meta.url), { type: 'module' });
    w.onmessage = (e: MessageEvent<{ id: number; results: Result[] }>) => {
      this.waiting.get(e.data.id)?.(e.data.results);
      this.waiting.delete(e.data.id);
    };
    w.onerror = (e) => {
      for (const done of this.waiting.values()) done([{ ok: false, error: `the ride worker failed: ${e.message}` }]);
      this.waiting.clear();
    };
    return w;
  }

  dispose(): void {
    this.worker?.terminate();
    this.worker = undefined;
  }
}
