/**
 * The page's one way of making elements and saving files. Text goes in as text nodes, the
 * `text` attribute as textContent, and every other value as an attribute value, never through
 * innerHTML: serial lines, graph files and route names are user data, so a label like
 * "<img onerror=…>" shows as those characters (docs/serial-protocol.md).
 */
export const SVG_NS = 'http://www.w3.org/2000/svg';
export const MATHML_NS = 'http://www.w3.org/1998/Math/MathML';

/** `text` sets textContent; `false` and `undefined` leave the attribute off; `true` sets it empty. */
export type Attrs = Record<string, string | number | boolean | undefined>;
export type Child = Node | string | undefined | false;

function fill<E extends Element>(el: E, attrs: Attrs, children: Child[]): E {
  for (const [name, value] of Object.entries(attrs)) {
    if (value === undefined || value === false) continue;
    if (name === 'text') el.textContent = String(value);
    // setAttribute, not className: an SVG element's className is not a string.
    else el.setAttribute(name, value === true ? '' : String(value));
  }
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

/** Saves text as a file through a temporary link (the page has no other way to write files). */
export function downloadText(name: string, type: string, text: string): void {
  const a = h('a', { href: URL.createObjectURL(new Blob([text], { type })), download: name });
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
