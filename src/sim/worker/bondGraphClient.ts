/**
 * The page's handle on the bond-graph worker: one request at a time, a promise per request,
 * progress callbacks, and cancelling by terminating the worker (the next request starts a fresh
 * one). A newer request supersedes an older one still running, which is cancelled: the panel only
 * ever wants the analysis of the graph it is about to show. If the worker does not answer within
 * its budget plus a grace period (stuck, or dead), it is terminated and the request fails with
 * reason 'budget', so the page never waits forever.
 */
import type { GraphAnalysis } from '../bondgraph/viewAnalysis.ts';
import {
  unpackAnalysis,
  type BondGraphEvent,
  type BondGraphRequest,
  type FailureReason,
  type SimulateProgressEvent,
  type WireAnalysis,
  type WireSimulateOptions,
  type WireSimulation,
} from './bondGraphProtocol.ts';
import { budgetMessage } from './bondGraphService.ts';

/** Default time allowed for one analysis: a graph at every limit takes well under a second. */
export const ANALYSIS_BUDGET_MS = 5_000;
/** Default time allowed for one simulation. */
export const SIMULATION_BUDGET_MS = 60_000;
/** How long past its budget a silent worker is given before it is terminated. */
const GRACE_MS = 2_000;

export class BondGraphRequestFailed extends Error {
  override name = 'BondGraphRequestFailed';
  constructor(
    message: string,
    readonly reason: FailureReason | 'cancelled' | 'superseded',
    readonly limit?: string,
    /** The element or bond the refusal names, when there is one. */
    readonly subject?: string,
  ) {
    super(message);
  }
}

export interface WorkerLike {
  onmessage: ((e: MessageEvent<BondGraphEvent>) => void) | null;
  onerror: ((e: ErrorEvent) => void) | null;
  postMessage(m: BondGraphRequest): void;
  terminate(): void;
}

export type Progress = (stage: string, done: number, total: number) => void;

interface Pending {
  id: number;
  fileName: string;
  budget_ms: number;
  resolve(a: never): void;
  onSimProgress?: (e: SimulateProgressEvent) => void;
  reject(e: BondGraphRequestFailed): void;
  onProgress?: Progress;
  stage: string;
  timer: ReturnType<typeof setTimeout>;
  /** Parts of the result that came ahead of `done`. */
  parts: Record<string, unknown>;
}

export class BondGraphClient {
  private worker: WorkerLike | undefined;
  private pending: Pending | undefined;
  private nextId = 1;

  constructor(private readonly spawn: () => WorkerLike = () => new Worker(new URL('./bondGraphWorker.ts', import.meta.url), { type: 'module' }) as unknown as WorkerLike) {}

  /** Whether a request is running. */
  get busy(): boolean {
    return this.pending !== undefined;
  }

  analyse(source: string | unknown, fileName: string, options: { onProgress?: Progress; budget_ms?: number } = {}): Promise<GraphAnalysis> {
    if (this.pending) this.stop('superseded', 'superseded by a newer request');
    const worker = this.ensureWorker();
    const id = this.nextId++;
    const budget_ms = options.budget_ms ?? ANALYSIS_BUDGET_MS;
    return new Promise<GraphAnalysis>((resolve, reject) => {
      const timer = setTimeout(() => {
        if (this.pending?.id !== id) return;
        this.stop('budget', budgetMessage(fileName, budget_ms, this.pending.stage));
      }, budget_ms + GRACE_MS);
      this.pending = { id, fileName, budget_ms, resolve: resolve as (a: never) => void, reject, onProgress: options.onProgress, stage: 'starting the worker', timer, parts: {} };
      worker.postMessage({ kind: 'analyse', id, source, fileName, budget_ms });
    });
  }

  /** The graph's model as a Python or Octave script, written in the worker. */
  exportScript(source: string | unknown, fileName: string, format: 'python' | 'octave', options: WireSimulateOptions): Promise<string> {
    if (this.pending) this.stop('superseded', 'superseded by a newer request');
    const worker = this.ensureWorker();
    const id = this.nextId++;
    const budget_ms = ANALYSIS_BUDGET_MS;
    return new Promise<string>((resolve, reject) => {
      const timer = setTimeout(() => this.pending?.id === id && this.stop('budget', `${fileName}: the export did not answer in time`), budget_ms + GRACE_MS);
      this.pending = { id, fileName, budget_ms, resolve: resolve as (a: never) => void, reject, stage: 'writing the script', timer, parts: {} };
      worker.postMessage({ kind: 'export', id, source, fileName, budget_ms, format, options });
    });
  }

