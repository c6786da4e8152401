/**
 * Messages between the page and the bond-graph worker (bondGraphWorker.ts). Every request has a
 * `kind` and an `id`; the worker answers with progress events and exactly one `done` or `failed`
 * carrying the same id. Only `analyse` exists now; issue 13's simulation of any graph, symbolic
 * equations and Bode plots are meant to be further request kinds with their own result types,
 * answered the same way (and cancelled the same way: the page terminates the worker).
 */
import type { GraphAnalysis } from '../bondgraph/viewAnalysis.ts';

export interface AnalyseRequest {
  kind: 'analyse';
  id: number;
  /** A graph file's text (an import) or a document object (an edit, a stored working copy). */
  source: string | unknown;
  fileName: string;
  /** Wall-clock budget in ms; past it the worker stops and answers `failed` with reason 'budget'. */
  budget_ms: number;
}

export type BondGraphRequest = AnalyseRequest;

export interface ProgressEvent {
  kind: 'progress';
  id: number;
  stage: string;
  done: number;
  total: number;
}

export interface AnalyseDone {
  kind: 'done';
  request: 'analyse';
  id: number;
  analysis: GraphAnalysis;
  elapsed_ms: number;
}

export type FailureReason = 'limit' | 'budget' | 'error';

export interface FailedEvent {
  kind: 'failed';
  id: number;
  reason: FailureReason;
  message: string;
  /** For reason 'limit': which limit (limits.ts key). */
  limit?: string;
}

export type BondGraphEvent = ProgressEvent | AnalyseDone | FailedEvent;
