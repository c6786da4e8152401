/**
 * The board panel's elements: the shared helper (src/ui/dom.ts, text only through textContent,
 * since everything the panel shows may come from a serial line) and the panel's on/off switch.
 */
import { h } from '../dom.ts';

export { h };

/** A labelled checkbox with a hint line under it (the panel's on/off switches). */
export function checkboxWithNote(cls: string, label: string, testIds: { box: string; note: string }) {
  const checkbox = h('input', { type: 'checkbox', 'data-testid': testIds.box });
  const note = h('p', { class: 'hint', 'data-testid': testIds.note, 'aria-live': 'polite' });
  const el = h('div', { class: cls }, h('label', { class: 'inline' }, checkbox, label), note);
  return { el, checkbox, note };
}
