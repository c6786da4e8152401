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
