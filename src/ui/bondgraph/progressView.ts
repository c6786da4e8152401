/**
 * The panel's progress line for work in the bond-graph worker: hidden for the first 200 ms (most
 * analyses are done by then and a flash of a bar is noise), then the stage, a bar and a Cancel
 * button. Cancel stops the worker; the caller keeps the graph that was shown.
 */
import { h } from './dom.ts';

export const SHOW_AFTER_MS = 200;

export class ProgressView {
  readonly el: HTMLElement;
  private readonly bar = h('progress', { max: '1', 'data-testid': 'bg-progress-bar' });
  private readonly text = h('span', { 'data-testid': 'bg-progress-text' });
  private timer: ReturnType<typeof setTimeout> | undefined;

  constructor(onCancel: () => void) {
    const cancel = h('button', { type: 'button', class: 'secondary', 'data-testid': 'bg-cancel' }, 'Cancel');
    cancel.addEventListener('click', onCancel);
    this.el = h('div', { class: 'bg-progress', 'data-testid': 'bg-progress', role: 'status', hidden: '' }, this.text, ' ', this.bar, ' ', cancel);
  }

  start(what: string): void {
    this.stop();
    this.text.textContent = `${what}: starting…`;
    this.bar.removeAttribute('value');
    this.el.dataset.running = 'true';
    this.timer = setTimeout(() => this.el.removeAttribute('hidden'), SHOW_AFTER_MS);
  }

  update(what: string, stage: string, done: number, total: number): void {
    this.text.textContent = `${what}: ${stage}${total > 1 ? ` (${Math.round((100 * done) / total)} %)` : ''}…`;
    if (total > 1) this.bar.value = done / total;
  }

  stop(): void {
    clearTimeout(this.timer);
    this.timer = undefined;
    this.el.setAttribute('hidden', '');
    delete this.el.dataset.running;
  }
}
