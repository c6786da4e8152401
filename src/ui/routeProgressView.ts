/**
 * The progress line of route work: shown only once a job has run for SHOW_AFTER_MS
 * (200 ms, the threshold), with what it is doing, how long it has taken and a
 * Cancel button; gone when the job ends.
 */
import type { RouteWorkProgress } from './routeImportClient.ts';

export const SHOW_AFTER_MS = 200;

export class RouteProgressView {
  private readonly el: HTMLElement;
  private readonly text: HTMLElement;
  private progress: RouteWorkProgress | undefined;
  private showTimer: ReturnType<typeof setTimeout> | undefined;
  private tick: ReturnType<typeof setInterval> | undefined;

  constructor(after: HTMLElement, onCancel: () => void) {
    this.el = document.createElement('div');
    this.el.className = 'route-progress';
    this.el.dataset.testid = 'route-progress';
    this.el.setAttribute('role', 'status');
    this.el.hidden = true;
    this.text = document.createElement('span');
    const cancel = document.createElement('button');
    cancel.type = 'button';
    cancel.textContent = 'Cancel';
    cancel.dataset.testid = 'route-cancel';
    cancel.addEventListener('click', onCancel);
    this.el.append(this.text, ' ', cancel);
    after.insertAdjacentElement('afterend', this.el);
  }

  update(progress: RouteWorkProgress | undefined): void {
    const starting = progress && progress.started_ms !== this.progress?.started_ms;
    this.progress = progress;
    if (!progress) {
      clearTimeout(this.showTimer);
      clearInterval(this.tick);
      this.showTimer = this.tick = undefined;
      this.el.hidden = true;
      return;
    }
    if (starting) {
      clearTimeout(this.showTimer);
      clearInterval(this.tick);
      this.tick = undefined;
      this.el.hidden = true;
      this.showTimer = setTimeout(() => {
        this.el.hidden = false;
        this.render();
        this.tick = setInterval(() => this.render(), 250);
      }, SHOW_AFTER_MS);
    }
    if (!this.el.hidden) this.render();
  }

  dispose(): void {
    this.update(undefined);
    this.el.remove();
  }

  private render(): void {
    const p = this.progress;
    if (!p) return;
    this.text.textContent = `${p.label}: ${p.stage}… ${((performance.now() - p.started_ms) / 1000).toFixed(1)} s`;
  }
}
