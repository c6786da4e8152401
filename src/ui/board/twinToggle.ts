/**
 * The digital twin switch: while on, the ride runs with the connected board's measured
 * mode and gear as inputs, and its measured battery voltage and current are overlaid on
 * the simulated ones in the live charts.
 */
import { checkboxWithNote } from './dom.ts';

export class TwinToggle {
  readonly el: HTMLElement;
  readonly checkbox: HTMLInputElement;
  private readonly note: HTMLElement;

  constructor(onChange: (on: boolean) => void) {
    ({ el: this.el, checkbox: this.checkbox, note: this.note } = checkboxWithNote('board-twin', "Digital twin: ride with the board's measured mode and gear", {
      box: 'digital-twin',
      note: 'twin-note',
    }));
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
