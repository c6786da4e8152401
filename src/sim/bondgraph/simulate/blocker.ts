/**
 * What stops a graph from being simulated before any run: a causal conflict, or an algebraic loop
 * (an R whose causality SCAP chose arbitrarily, so its equations are implicit). compileModel
 * refuses a run with exactly this message; the panel says it beside Run as soon as the graph is
 * shown, so that Run is not offered for a graph it can only refuse.
 */
import type { Causality } from '../causality.ts';

export interface SimulationBlocker {
  message: string;
  /** The element to mark on the drawing. */
  subject: string;
}

export function simulationBlocker(where: string, causality: Pick<Causality, 'conflicts' | 'algebraicLoops'>): SimulationBlocker | undefined {
  const c = causality.conflicts[0];
  if (c) return { message: `${where}: cannot simulate: causal conflict at ${c.element}: ${c.explanation}`, subject: c.element };
  const l = causality.algebraicLoops[0];
  if (l) {
    return {
      message:
        `${where}: cannot simulate: algebraic loop at ${l.element} (bond ${l.bonds.join(', ')}): its causality had to be chosen arbitrarily, ` +
        'so its equations are implicit; a small storage (I or C) in the loop makes them explicit',
      subject: l.element,
    };
  }
  return undefined;
}
