/**
 * The constitutive laws and junction equations of a graph as expression trees, in three forms:
 * the general law of an element type (f = p/I), the law of one element on its bonds with its
 * parameter symbol or value (f₃ = p₃/Jr, f₃ = p₃/0.1194), and the causal form the derivation solves
 * (each equation written for the variable the causal strokes make that element compute). Signs
 * follow docs/bondgraph.md: s = +1 when a bond's half-arrow points into the element, −1 out of it.
 */
import type { Causality } from './causality.ts';
import { eq, frac, id, num, prod, signed, sum, sumOver, sym, type Equation, type Expr } from './equationTerms.ts';
import type { MathSymbol } from './symbols.ts';
import type { Bond, BondElement, BondGraph } from './types.ts';

const e = (k: number, dot = false) => id('e', k, dot);
const f = (k: number, dot = false) => id('f', k, dot);

/** The law of a type with generic subscripts (1 = the bond in, 2 = the bond out for two-ports). */
export function generalLaw(type: BondElement['type']): Equation[] {
  const p = (base: string) => id(base);
  switch (type) {
    case 'I':
      return [eq(id('p', undefined, true), p('e')), eq(p('f'), frac(p('p'), p('I')))];
    case 'C':
      return [eq(id('q', undefined, true), p('f')), eq(p('e'), frac(p('q'), p('C')))];
    case 'R':
      return [eq(p('e'), prod(p('R'), p('f')))];
    case 'Se':
    case 'MSe':
      return [eq(p('e'), p('u'))];
    case 'Sf':
      return [eq(p('f'), p('u'))];
    case 'TF':
    case 'MTF':
      return [eq(id('e', 1), prod(p('n'), id('e', 2))), eq(id('f', 2), prod(p('n'), id('f', 1)))];
    case 'GY':
      return [eq(id('e', 1), prod(p('r'), id('f', 2))), eq(id('e', 2), prod(p('r'), id('f', 1)))];
    case '0':
      return [eq(id('e', 1), id('e', 2), id('e', 'n')), eq(sumOver('k', prod(id('s', 'k'), id('f', 'k'))), num(0))];
    case '1':
      return [eq(id('f', 1), id('f', 2), id('f', 'n')), eq(sumOver('k', prod(id('s', 'k'), id('e', 'k'))), num(0))];
  }
}

interface Context {
  bondsOf: (elementId: string) => Bond[];
  into: (el: BondElement, b: Bond) => 1 | -1;
  /** The parameter as a symbol or as its value. */
  param: (el: BondElement) => Expr;
}

function context(graph: BondGraph, symbols: Map<string, MathSymbol>, numeric: boolean): Context {
  // Indexed once: a filter over all bonds per element would make a graph's laws O(elements·bonds).
  const sorted = [...graph.bonds].sort((a, b) => a.number - b.number);
  const byElement = new Map<string, Bond[]>();
  for (const b of sorted) {
    for (const end of b.from === b.to ? [b.from] : [b.from, b.to]) {
      const list = byElement.get(end);
      if (list) list.push(b);
      else byElement.set(end, [b]);
    }
  }
  const value = (el: BondElement): number => {
    const p = el.parameters;
    return p.inertance ?? p.capacitance ?? p.resistance ?? p.modulus ?? NaN;
  };
  return {
    bondsOf: (elementId) => byElement.get(elementId) ?? [],
    into: (el, b) => (b.to === el.id ? 1 : -1),
    param: (el) => (numeric ? num(value(el)) : sym(symbols.get(el.id) ?? { base: el.id })),
  };
}

/** A junction's Σ s·x = 0 as a sum. */
function junctionSum(c: Context, el: BondElement, list: Bond[], v: (k: number) => Expr): Expr {
  return sum(list.map((b) => ({ sign: c.into(el, b), expr: v(b.number) })));
}

