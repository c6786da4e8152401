/**
 * The digital twin switch: while on, the ride runs with the connected board's measured
 * mode and gear as inputs, and its measured battery voltage and current are overlaid on
 * the simulated ones in the live charts.
 */
import { h } from './dom.ts';

export class TwinToggle {
  readonly el: HTMLElement;
  readonly checkbox: HTMLInputElement;
  private readonly note: HTMLElement;

  constructor(onChange: (on: boolean) => void) {
    this.checkbox = h('input', { type: 'checkbox', 'data-testid': 'digital-twin' });
    this.note = h('p', { class: 'hint', 'data-testid': 'twin-note', 'aria-live': 'polite' });
    this.el = h('div', { class: 'board-twin' },
      h('label', { class: 'inline' }, this.checkbox, "Digital twin: ride with the board's measured mode and gear"),
      this.note);
    this.checkbox.addEventListener('change', () => onChange(this.checkbox.checked));
    this.say('');
  }

  say(text: string): void {
    this.note.textContent = text || 'Measured battery voltage and current appear as markers on the live charts while a ride plays.';
  }

  set(on: boolean): void {
    this.checkbox.checked = on;
  }
}
