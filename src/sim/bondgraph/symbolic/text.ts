/**
 * A symbolic entry as text with the graph's parameter symbols (RA / LA) instead of the internal
 * names (k1 / k0): for tests, tooltips and accessible labels. The MathML form is mathml.ts's.
 */
import { SymbolNode, type MathNode } from 'mathjs';
import type { MathSymbol } from '../symbols.ts';
import type { SymbolicStateSpace } from './stateSpace.ts';

export const symbolName = (s: MathSymbol) => (s.sub ? `${s.base}_${s.sub}` : s.base);

export function symbolicText(node: MathNode, sym: Pick<SymbolicStateSpace, 'parameters'>): string {
  const names = new Map(sym.parameters.map((p) => [p.name, symbolName(p.symbol)]));
  return node
    .transform((n) => (n.type === 'SymbolNode' && names.has((n as SymbolNode).name) ? new SymbolNode(names.get((n as SymbolNode).name)!) : n))
    .toString();
}
