/**
 * The board panel's one way of making elements. Text goes in through textContent
 * only: everything the panel shows may come from a serial line, and serial text is
 * never markup (docs/serial-protocol.md).
 */
type Attrs = Record<string, string | number | boolean | undefined>;

export function h<K extends keyof HTMLElementTagNameMap>(
  tag: K,
  attrs: Attrs = {},
  ...children: (Node | string)[]
): HTMLElementTagNameMap[K] {
  const el = document.createElement(tag);
  for (const [name, value] of Object.entries(attrs)) {
    if (value === undefined || value === false) continue;
    if (name === 'text') el.textContent = String(value);
    else if (name === 'class') el.className = String(value);
    else el.setAttribute(name, value === true ? '' : String(value));
  }
  for (const c of children) el.append(c);
  return el;
}

/** A labelled checkbox with a hint line under it (the panel's on/off switches). */
export function checkboxWithNote(cls: string, label: string, testIds: { box: string; note: string }) {
  const checkbox = h('input', { type: 'checkbox', 'data-testid': testIds.box });
  const note = h('p', { class: 'hint', 'data-testid': testIds.note, 'aria-live': 'polite' });
  const el = h('div', { class: cls }, h('label', { class: 'inline' }, checkbox, label), note);
  return { el, checkbox, note };
}