/** The element's own law on its bonds, not yet in causal form (the inspector's "this element"). */
export function elementLaw(graph: BondGraph, el: BondElement, symbols: Map<string, MathSymbol>, numeric: boolean): Equation[] {
  const c = context(graph, symbols, numeric);
  const list = c.bondsOf(el.id);
  if (list.length === 0) return [];
  const k = list[0].number;
  const s = c.into(el, list[0]);
  const inB = list.find((b) => b.to === el.id);
  const outB = list.find((b) => b.from === el.id);
  switch (el.type) {
    case 'I':
      return [eq(id('p', k, true), e(k)), eq(signed(s, f(k)), frac(id('p', k), c.param(el)))];
    case 'C':
      return [eq(id('q', k, true), signed(s, f(k))), eq(e(k), frac(id('q', k), c.param(el)))];
    case 'R':
      return [eq(e(k), signed(s, prod(c.param(el), f(k))))];
    case 'Se':
    case 'MSe':
      return [eq(e(k), id('u', k))];
    case 'Sf':
      return [eq(signed(-s, f(k)), id('u', k))];
    case 'TF':
    case 'MTF':
      if (!inB || !outB) return [];
      return [eq(e(inB.number), prod(c.param(el), e(outB.number))), eq(f(outB.number), prod(c.param(el), f(inB.number)))];
    case 'GY':
      if (!inB || !outB) return [];
      return [eq(e(inB.number), prod(c.param(el), f(outB.number))), eq(e(outB.number), prod(c.param(el), f(inB.number)))];
    case '0':
    case '1': {
      const common = el.type === '1' ? f : e;
      const summed = el.type === '1' ? e : f;
      const [first, second, ...rest] = list.map((b) => common(b.number));
      const laws: Equation[] = [];
      if (second) laws.push(eq(first, second, ...rest));
      laws.push(eq(junctionSum(c, el, list, summed), num(0)));
      return laws;
    }
  }
}

/**
 * Every element's equations in causal form, as the derivation uses them: each written for the
 * variable its causal strokes make it compute (an I in integral causality gives its flow, one in
 * derivative causality its effort; a 1-junction's flow-setting bond gets the effort sum).
 */
export function causalEquations(
  graph: BondGraph,
  causality: Causality,
  symbols: Map<string, MathSymbol>,
): { element: string; equations: Equation[] }[] {
  const c = context(graph, symbols, false);
  const strokeAt = new Map(causality.bonds.map((b) => [b.number, b.strokeAt]));
  const derivative = new Set(causality.derivativeCausality);
  return graph.elements.map((el) => ({ element: el.id, equations: causalFor(el) }));

  function causalFor(el: BondElement): Equation[] {
    const list = c.bondsOf(el.id);
    if (list.length === 0) return [];
    const b = list[0];
    const k = b.number;
    const s = c.into(el, b);
    const atMe = (x: Bond) => strokeAt.get(x.number) === el.id;
    switch (el.type) {
      case 'Se':
      case 'MSe':
        return [eq(e(k), id('u', k))];
      case 'Sf':
        return [eq(f(k), signed(-s, id('u', k)))];
      case 'I':
        return derivative.has(el.id)
          ? [eq(e(k), signed(s, prod(c.param(el), f(k, true))))]
          : [eq(id('p', k, true), e(k)), eq(f(k), signed(s, frac(id('p', k), c.param(el))))];
      case 'C':
        return derivative.has(el.id)
          ? [eq(f(k), signed(s, prod(c.param(el), e(k, true))))]
          : [eq(id('q', k, true), signed(s, f(k))), eq(e(k), frac(id('q', k), c.param(el)))];
      case 'R':
        return atMe(b) ? [eq(f(k), signed(s, frac(e(k), c.param(el))))] : [eq(e(k), signed(s, prod(c.param(el), f(k))))];
      case 'TF':
      case 'MTF':
      case 'GY': {
        const a = list.find((x) => x.to === el.id);
        const o = list.find((x) => x.from === el.id);
        if (!a || !o) return [];
        const n = c.param(el);
        if (el.type === 'GY') {
          return atMe(a)
            ? [eq(f(o.number), frac(e(a.number), n)), eq(f(a.number), frac(e(o.number), n))]
            : [eq(e(o.number), prod(n, f(a.number))), eq(e(a.number), prod(n, f(o.number)))];
        }
        return atMe(a)
          ? [eq(e(o.number), frac(e(a.number), n)), eq(f(a.number), frac(f(o.number), n))]
          : [eq(f(o.number), prod(n, f(a.number))), eq(e(a.number), prod(n, e(o.number)))];
      }
      case '0':
      case '1': {
        // A 1-junction's flow comes from the one bond whose stroke is away from it; a 0-junction's
        // effort from the one bond whose stroke is at it.
        const setters = list.filter((x) => (el.type === '1' ? !atMe(x) : atMe(x)));
        if (setters.length !== 1) return elementLaw(graph, el, symbols, false);
        const setter = setters[0];
        const others = list.filter((x) => x !== setter);
        const common = el.type === '1' ? f : e;
        const summed = el.type === '1' ? e : f;
        const sk = c.into(el, setter);
        const [first, ...rest] = [...others.map((x) => common(x.number)), common(setter.number)];
        return [
          eq(first, rest[0], ...rest.slice(1)),
          eq(summed(setter.number), sum(others.map((x) => ({ sign: (-sk * c.into(el, x)) as 1 | -1, expr: summed(x.number) })))),
        ];
      }
    }
  }
}
