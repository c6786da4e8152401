/**
 * Why a bike at rest stands (plant status "stalled": at rest, static friction holding it, nothing
 * changing until an input does; native/plant.h), in one word and a reason. The status line
 * (rideStatusText.ts), the readout bar, the chart marks and the summary all take their words from
 * here, so the four never disagree. "Stalled" is kept for a real stall, a drive or rider that is
 * asked to move the bike and does not:
 *
 *   standing  the board's relays have the drive off (drive_mode 3 with the board in the loop), or a
 *             thesis-variant bike with nothing driving it (no drive mode that powers the motor)
 *   held      road model: nothing asks the bike to move (no rider power, no throttle in a mode that
 *             drives the motor), so the rider holds it at rest (road.c RS_HELD: it does not roll back)
 *   stalled   something asks it to move (rider power > 0, or the throttle open in battery or
 *             regeneration mode, or the thesis motor switched on) and does not overcome static
 *             friction; with the pack empty (road: state of charge ≤ 0) the drive has nothing to give
 *
 * A stop sign's dwell and a walk are rider states (riderState.ts), not rest: their words are there.
 */

/** plant.h drive_mode: 0 battery and 1 regeneration drive the motor from the throttle; 2 manual charges; 3 open. */
const DRIVING_MODES = new Set([0, 1]);
const DRIVE_MODE_OPEN = 3;
/** The road model's state of charge stops at 0: at or below this the pack is empty. */
const EMPTY_SOC = 1e-6;

export type AtRestWord = 'standing' | 'held' | 'stalled';

export interface AtRestInput {
  road: boolean;
  /** The plant's settings now (drive_mode, throttle, rider_power_w); absent ones count as not asking. */
  settings?: Partial<Record<string, number>>;
  /** The road model's state of charge (0–1). */
  soc?: number;
  /** The board is in the loop. */
  board?: boolean;
}

export interface AtRest {
  word: AtRestWord;
  /** Why, as a clause: "the battery is empty, …". */
  why: string;
}

export function atRest(s: AtRestInput): AtRest {
  const set = s.settings ?? {};
  const mode = set.drive_mode;
  if (s.board && mode === DRIVE_MODE_OPEN) return { word: 'standing', why: "the board's relays have the drive off" };
  const rider = (set.rider_power_w ?? 0) > 0;
  const drive = mode !== undefined && DRIVING_MODES.has(mode) && (s.road ? (set.throttle ?? 0) > 0 : true);
  if (s.road && s.soc !== undefined && s.soc <= EMPTY_SOC && (rider || drive)) {
    return { word: 'stalled', why: rider ? "the battery is empty, and the rider's effort alone does not overcome static friction" : 'the battery is empty: the drive has nothing to give' };
  }
  if (rider || drive) {
    const who = rider && drive ? 'the drive and the rider push' : rider ? 'the rider pushes' : s.road ? 'the throttle is open' : 'the motor is on';
    return { word: 'stalled', why: `${who}, but the bike does not move from rest (static friction, the grade or a drive that gives nothing holds it)` };
  }
  if (s.road) return { word: 'held', why: 'nothing asks the bike to move (no rider power, no throttle), and the rider holds it at rest' };
  return { word: 'standing', why: 'nothing drives the bike, and static friction holds it at rest' };
}

export const capitalized = (w: string): string => w.charAt(0).toUpperCase() + w.slice(1);
