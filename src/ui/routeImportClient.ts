/**
 * The page's handle on the route Worker (src/sim/worker/routeWorker.ts): route jobs
 * (import, library file, saved route, re-smoothing, elevation edits) run there and
 * come back as a PreparedRoad, bounded in size whatever the file.
 *
 * One job at a time: a new one supersedes the one running. A job is stopped by
 * terminating the worker, the only way to interrupt synchronous work, and a fresh
 * worker takes the next one. Each job has a budget (ROUTE_BUDGET_MS, RESTORE_BUDGET_MS):
 * past it the job is stopped and rejected with a RouteWorkError of kind 'budget'
 * whose message says so; Cancel gives kind 'cancelled'. The caller keeps the route it
 * had: nothing here touches the page.
 */
import { unpackRoad, type RouteJobMessage, type RouteWorkerEvent } from '../sim/worker/routeProtocol.ts';
import type { PreparedRoad, RouteJob } from '../sim/worker/routeJob.ts';

/** An import of 1 000 000 points takes a few seconds; 30 s is a file the page should not try to ride. */
export const ROUTE_BUDGET_MS = 30_000;
/** A saved route has at most 5 000 points (dashboardState.ts); 10 s means something is wrong with it. */
export const RESTORE_BUDGET_MS = 10_000;

/** superseded: a newer job took over, and the caller should let it be (no message, no fallback). */
export type RouteWorkErrorKind = 'cancelled' | 'superseded' | 'budget' | 'failed' | 'crashed';

export class RouteWorkError extends Error {
  override name = 'RouteWorkError';
  constructor(message: string, readonly kind: RouteWorkErrorKind) {
    super(message);
  }
}

export interface WorkerLike {
  postMessage(message: RouteJobMessage): void;
  terminate(): void;
  onmessage: ((e: MessageEvent<RouteWorkerEvent>) => void) | null;
  onerror: ((e: ErrorEvent) => void) | null;
}

export interface RouteWorkProgress {
  label: string;
  stage: string;
  started_ms: number;
}

export interface RouteWorkOptions {
  createWorker?: () => WorkerLike;
  /** Called when a job starts, changes stage, and (with undefined) when it ends. */
  onProgress?(progress: RouteWorkProgress | undefined): void;
}

const defaultWorker = (): WorkerLike =>
  new Worker(new URL('../sim/worker/routeWorker.ts', import.meta.url), { type: 'module' }) as unknown as WorkerLike;

interface Running {
  id: number;
  label: string;
  resolve(road: PreparedRoad): void;
  reject(e: RouteWorkError): void;
  timer: ReturnType<typeof setTimeout>;
  progress: RouteWorkProgress;
}

export class RouteImportClient {
  private worker: WorkerLike | undefined;
  private running: Running | undefined;
  private nextId = 1;
  private readonly createWorker: () => WorkerLike;

  constructor(private readonly options: RouteWorkOptions = {}) {
    this.createWorker = options.createWorker ?? defaultWorker;
  }

  get busy(): boolean {
    return this.running !== undefined;
  }

  /** Runs a job; label names it in messages ("Importing big.gpx"). */
  run(job: RouteJob, label: string, budget_ms = ROUTE_BUDGET_MS): Promise<PreparedRoad> {
    if (this.running) this.stop(`${this.running.label} was superseded by ${label.toLowerCase()}`, 'superseded');
    const worker = this.ensureWorker();
    const id = this.nextId++;
    performance.mark?.('route-work-start');
    return new Promise<PreparedRoad>((resolve, reject) => {
      const timer = setTimeout(
        () => this.stop(`${label} took longer than ${(budget_ms / 1000).toFixed(0)} s and was stopped; the route you had stays`, 'budget'),
        budget_ms,
      );
      const progress = { label, stage: 'starting', started_ms: performance.now() };
      this.running = { id, label, resolve, reject, timer, progress };
      this.options.onProgress?.(progress);
      worker.postMessage({ id, job });
      // What the job costs the main thread before the worker has it (copying the job): read by tests/browser/import.test.ts.
      performance.measure?.('route-work-post', 'route-work-start');
    });
  }

  /** Stops the job running, if any (the Cancel button). */
  cancel(): void {
    if (this.running) this.stop(`${this.running.label} was cancelled; the route you had stays`, 'cancelled');
  }

  /** Ends the worker and any job (superseded: the view that asked is gone). */
  dispose(): void {
    this.stop(`${this.running?.label ?? 'Route work'} was stopped: the view closed`, 'superseded');
  }

  private ensureWorker(): WorkerLike {
    if (this.worker) return this.worker;
    const worker = this.createWorker();
    worker.onmessage = (e) => this.receive(e.data);
    worker.onerror = (e) => {
      e.preventDefault?.();
      this.worker?.terminate();
      this.worker = undefined;
      this.settle()?.reject(new RouteWorkError(`the route worker failed (${e.message || 'no message'}); the route you had stays`, 'crashed'));
    };
    this.worker = worker;
    return worker;
  }

  private receive(e: RouteWorkerEvent): void {
    const running = this.running;
    if (!running || e.id !== running.id) return; // a superseded job's late words
    if (e.type === 'progress') {
      running.progress = { ...running.progress, stage: e.stage };
      this.options.onProgress?.(running.progress);
    } else if (e.type === 'done') {
      // With route-work-start: the span tests/browser/import.test.ts holds to no long task.
      performance.mark?.('route-work-done');
      const road = unpackRoad(e.packed);
      const running = this.settle();
      // The caller draws the route in a task of its own, not in the one that read the message.
      setTimeout(() => running?.resolve(road), 0);
    } else {
      this.settle()?.reject(new RouteWorkError(e.message, 'failed'));
    }
  }

  private settle(): Running | undefined {
    const running = this.running;
    if (!running) return undefined;
    clearTimeout(running.timer);
    this.running = undefined;
    this.options.onProgress?.(undefined);
    return running;
  }

  private stop(message: string, kind: RouteWorkErrorKind): void {
    this.worker?.terminate();
    this.worker = undefined;
    this.settle()?.reject(new RouteWorkError(message, kind));
  }
}

export const isSuperseded = (e: unknown): boolean => e instanceof RouteWorkError && e.kind === 'superseded';
