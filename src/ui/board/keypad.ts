/**
 * The CCS board's 4×3 keypad, clickable, and on the keyboard while the board panel
 * has the focus or the pointer: digits, * and # (the top row or the numpad; the numpad
 * has no #, so its Enter stands in). Keys typed into a field (input, select, text
 * area, editable text) are never taken, wherever the pointer is.
 */
import type { BoardKey } from '../../serial/messages.ts';
import { h } from './dom.ts';

export const KEYPAD_ROWS: readonly (readonly BoardKey[])[] = [
  ['1', '2', '3'],
  ['4', '5', '6'],
  ['7', '8', '9'],
  ['*', '0', '#'],
];

const PRESS_FEEDBACK_MS = 160;

/** The board key a keyboard event stands for, or undefined. */
export function keyFromEvent(e: KeyboardEvent): BoardKey | undefined {
  if (e.ctrlKey || e.metaKey || e.altKey) return undefined;
  if (/^Numpad[0-9]$/.test(e.code)) return e.code.slice(6) as BoardKey;
  if (e.code === 'NumpadMultiply') return '*';
  if (e.code === 'NumpadEnter') return '#';
  if (e.key.length === 1 && /[0-9*#]/.test(e.key)) return e.key as BoardKey;
  return undefined;
}

function typesText(target: EventTarget | null): boolean {
  if (!(target instanceof HTMLElement)) return false;
  return target.isContentEditable || target instanceof HTMLInputElement || target instanceof HTMLSelectElement || target instanceof HTMLTextAreaElement;
}

export class Keypad {
  readonly el: HTMLElement;
  private readonly buttons = new Map<BoardKey, HTMLButtonElement>();
  private pointerInside = false;
  private enabled = false;
  private readonly timers = new Map<BoardKey, number>();

  /** scope: the element whose focus or hover turns the keyboard on (the board panel). */
  constructor(
    private readonly scope: HTMLElement,
    private readonly onPress: (key: BoardKey) => void,
  ) {
    this.el = h('div', { class: 'keypad', role: 'group', 'aria-label': 'Board keypad', 'data-testid': 'keypad' });
    for (const row of KEYPAD_ROWS) {
      for (const key of row) {
        const b = h('button', { type: 'button', class: 'keypad-key', 'data-key': key, 'data-testid': `key-${key === '*' ? 'star' : key === '#' ? 'hash' : key}`, 'aria-label': `key ${key}`, text: key });
        b.addEventListener('click', () => this.press(key));
        this.buttons.set(key, b);
        this.el.append(b);
      }
    }
    scope.addEventListener('pointerenter', () => (this.pointerInside = true));
    scope.addEventListener('pointerleave', () => (this.pointerInside = false));
    document.addEventListener('keydown', this.onKeyDown);
    this.setEnabled(false);
  }

  /** Stops listening to the document's keys (the panel's dispose). */
  dispose(): void {
    document.removeEventListener('keydown', this.onKeyDown);
    for (const t of this.timers.values()) clearTimeout(t);
  }

  /** Keys only go somewhere while a board is connected. */
  setEnabled(enabled: boolean): void {
    this.enabled = enabled;
    for (const b of this.buttons.values()) b.disabled = !enabled;
  }

  /** Lights a key for a moment: a press here, or one the board reports from its own keypad. */
  flash(key: BoardKey): void {
    const b = this.buttons.get(key);
    if (!b) return;
    b.classList.add('pressed');
    clearTimeout(this.timers.get(key));
    this.timers.set(key, window.setTimeout(() => b.classList.remove('pressed'), PRESS_FEEDBACK_MS));
  }

  private press(key: BoardKey): void {
    if (!this.enabled) return;
    this.flash(key);
    this.onPress(key);
  }

  private readonly onKeyDown = (e: KeyboardEvent): void => {
    if (e.defaultPrevented || e.repeat || typesText(e.target)) return;
    const active = document.activeElement;
    if (!this.pointerInside && !(active && this.scope.contains(active))) return;
    const key = keyFromEvent(e);
    if (!key || !this.enabled) return;
    e.preventDefault();
    this.press(key);
  };
}