  /** Simulates a graph (its file text or document) in the worker; progress carries the latest bond values. */
  simulate(source: string | unknown, fileName: string, options: WireSimulateOptions, on: { onProgress?: (e: SimulateProgressEvent) => void; budget_ms?: number } = {}): Promise<WireSimulation> {
    if (this.pending) this.stop('superseded', 'superseded by a newer request');
    const worker = this.ensureWorker();
    const id = this.nextId++;
    const budget_ms = on.budget_ms ?? SIMULATION_BUDGET_MS;
    return new Promise<WireSimulation>((resolve, reject) => {
      const timer = setTimeout(() => {
        if (this.pending?.id !== id) return;
        this.stop('budget', `${fileName}: the simulation did not answer within ${(budget_ms / 1000).toFixed(0)} s and was stopped`);
      }, budget_ms + GRACE_MS);
      this.pending = { id, fileName, budget_ms, resolve: resolve as (a: never) => void, reject, onSimProgress: on.onProgress, stage: 'starting the worker', timer, parts: {} };
      worker.postMessage({ kind: 'simulate', id, source, fileName, budget_ms, options });
    });
  }

  /** Stops the running request (its promise rejects with reason 'cancelled'). */
  cancel(): void {
    if (this.pending) this.stop('cancelled', `${this.pending.fileName}: cancelled during ${this.pending.stage}`);
  }

  dispose(): void {
    this.cancel();
    this.worker?.terminate();
    this.worker = undefined;
  }

  private ensureWorker(): WorkerLike {
    if (this.worker) return this.worker;
    const w = this.spawn();
    w.onmessage = (e) => this.receive(e.data);
    w.onerror = (e) => {
      e.preventDefault?.();
      const p = this.pending;
      if (p) this.stop('error', `${p.fileName}: the bond-graph worker failed (${e.message || 'it could not be started'})`);
    };
    this.worker = w;
    return w;
  }

  /** Terminates the worker (the only way to stop a running derivation) and rejects the request. */
  private stop(reason: BondGraphRequestFailed['reason'], message: string): void {
    const p = this.pending;
    this.pending = undefined;
    this.worker?.terminate();
    this.worker = undefined;
    if (!p) return;
    clearTimeout(p.timer);
    p.reject(new BondGraphRequestFailed(message, reason));
  }

  private receive(e: BondGraphEvent): void {
    const p = this.pending;
    if (!p || e.id !== p.id) return;
    if (e.kind === 'progress') {
      p.stage = e.stage;
      p.onProgress?.(e.stage, e.done, e.total);
      return;
    }
    if (e.kind === 'part') {
      p.parts[e.name] = e.value;
      return;
    }
    if (e.kind === 'sim-progress') {
      p.stage = `integrating (t = ${e.t_s.toPrecision(4)} of ${e.t_end_s} s)`;
      p.onSimProgress?.(e);
      return;
    }
    this.pending = undefined;
    clearTimeout(p.timer);
    if (e.kind === 'done' && e.request === 'export') {
      (p.resolve as (t: string) => void)(e.text);
    } else if (e.kind === 'done' && e.request === 'simulate') {
      const r = e.result;
      setTimeout(() => (p.resolve as (r: WireSimulation) => void)(r), 0);
    } else if (e.kind === 'done') {
      // Unpacking and whatever the caller does with the result each get a task of their own,
      // apart from the one that deserialized the message: three short tasks, not one long one.
      const wire = { ...e.analysis, ...p.parts } as WireAnalysis;
      setTimeout(() => {
        const a = unpackAnalysis(wire);
        setTimeout(() => (p.resolve as (a: GraphAnalysis) => void)(a), 0);
      }, 0);
    } else p.reject(new BondGraphRequestFailed(e.message, e.reason, e.limit, e.subject));
  }
}
