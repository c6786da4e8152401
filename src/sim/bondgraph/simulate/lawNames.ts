/**
 * The names an element's law may read (docs/bondgraph.md, "Simulation"): time `t` (s), the element's
 * own parameters by name, the variables of its own bond as `e`, `f` (one-ports) and `p`/`q` (its
 * storage state), every bond's e<k> and f<k>, and every storage's p<k> or q<k>. Parameter names that
 * are not identifiers, or that would hide a variable, are left out rather than refused, so a graph
 * without laws never fails because of a parameter's name.
 */
import { parseExpression, RuleError, type Expression } from '../../rules/index.ts';
import { ONE_PORTS, type Bond, type BondElement } from '../types.ts';

const IDENT = /^[A-Za-z_][A-Za-z0-9_]*$/;

export interface LawContext {
  /** Every bond of the graph. */
  bonds: readonly Bond[];
  /** The element of each storage bond: bond number → 'I' | 'C'. */
  storageType: ReadonlyMap<number, 'I' | 'C'>;
}

export function lawContext(elements: readonly BondElement[], bonds: readonly Bond[]): LawContext {
  const types = new Map(elements.map((e) => [e.id, e.type]));
  const storageType = new Map<number, 'I' | 'C'>();
  for (const b of bonds) {
    for (const end of [b.from, b.to]) {
      const t = types.get(end);
      if (t === 'I' || t === 'C') storageType.set(b.number, t);
    }
  }
  return { bonds, storageType };
}

/** Names of the graph's variables: t, e<k>, f<k>, p<k>/q<k>. */
function graphNames(ctx: LawContext): string[] {
  const names = ['t'];
  for (const b of ctx.bonds) {
    names.push(`e${b.number}`, `f${b.number}`);
    const s = ctx.storageType.get(b.number);
    if (s) names.push(`${s === 'I' ? 'p' : 'q'}${b.number}`);
  }
  return names;
}

/** The own-bond shorthands of an element: e, f for one-ports, and p or q for a storage. */
export function ownNames(el: BondElement): string[] {
  if (!ONE_PORTS.includes(el.type)) return [];
  if (el.type === 'I') return ['e', 'f', 'p'];
  if (el.type === 'C') return ['e', 'f', 'q'];
  return ['e', 'f'];
}

export function lawNames(el: BondElement, ctx: LawContext): string[] {
  const taken = new Set([...graphNames(ctx), ...ownNames(el)]);
  const params: string[] = [];
  for (const name of Object.keys(el.parameters)) {
    if (!IDENT.test(name) || taken.has(name)) continue;
    try {
      parseExpression(name, [name]);
      params.push(name);
    } catch {
      // a keyword or function name: not readable in a law
    }
  }
  return [...taken, ...params];
}

/** The parsed law, or a RuleError naming where it fails. */
export function parseLaw(el: BondElement, ctx: LawContext): Expression {
  if (el.law === undefined) throw new RuleError('syntax', 'no law', 0, 0);
  return parseExpression(el.law, lawNames(el, ctx));
}
