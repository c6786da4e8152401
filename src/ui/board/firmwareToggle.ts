/**
 * "Drive the bike from the board's firmware": attaches the prototype board to the ride
 * (SimClient.setFirmware), so the plant's drive mode follows the board's relays and its
 * gear ratio the CVT actuator's measured position. The worker's status says whether it is
 * attached; the checkbox follows that, so it cannot drift from the truth.
 */
import { checkboxWithNote } from './dom.ts';

export class FirmwareToggle {
  readonly el: HTMLElement;
  readonly checkbox: HTMLInputElement;
  private readonly note: HTMLElement;

  constructor(onChange: (enabled: boolean) => void) {
    ({ el: this.el, checkbox: this.checkbox, note: this.note } = checkboxWithNote('board-fil', "Drive the bike from the board's firmware", {
      box: 'firmware-in-loop',
      note: 'firmware-note',
    }));
    this.checkbox.addEventListener('change', () => onChange(this.checkbox.checked));
    this.show(false);
  }

  /** What the worker reports. */
  show(attached: boolean): void {
    this.checkbox.checked = attached;
    this.note.textContent = attached
      ? "On: the Drive mode and Gear ratio controls now follow the board's relays and CVT: the relays set the drive mode (open while none is closed) and the actuator's measured position the gear ratio. Keys act at the board's next 50 ms pass, on the ride's clock."
      : 'Off: the Drive mode and Gear ratio controls decide. Turning it on powers up the virtual board in the ride.';
  }

  showError(text: string): void {
    this.note.textContent = text;
  }
}
