/**
 * The pool's Worker side as a plain object, beside the stateful ride session
 * (schedulerProtocol.ts): stateless jobs over runRide. `init` gives the spec and its roads
 * once; each `jobs` message is a few points, and each finished point is posted at once as an
 * `outcome` (so the pool sees progress and can time out one job), then `idle` when the
 * message's points are done. Free of Worker globals: browser Workers (sweepWorker.ts),
 * worker_threads (sweep/nodeWorker.ts) and tests drive it the same way.
 */
import { Outgoing } from '../schedulerProtocol.ts';
import { PlantCache } from '../sweep/plantCache.ts';
import { runSweepPoint } from '../sweep/runPoint.ts';
import type { SweepOutcome, SweepPoint, SweepRoads, SweepSpec } from '../sweep/types.ts';
import type { EbikeCore } from '../wasm/ebikeCore.ts';

export type BatchCommand =
  | { type: 'init'; spec: SweepSpec; roads: SweepRoads }
  | { type: 'jobs'; points: SweepPoint[] };

export type BatchEvent =
  | { type: 'ready' }
  | { type: 'outcome'; outcome: SweepOutcome; run_ms: number }
  | { type: 'idle' }
  | { type: 'error'; message: string };

export class BatchSession {
  private spec: SweepSpec | undefined;
  private roads: SweepRoads = {};
  /** One plant reused while the model and road stay (plantCache.ts). */
  private readonly plants = new PlantCache();

  constructor(
    readonly core: EbikeCore,
    private readonly now: () => number = () => performance.now(),
  ) {}

  /** Handles one command; events go to emit as they happen (an outcome as soon as its run ends). */
  handle(msg: unknown, emit: (out: Outgoing<BatchEvent>) => void): void {
    const one = (event: BatchEvent) => {
      const out = new Outgoing<BatchEvent>();
      out.push(event);
      emit(out);
    };
    const cmd = msg as BatchCommand | null;
    if (cmd?.type === 'init') {
      this.plants.drop();
      this.spec = cmd.spec;
      this.roads = cmd.roads;
      one({ type: 'ready' });
      return;
    }
    if (cmd?.type === 'jobs' && Array.isArray(cmd.points)) {
      if (!this.spec) return one({ type: 'error', message: 'jobs before init' });
      for (const point of cmd.points) {
        const t0 = this.now();
        const outcome = runSweepPoint(this.core, this.spec, point, this.roads, this.plants);
        one({ type: 'outcome', outcome, run_ms: this.now() - t0 });
      }
      one({ type: 'idle' });
      return;
    }
    one({ type: 'error', message: `not a batch command (type ${JSON.stringify((cmd as { type?: unknown } | null)?.type)})` });
  }
}
