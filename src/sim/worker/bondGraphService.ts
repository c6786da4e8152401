/**
 * What the bond-graph worker does with one request, as a plain function (so Node tests run it
 * without a Worker): run the analysis with a budget check between units of work, post progress at
 * most every 50 ms, and answer with the result or a failure that says why (a limit, the budget, or
 * an unexpected error). Nothing escapes as an exception.
 */
import { BondGraphLimitError } from '../bondgraph/limits.ts';
import { analyseGraph } from '../bondgraph/viewAnalysis.ts';
import { packAnalysis, WIRE_PARTS, type BondGraphEvent, type BondGraphRequest, type WireAnalysis } from './bondGraphProtocol.ts';

export class BudgetExceeded extends Error {
  override name = 'BudgetExceeded';
}

const PROGRESS_EVERY_MS = 50;

export function budgetMessage(fileName: string, budget_ms: number, stage: string): string {
  return `${fileName}: stopped after ${(budget_ms / 1000).toFixed(1)} s during ${stage}, the time allowed for one analysis; the graph is too costly to derive here`;
}

export function handleBondGraphRequest(req: BondGraphRequest, post: (e: BondGraphEvent, transfer?: ArrayBuffer[]) => void, now: () => number = () => performance.now()): void {
  const start = now();
  let stage = 'reading the graph';
  let lastPost = -Infinity;
  const check = () => {
    if (now() - start > req.budget_ms) throw new BudgetExceeded(budgetMessage(req.fileName, req.budget_ms, stage));
  };
  const onProgress = (s: string, done: number, total: number) => {
    stage = s;
    const t = now();
    if (t - lastPost < PROGRESS_EVERY_MS && done !== 0) return;
    lastPost = t;
    post({ kind: 'progress', id: req.id, stage: s, done, total });
  };
  try {
    switch (req.kind) {
      case 'analyse': {
        const analysis = analyseGraph(req.source, req.fileName, { onProgress, check });
        check();
        const { wire, transfer } = packAnalysis(analysis);
        const rest: Record<string, unknown> = { ...wire };
        for (const name of WIRE_PARTS) {
          if (rest[name] === undefined) continue;
          post({ kind: 'part', id: req.id, name, value: rest[name] }, name === 'stateSpace' ? transfer : undefined);
          delete rest[name];
        }
        post({ kind: 'done', request: 'analyse', id: req.id, analysis: rest as WireAnalysis, elapsed_ms: now() - start });
        return;
      }
    }
  } catch (e) {
    if (e instanceof BondGraphLimitError) post({ kind: 'failed', id: req.id, reason: 'limit', message: e.message, limit: e.limit });
    else if (e instanceof BudgetExceeded) post({ kind: 'failed', id: req.id, reason: 'budget', message: e.message });
    else post({ kind: 'failed', id: req.id, reason: 'error', message: `${req.fileName}: ${(e as Error).message ?? String(e)}` });
  }
}
