/**
 * MathML Core for the panel's equations, built with createElementNS (Chromium renders MathML
 * natively, so no typesetting library): expression trees from src/sim/bondgraph/equationTerms.ts,
 * numbers to 6 significant figures (×10ⁿ for small and large ones), and matrices as tables.
 * Symbols that come from graph files go in as text nodes.
 */
import type { Equation, Expr } from '../../sim/bondgraph/equationTerms.ts';
import { fmt, m } from './dom.ts';

/** A magnitude as MathML: 0.0100243, or 2.78676×10⁻⁷. */
export function numberMath(value: number): MathMLElement {
  const t = fmt(Math.abs(value));
  const [mant, exp] = t.split('e');
  const body = exp === undefined ? m('mn', {}, mant) : m('mrow', {}, m('mn', {}, mant), m('mo', {}, '×'), m('msup', {}, m('mn', {}, '10'), m('mn', {}, exp.replace(/^\+/, '').replace('-', '−'))));
  return value < 0 ? m('mrow', {}, m('mo', { form: 'prefix' }, '−'), body) : body;
}

function idMath(x: Extract<Expr, { kind: 'id' }>): MathMLElement {
  let base: MathMLElement = m('mi', {}, x.base);
  if (x.dot) base = m('mover', { accent: 'true' }, base, m('mo', {}, '˙'));
  if (x.sub === undefined) return base;
  const sub = /^\d+$/.test(x.sub) ? m('mn', {}, x.sub) : x.sub.length === 1 ? m('mi', {}, x.sub) : m('mtext', {}, x.sub);
  return m('msub', {}, base, sub);
}

const needsParens = (x: Expr) => x.kind === 'sum' && (x.terms.length > 1 || x.terms[0]?.sign < 0);

export function exprMath(x: Expr): MathMLElement {
  switch (x.kind) {
    case 'id':
      return idMath(x);
    case 'num':
      return numberMath(x.value);
    case 'sum': {
      const row = m('mrow');
      x.terms.forEach((t, i) => {
        if (i > 0 || t.sign < 0) row.append(m('mo', i === 0 ? { form: 'prefix' } : {}, t.sign < 0 ? '−' : '+'));
        row.append(exprMath(t.expr));
      });
      return row;
    }
    case 'prod': {
      const row = m('mrow');
      x.factors.forEach((f, i) => {
        if (i > 0) row.append(m('mo', {}, '·'));
        row.append(needsParens(f) ? m('mrow', {}, m('mo', {}, '('), exprMath(f), m('mo', {}, ')')) : exprMath(f));
      });
      return row;
    }
    case 'frac':
      return m('mfrac', {}, exprMath(x.num), exprMath(x.den));
    case 'sumOver':
      return m('mrow', {}, m('munder', {}, m('mo', {}, 'Σ'), m('mi', {}, x.index)), exprMath(x.body));
  }
}

export function equationRow(e: Equation): MathMLElement {
  const row = m('mrow', {}, exprMath(e.lhs), m('mo', {}, '='), exprMath(e.rhs));
  for (const x of e.more ?? []) row.append(m('mo', {}, '='), exprMath(x));
  return row;
}

/** A <math> element; `display` "block" for a displayed equation. */
export function math(content: MathMLElement, display: 'block' | 'inline' = 'inline', label?: string): MathMLElement {
  return m('math', { display, 'aria-label': label }, content);
}

/** [a b; c d] with each cell marked data-matrix/data-row/data-col so its number can be read back. */
export function matrixMath(rows: number[][], name: string): MathMLElement {
  const table = m('mtable');
  rows.forEach((r, i) => {
    const tr = m('mtr');
    r.forEach((v, j) => tr.append(m('mtd', {}, m('mrow', { 'data-matrix': name, 'data-row': i, 'data-col': j }, numberMath(v)))));
    table.append(tr);
  });
  return bracket(table);
}

/** Stretchy brackets (the panel's CSS picks a font with a MATH table, which stretching needs). */
const bracket = (inner: MathMLElement) => m('mrow', {}, m('mo', { stretchy: 'true', form: 'prefix' }, '['), inner, m('mo', { stretchy: 'true', form: 'postfix' }, ']'));

