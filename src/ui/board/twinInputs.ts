/**
 * The digital twin's inputs: the drive mode and gear ratio the plant should run with so
 * that it rides as the connected board's relays and CVT actuator say. The mapping is
 * native/board.h's (board_plant_mode, board_cvt_ratio), applied to what the board reported
 * rather than computed again from physics:
 *   drive_mode: RB2–RB4 all closed and RB5–RB7 not all → 0 battery; RB5–RB7 all closed and
 *               RB2–RB4 not all → 1 regeneration; anything else (off, dead time) → 3 open
 *   gear_ratio: the pot position on the 8-bit scale, linear from gear 1's set point
 *               (BOARD_RATIO_LOW) to gear 9's (BOARD_RATIO_HIGH), clamped
 */
import type { BoardState } from './boardState.ts';

/** native/board.h and native/firmware.h. */
const BOARD_RATIO_LOW = 1.2;
const BOARD_RATIO_HIGH = 4.6;
const GEAR1_ADC8 = 50;
const GEAR9_ADC8 = 50 + 25 * 8;
const POWER_BITS = 0x1c;
const REGEN_BITS = 0xe0;
const DRIVE_BATTERY = 0, DRIVE_REGEN = 1, DRIVE_OPEN = 3;

export interface TwinInputs {
  drive_mode?: number;
  gear_ratio?: number;
}

export function driveModeOf(portb: number): number {
  const powerClosed = (portb & POWER_BITS) === 0, regenClosed = (portb & REGEN_BITS) === 0;
  if (powerClosed && !regenClosed) return DRIVE_BATTERY;
  if (regenClosed && !powerClosed) return DRIVE_REGEN;
  return DRIVE_OPEN;
}

export function gearRatioOf(position_adc: number, adc_bits: 8 | 10): number {
  const pos8 = adc_bits === 10 ? position_adc / 4 : position_adc;
  const r = BOARD_RATIO_LOW + ((pos8 - GEAR1_ADC8) / (GEAR9_ADC8 - GEAR1_ADC8)) * (BOARD_RATIO_HIGH - BOARD_RATIO_LOW);
  return Math.min(BOARD_RATIO_HIGH, Math.max(BOARD_RATIO_LOW, r));
}

/** What the board's last reports ask of the plant; a field it has not reported yet is left out. */
export function twinInputs(s: BoardState): TwinInputs {
  const out: TwinInputs = {};
  if (s.portb !== undefined) out.drive_mode = driveModeOf(s.portb);
  const pos = s.pot_adc ?? s.position_adc;
  if (pos !== undefined) out.gear_ratio = gearRatioOf(pos, s.hello?.adc_bits ?? 10);
  return out;
}
