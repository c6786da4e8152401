/**
 * The serial log as it happens: the last LOG_ROWS lines, each a row of plain text
 * (time, direction, the line as on the wire, what it says). Rows are built with
 * textContent; a line's text is whatever the board sent and is never markup.
 */
import { h } from './dom.ts';

export const LOG_ROWS = 200;

export type LogDirection = 'rx' | 'tx' | 'drop' | 'note';
const ARROWS: Record<LogDirection, string> = { rx: '←', tx: '→', drop: '✗', note: '·' };

export class LogView {
  readonly el: HTMLElement;
  private readonly list: HTMLElement;
  private autoScroll = true;
  private pending: { dir: LogDirection; line: string; meaning: string; at: Date }[] = [];
  private frame = 0;

  constructor() {
    this.list = h('div', { class: 'board-log-rows', role: 'log', 'aria-live': 'off', 'aria-label': 'Serial log, newest last', 'data-testid': 'board-log' });
    this.list.addEventListener('scroll', () => {
      // Follow the newest line unless the reader has scrolled up to look at an older one.
      this.autoScroll = this.list.scrollTop + this.list.clientHeight >= this.list.scrollHeight - 4;
    });
    this.el = this.list;
  }

  /** Queues a row; rows are drawn once per frame, so a burst (a replay at full speed) costs one layout. */
  add(dir: LogDirection, line: string, meaning = '', at = new Date()): void {
    this.pending.push({ dir, line, meaning, at });
    if (this.pending.length > LOG_ROWS) this.pending.splice(0, this.pending.length - LOG_ROWS);
    if (!this.frame) this.frame = requestAnimationFrame(() => this.flush());
  }

  private flush(): void {
    this.frame = 0;
    const rows = this.pending.map(({ dir, line, meaning, at }) => {
      const time = at.toLocaleTimeString('en-GB', { hour12: false }) + '.' + String(at.getMilliseconds()).padStart(3, '0');
      return h('div', { class: `log-row log-${dir}`, 'data-dir': dir },
        h('span', { class: 'log-time', text: time }),
        h('span', { class: 'log-dir', text: ARROWS[dir] }),
        h('span', { class: 'log-line', text: line }),
        h('span', { class: 'log-meaning', text: meaning }));
    });
    this.pending = [];
    this.list.append(...rows);
    const excess = this.list.childElementCount - LOG_ROWS;
    for (let k = 0; k < excess; k++) this.list.firstElementChild!.remove();
    if (this.autoScroll) this.list.scrollTop = this.list.scrollHeight;
  }

  clear(): void {
    this.pending = [];
    this.list.replaceChildren();
  }
}
