/**
 * The board's relays, mode, screen and gear as the board reported them: lamps for
 * RB2–RB7 (lit while the pin is low, which is when the relay is closed), the mode
 * (WAIT while the dead time between the relay groups runs), and the gear with its
 * set point, the pot's reading and, for the virtual board, the CVT ratio it makes; and the
 * latest telemetry in SI units (scaled by the codec, docs/serial-protocol.md).
 */
import { h } from './dom.ts';
import { RELAY_BITS, relayOn, type BoardState } from './boardState.ts';
import { WHEEL_CIRCUMFERENCE_M } from '../../serial/codec.ts';
import { UNITS, type Units } from '../unitSystem.ts';

/** One Hall pulse a wheel turn, and none for 2 s reads as standing (docs/serial-protocol.md): the slowest speed the board can see. */
export const SLOWEST_SEEN_MPS = WHEEL_CIRCUMFERENCE_M / 2;

/**
 * The board's wheel speed in the page's units. The sensor resolves a turn, so "0" would claim a stop it
 * cannot see: below one turn in 2 s it reads "below" that speed.
 */
export function wheelSpeedText(v_mps: number, u: Units): string {
  const slowest = u.speed(SLOWEST_SEEN_MPS);
  if (v_mps < SLOWEST_SEEN_MPS) return `< ${slowest.toFixed(1)} ${u.speedLabel}`;
  return `${u.speed(v_mps).toFixed(1)} ${u.speedLabel}`;
}

export class BoardStatusView {
  readonly el: HTMLElement;
  private readonly lamps = new Map<number, HTMLElement>();
  private readonly mode: HTMLOutputElement;
  private readonly screen: HTMLOutputElement;
  private readonly gear: HTMLOutputElement;
  private readonly setpoint: HTMLOutputElement;
  private readonly position: HTMLOutputElement;
  private readonly ratio: HTMLOutputElement;
  private readonly battery_v: HTMLOutputElement;
  private readonly battery_a: HTMLOutputElement;
  private readonly wheel_mps: HTMLOutputElement;

  constructor(private readonly units: () => Units = () => UNITS.imperial) {
    const out = (testid: string) => h('output', { 'data-testid': testid, text: '—' });
    this.mode = out('board-mode');
    this.screen = out('board-screen');
    this.gear = out('board-gear');
    this.setpoint = out('board-setpoint');
    this.position = out('board-position');
    this.ratio = out('board-cvt-ratio');
    this.battery_v = out('board-battery-v');
    this.battery_a = out('board-battery-a');
    this.wheel_mps = out('board-wheel-speed');
    const relays = h('div', { class: 'relays', role: 'group', 'aria-label': 'Relays (on while the pin is low)' });
    for (const bit of RELAY_BITS) {
      const lamp = h('span', { class: 'lamp', 'data-testid': `relay-rb${bit}`, 'data-on': 'false', 'aria-label': `RB${bit} off` });
      this.lamps.set(bit, lamp);
      relays.append(h('span', { class: `relay ${bit <= 4 ? 'relay-power' : 'relay-regen'}` }, lamp, `RB${bit}`));
    }
    const item = (label: string, o: HTMLOutputElement) => h('div', {}, h('span', { text: label }), o);
    this.el = h('div', { class: 'board-status', 'data-testid': 'board-status' },
      h('div', { class: 'relay-groups' }, h('span', { class: 'hint', text: 'power RB2–RB4 · regeneration RB5–RB7' }), relays),
      h('div', { class: 'board-readouts' },
        item('Mode', this.mode), item('Screen', this.screen), item('Gear', this.gear),
        item('Set point (ADC)', this.setpoint), item('Pot position (ADC)', this.position), item('CVT ratio', this.ratio),
        item('Battery (V)', this.battery_v), item('Current (A)', this.battery_a), item('Wheel speed', this.wheel_mps)));
  }

  show(s: BoardState, cvt_ratio?: number): void {
    for (const [bit, lamp] of this.lamps) {
      const on = s.portb !== undefined && relayOn(s.portb, bit);
      lamp.dataset.on = String(on);
      lamp.setAttribute('aria-label', `RB${bit} ${on ? 'on' : 'off'}`);
    }
    this.mode.textContent = s.mode === undefined ? '—' : s.wait ? 'WAIT' : s.mode;
    this.mode.dataset.mode = s.mode === undefined ? '' : s.wait ? 'WAIT' : s.mode;
    this.screen.textContent = s.screen ?? '—';
    this.gear.textContent = s.gear === undefined ? '—' : String(s.gear);
    this.setpoint.textContent = s.setpoint_adc === undefined ? '—' : String(s.setpoint_adc);
    // Telemetry comes ten times a second; G only on a gear change, so the pot's live value is telemetry's.
    const pos = s.pot_adc ?? s.position_adc;
    this.position.textContent = pos === undefined ? '—' : String(pos);
    this.ratio.textContent = cvt_ratio === undefined ? '—' : cvt_ratio.toFixed(2);
    const t = s.telemetry;
    this.battery_v.textContent = t ? t.battery_v.toFixed(2) : '—';
    this.battery_a.textContent = t ? t.battery_a.toFixed(2) : '—';
    this.wheel_mps.textContent = t ? wheelSpeedText(t.wheel_speed_mps, this.units()) : '—';
    this.wheel_mps.title = t ? `one Hall pulse a wheel turn; below ${wheelSpeedText(SLOWEST_SEEN_MPS, this.units()).slice(2)} (a turn in 2 s) the board reads the wheel as standing` : '';
  }
}
