/**
 * The digital twin's inputs: the drive mode and gear ratio the plant should run with so
 * that it rides as the connected board's relays and CVT actuator say. The mapping is
 * native/board.h's (board_plant_mode_for_portb, board_ratio_for_position), run in the wasm,
 * applied to what the board reported rather than computed again from physics.
 */
import type { BoardMapping } from '../../sim/board.ts';
import type { BoardState } from './boardState.ts';

export interface TwinInputs {
  drive_mode?: number;
  gear_ratio?: number;
}

/** What the board's last reports ask of the plant; a field it has not reported yet is left out. */
export function twinInputs(s: BoardState, map: BoardMapping): TwinInputs {
  const out: TwinInputs = {};
  if (s.portb !== undefined) out.drive_mode = map.plantModeForPortb(s.portb);
  const pos = s.pot_adc ?? s.position_adc;
  if (pos !== undefined) out.gear_ratio = map.ratioForPosition(pos, s.hello?.adc_bits ?? 10);
  return out;
}
