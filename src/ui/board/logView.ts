/**
 * The serial log as it happens: the last LOG_ROWS lines, each a row of plain text
 * (time, direction, the line as on the wire, what it says). Rows are built with
 * textContent; a line's text is whatever the board sent and is never markup.
 */
import { h } from './dom.ts';

export const LOG_ROWS = 200;
/**
 * The view redraws at most this often: a virtual board at 1000× sends 10,000 lines a
 * second, and rebuilding 200 rows per frame cost the page most of its frame budget.
 * Nobody reads a log faster than this; the persisted log keeps every line.
 */
const LOG_HZ = 5;

export type LogDirection = 'rx' | 'tx' | 'drop' | 'note';
const ARROWS: Record<LogDirection, string> = { rx: '←', tx: '→', drop: '✗', note: '·' };

export class LogView {
  readonly el: HTMLElement;
  private readonly list: HTMLElement;
  private autoScroll = true;
  private pending: { dir: LogDirection; line: string; meaning: string; at: Date }[] = [];
  private timer = 0;

  constructor() {
    this.list = h('div', { class: 'board-log-rows', role: 'log', 'aria-live': 'off', 'aria-label': 'Serial log, newest last', 'data-testid': 'board-log' });
    this.list.addEventListener('scroll', () => {
      // Follow the newest line unless the reader has scrolled up to look at an older one.
      this.autoScroll = this.list.scrollTop + this.list.clientHeight >= this.list.scrollHeight - 4;
    });
    this.el = this.list;
  }

  /** Queues a row; rows are drawn at most LOG_HZ times a second, so a burst costs one layout. */
  add(dir: LogDirection, line: string, meaning = '', at = new Date()): void {
    this.pending.push({ dir, line, meaning, at });
    // Trimmed in bulk, not per line: a splice per add is O(LOG_ROWS) at every line.
    if (this.pending.length > 4 * LOG_ROWS) this.pending = this.pending.slice(-LOG_ROWS);
    if (!this.timer) this.timer = window.setTimeout(() => this.flush(), 1000 / LOG_HZ);
  }

  private flush(): void {
    this.timer = 0;
    const two = (n: number) => (n < 10 ? '0' : '') + n;
    const rows = this.pending.slice(-LOG_ROWS).map(({ dir, line, meaning, at }) => {
      // By hand: toLocaleTimeString was the costliest call of a busy log.
      const time = `${two(at.getHours())}:${two(at.getMinutes())}:${two(at.getSeconds())}.${String(at.getMilliseconds()).padStart(3, '0')}`;
      // One element per row with its parts as text nodes: a busy log rebuilds 200 rows at a time.
      const row = h('div', { class: `log-row log-${dir}`, 'data-dir': dir });
      const timeEl = h('span', { class: 'log-time', text: time });
      row.append(timeEl, ` ${ARROWS[dir]} `, line);
      if (meaning) row.append(h('span', { class: 'log-meaning', text: meaning }));
      return row;
    });
    this.pending = [];
    if (rows.length >= LOG_ROWS) this.list.replaceChildren(...rows);
    else {
      this.list.append(...rows);
      const excess = this.list.childElementCount - LOG_ROWS;
      for (let k = 0; k < excess; k++) this.list.firstElementChild!.remove();
    }
    if (this.autoScroll) this.list.scrollTop = this.list.scrollHeight;
  }

  /** Rows shown or waiting to be drawn. */
  get rows(): number {
    return this.list.childElementCount + this.pending.length;
  }

  clear(): void {
    this.pending = [];
    window.clearTimeout(this.timer);
    this.timer = 0;
    this.list.replaceChildren();
  }
}
