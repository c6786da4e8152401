/**
 * DOM building for the bond-graph panel. Graph files are user data (labels, names, notes), so
 * every string goes in as a text node or an attribute value, never through innerHTML: a label
 * like "<img onerror=…>" shows as those characters.
 */
export const SVG_NS = 'http://www.w3.org/2000/svg';
export const MATHML_NS = 'http://www.w3.org/1998/Math/MathML';

type Child = Node | string | undefined | false;
type Attrs = Record<string, string | number | undefined>;

function fill<E extends Element>(el: E, attrs: Attrs, children: Child[]): E {
  for (const [k, v] of Object.entries(attrs)) if (v !== undefined) el.setAttribute(k, String(v));
  for (const c of children) {
    if (c === undefined || c === false) continue;
    el.append(typeof c === 'string' ? document.createTextNode(c) : c);
  }
  return el;
}

export function h<K extends keyof HTMLElementTagNameMap>(tag: K, attrs: Attrs = {}, ...children: Child[]): HTMLElementTagNameMap[K] {
  return fill(document.createElement(tag), attrs, children);
}

export function s<K extends keyof SVGElementTagNameMap>(tag: K, attrs: Attrs = {}, ...children: Child[]): SVGElementTagNameMap[K] {
  return fill(document.createElementNS(SVG_NS, tag) as SVGElementTagNameMap[K], attrs, children);
}

export function m(tag: string, attrs: Attrs = {}, ...children: Child[]): MathMLElement {
  return fill(document.createElementNS(MATHML_NS, tag) as MathMLElement, attrs, children);
}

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
