/**
 * What the page knows of the connected board, folded from the EB1 messages it sent
 * (the board is the truth; the page only remembers its last word on each thing).
 */
import type { BoardMessage, BoardModeName, BoardScreenName, HelloMessage, TelemetrySample } from '../../serial/messages.ts';

export interface BoardState {
  hello?: HelloMessage;
  lcd: [string, string];
  mode?: BoardModeName;
  /** RB7..RB0 levels; a relay is on while its bit is 0. */
  portb?: number;
  screen?: BoardScreenName;
  /** The relay dead time is running: both groups open. */
  wait: boolean;
  gear?: number;
  setpoint_adc?: number;
  position_adc?: number;
  /** The pot reading of the latest telemetry line. */
  pot_adc?: number;
  telemetry?: TelemetrySample;
  rx_bad?: number;
}

export const emptyBoardState = (): BoardState => ({ lcd: ['', ''], wait: false });

/** The state after one message; messages the board never sends (Q, P) change nothing. */
export function applyMessage(s: BoardState, m: BoardMessage, sample?: TelemetrySample): BoardState {
  switch (m.type) {
    case 'hello':
      return { ...s, hello: m };
    case 'lcd': {
      const lcd: [string, string] = [s.lcd[0], s.lcd[1]];
      lcd[m.row] = m.text;
      return { ...s, lcd };
    }
    case 'mode':
      return { ...s, mode: m.mode, portb: m.portb, screen: m.screen, wait: m.wait };
    case 'gear':
      return { ...s, gear: m.gear, setpoint_adc: m.setpoint_adc, position_adc: m.position_adc };
    case 'telemetry':
      return { ...s, pot_adc: m.pot_adc, rx_bad: m.rx_bad, ...(sample ? { telemetry: sample } : {}) };
    default:
      return s;
  }
}

/** RB2..RB7, the six relays: power RB2–RB4, regeneration RB5–RB7 (native/firmware.h). */
export const RELAY_BITS = [2, 3, 4, 5, 6, 7] as const;
export const relayOn = (portb: number, bit: number): boolean => ((portb >> bit) & 1) === 0;
