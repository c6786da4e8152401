/**
 * How far given bond values are from a graph's junction laws: at a 1-junction every bond has
 * the same flow and the efforts sum to zero with the half-arrows' signs; at a 0-junction every
 * bond has the same effort and the flows sum to zero. Each residual is relative to the largest
 * term in its sum (or the common variable), so 1e-9 means "holds to rounding".
 */
import type { BondGraph } from './types.ts';

export interface JunctionCheck {
  element: string;
  type: '0' | '1';
  /** Σ s·e (1-junction) or Σ s·f (0-junction), s = +1 for a half-arrow into the junction. */
  sum: number;
  /** Largest difference of the common variable between two bonds. */
  spread: number;
  /** max(|sum|, spread) over the largest magnitude involved (0 when all terms are 0). */
  relative: number;
}

export function junctionChecks(graph: BondGraph, values: Map<number, { effort: number; flow: number }>): JunctionCheck[] {
  const out: JunctionCheck[] = [];
  const at = new Map<string, typeof graph.bonds>();
  for (const b of graph.bonds) {
    for (const end of [b.from, b.to]) {
      const list = at.get(end);
      if (list) list.push(b);
      else at.set(end, [b]);
    }
  }
  for (const j of graph.elements) {
    if (j.type !== '0' && j.type !== '1') continue;
    const bonds = at.get(j.id) ?? [];
    const summed = bonds.map((b) => {
      const v = values.get(b.number) ?? { effort: NaN, flow: NaN };
      const s = b.to === j.id ? 1 : -1;
      return j.type === '1' ? { term: s * v.effort, common: v.flow } : { term: s * v.flow, common: v.effort };
    });
    const sum = summed.reduce((a, x) => a + x.term, 0);
    const commons = summed.map((x) => x.common);
    const spread = Math.max(...commons) - Math.min(...commons);
    const scale = Math.max(...summed.map((x) => Math.abs(x.term)), ...commons.map(Math.abs));
    const relative = scale === 0 ? 0 : Math.max(Math.abs(sum), spread) / scale;
    out.push({ element: j.id, type: j.type, sum, spread, relative: Number.isNaN(relative) ? Infinity : relative });
  }
  return out;
}
