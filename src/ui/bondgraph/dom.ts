/**
 * DOM building for the bond-graph panel: the shared helper (src/ui/dom.ts; graph files are user
 * data, so every string goes in as a text node or an attribute value) and number formatting.
 */
export { h, m, s, MATHML_NS, SVG_NS } from '../dom.ts';

/** Round for display without trailing zeros: 6 significant figures by default. */
export function fmt(x: number, digits = 6): string {
  if (!Number.isFinite(x)) return String(x);
  if (x === 0) return '0';
  const t = x.toPrecision(digits);
  if (t.includes('e')) {
    const [mant, exp] = t.split('e');
    return `${stripZeros(mant)}e${exp}`;
  }
  return stripZeros(t);
}

const stripZeros = (t: string) => (t.includes('.') ? t.replace(/0+$/, '').replace(/\.$/, '') : t);

/** A signed value with the typographic minus sign. */
export const minus = (t: string) => t.replace(/^-/, '−');
