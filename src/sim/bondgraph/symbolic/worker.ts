/**
 * The symbolic derivation off the main thread: mathjs simplification of figure 4.15 takes about
 * half a second of CPU, more than a page task may (200 ms). Parses, assigns causality and derives
 * the numeric form again (cheap, and the worker trusts nothing it is sent), then the symbolic one.
 */
import { analyseGraph } from '../viewAnalysis.ts';
import { deriveSymbolic } from './stateSpace.ts';
import { symbolicTransfer } from './transfer.ts';
import type { SymbolicReply, SymbolicRequest } from './protocol.ts';

const text = (m: { toString(): string }[][]) => m.map((r) => r.map((c) => c.toString()));

self.onmessage = (ev: MessageEvent<SymbolicRequest>) => {
  const { id, json, fileName, transfers } = ev.data;
  const t0 = performance.now();
  let reply: SymbolicReply;
  try {
    const a = analyseGraph(json, fileName);
    if (!a.graph || !a.causality || !a.stateSpace) throw Object.assign(new Error(a.problem?.message ?? 'no equations'), { subject: a.problem?.subject });
    const sym = deriveSymbolic(a.graph, a.causality, a.symbols, a.stateSpace);
    reply = {
      id,
      ok: true,
      states: sym.states,
      inputs: sym.inputs,
      outputs: sym.outputs,
      A: text(sym.A),
      B: text(sym.B),
      C: text(sym.C),
      D: text(sym.D),
      parameters: sym.parameters,
      transfers: transfers.map(([input, output]) => {
        try {
          const tf = symbolicTransfer(sym, input, output);
          return { input, output, numerator: tf.numerator.map(String), denominator: tf.denominator.map(String) };
        } catch (e) {
          return { input, output, numerator: [], denominator: [], error: (e as Error).message };
        }
      }),
    };
  } catch (e) {
    reply = { id, ok: false, error: (e as Error).message, subject: (e as { subject?: string }).subject };
  }
  reply.cpu_ms = performance.now() - t0;
  (self as unknown as Worker).postMessage(reply);
};
