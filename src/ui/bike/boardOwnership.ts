/**
 * Which Bike fields the board in the loop owns, and why, from the ride's status: while the firmware drives
 * the bike its relays choose the drive mode and its CVT actuator the gear, so those fields must show the
 * board's values and refuse edits (the scheduler ignores inputs for them anyway).
 */
import type { StatusEvent } from '../../sim/schedulerProtocol.ts';

const REASON: Record<string, string> = {
  drive_mode: "Set by the board: its relays choose the mode (keypad on the Board panel). Turn off “Drive the bike from the board's firmware” there to choose it here.",
  gear_ratio: "Set by the board: its CVT actuator's measured position is the gear (keypad on the Board panel). Turn off “Drive the bike from the board's firmware” there to set it here.",
};

export function boardOwned(status: Pick<StatusEvent, 'firmware'>): Map<string, string> {
  const owned = new Map<string, string>();
  for (const name of status.firmware?.overrides ?? []) owned.set(name, REASON[name] ?? 'Set by the board in the loop.');
  return owned;
}