/** A column of symbols, e.g. [p₃; q₁₆] or their derivatives. */
export function columnMath(items: Expr[]): MathMLElement {
  const table = m('mtable');
  for (const x of items) table.append(m('mtr', {}, m('mtd', {}, exprMath(x))));
  return bracket(table);
}

/** The parts of a mathjs tree the symbolic derivation produces (numbers, names, + − · / ^, parentheses). */
interface TreeNode {
  type: string;
  op?: string;
  fn?: string;
  args?: TreeNode[];
  value?: unknown;
  name?: string;
  content?: TreeNode;
}

const isSumNode = (n: TreeNode) => n.type === 'OperatorNode' && (n.fn === 'add' || n.fn === 'subtract');

/**
 * A symbolic coefficient (a mathjs tree, src/sim/bondgraph/symbolic) as MathML: a / b as a
 * fraction, x ^ 2 as a superscript, products with a centred dot. `symbolOf` maps the tree's
 * internal names (k0, k1 …) to the graph's parameter symbols (RA, Jr, R₁₅).
 */
export function treeMath(node: TreeNode, symbolOf: (name: string) => { base: string; sub?: string } | undefined): MathMLElement {
  const wrap = (n: TreeNode, when: boolean) => (when ? m('mrow', {}, m('mo', {}, '('), treeMath(n, symbolOf), m('mo', {}, ')')) : treeMath(n, symbolOf));
  switch (node.type) {
    case 'ParenthesisNode':
      return treeMath(node.content!, symbolOf);
    case 'ConstantNode':
      return numberMath(Number(node.value));
    case 'SymbolNode': {
      const s = symbolOf(node.name!);
      return s ? exprMath({ kind: 'id', base: s.base, ...(s.sub ? { sub: s.sub } : {}) }) : m('mi', {}, node.name!);
    }
    case 'OperatorNode': {
      const [a, b] = node.args ?? [];
      switch (node.fn) {
        case 'unaryMinus':
          return m('mrow', {}, m('mo', { form: 'prefix' }, '−'), wrap(a, isSumNode(a)));
        case 'unaryPlus':
          return treeMath(a, symbolOf);
        case 'add':
        case 'subtract':
          return m('mrow', {}, treeMath(a, symbolOf), m('mo', {}, node.fn === 'add' ? '+' : '−'), wrap(b, node.fn === 'subtract' && isSumNode(b)));
        case 'multiply':
          return m('mrow', {}, wrap(a, isSumNode(a)), m('mo', {}, '·'), wrap(b, isSumNode(b)));
        case 'divide':
          return m('mfrac', {}, treeMath(a, symbolOf), treeMath(b, symbolOf));
        case 'pow':
          return m('msup', {}, wrap(a, a.type === 'OperatorNode'), treeMath(b, symbolOf));
      }
    }
  }
  return m('mtext', {}, String((node as { toString(): string }).toString()));
}

/** Σ cₖ·sᵏ, highest power first, each coefficient typeset by `coef` (numbers or trees). */
export function polynomialMath<T>(coefficients: T[], coef: (c: T) => MathMLElement | undefined, isOne: (c: T) => boolean = () => false, variable = 's'): MathMLElement {
  const row = m('mrow');
  const n = coefficients.length - 1;
  let first = true;
  coefficients.forEach((c, k) => {
    const body = coef(c);
    if (!body) return;
    const power = n - k;
    if (!first) row.append(m('mo', {}, '+'));
    first = false;
    const sPower = power === 1 ? m('mi', {}, variable) : m('msup', {}, m('mi', {}, variable), m('mn', {}, String(power)));
    if (power >= 1 && isOne(c)) {
      row.append(sPower);
      return;
    }
    const term = m('mrow', {}, power === 0 ? body : m('mrow', {}, m('mo', {}, '('), body, m('mo', {}, ')')));
    if (power >= 1) term.append(m('mo', {}, '·'), sPower);
    row.append(term);
  });
  if (first) row.append(m('mn', {}, '0'));
  return row;
}
