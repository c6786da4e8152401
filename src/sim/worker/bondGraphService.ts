/**
 * What the bond-graph worker does with one request, as a plain function (so Node tests run it
 * without a Worker): run the analysis with a budget check between units of work, post progress at
 * most every 50 ms, and answer with the result or a failure that says why (a limit, the budget, or
 * an unexpected error). Nothing escapes as an exception.
 */
import { BondGraphError } from '../bondgraph/errors.ts';
import { BondGraphLimitError } from '../bondgraph/limits.ts';
import { analyseGraph } from '../bondgraph/viewAnalysis.ts';
import { parseBondGraph } from '../bondgraph/parse.ts';
import { simulateBondGraph } from '../bondgraph/simulate/run.ts';
import { exportScript } from '../bondgraph/export/scripts.ts';
import { packAnalysis, packSimulation, WIRE_PARTS, type BondGraphEvent, type BondGraphRequest, type WireAnalysis } from './bondGraphProtocol.ts';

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
    if (now() - start > req.budget_ms) {
      throw new BudgetExceeded(
        req.kind === 'simulate'
          ? `${req.fileName}: the simulation stopped after ${(req.budget_ms / 1000).toFixed(1)} s while ${stage}, the time allowed for one run; try a shorter end time`
          : budgetMessage(req.fileName, req.budget_ms, stage),
      );
    }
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
      case 'export': {
        const graph = parseBondGraph(req.source, req.fileName);
        const text = exportScript(graph, req.format, req.options);
        post({ kind: 'done', request: 'export', id: req.id, text, elapsed_ms: now() - start });
        return;
      }
      case 'simulate': {
        stage = 'compiling the graph';
        const graph = parseBondGraph(req.source, req.fileName);
        stage = 'integrating';
        let lastSim = -Infinity;
        const result = simulateBondGraph(graph, {
          ...req.options,
          check,
          onProgress: (p) => {
            const t = now();
            if (t - lastSim < PROGRESS_EVERY_MS && p.t_s < p.t_end_s) return;
            lastSim = t;
            stage = `integrating (t = ${p.t_s.toPrecision(4)} of ${p.t_end_s} s)`;
            post({ kind: 'sim-progress', id: req.id, t_s: p.t_s, t_end_s: p.t_end_s, steps: p.steps, bondNumbers: graph.bonds.map((b) => b.number).sort((a, b) => a - b), effort: p.effort, flow: p.flow }, [p.effort.buffer as ArrayBuffer, p.flow.buffer as ArrayBuffer]);
          },
        });
        const { wire, transfer } = packSimulation(result);
        post({ kind: 'done', request: 'simulate', id: req.id, result: wire, elapsed_ms: now() - start }, transfer);
        return;
      }
    }
  } catch (e) {
    if (e instanceof BondGraphError && !(e instanceof BondGraphLimitError)) post({ kind: 'failed', id: req.id, reason: 'error', message: e.message, ...(e.subject ? { subject: e.subject } : {}) });
    else if (e instanceof BondGraphLimitError) post({ kind: 'failed', id: req.id, reason: 'limit', message: e.message, limit: e.limit });
    else if (e instanceof BudgetExceeded) post({ kind: 'failed', id: req.id, reason: 'budget', message: e.message });
    else post({ kind: 'failed', id: req.id, reason: 'error', message: `${req.fileName}: ${(e as Error).message ?? String(e)}` });
  }
}
