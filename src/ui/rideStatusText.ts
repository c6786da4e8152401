/**
 * The status line's words for the ride's state. Only a terminal status (the route's end, a
 * voltage limit, the time limit, a numeric error, a climb the rider will not walk) ends the
 * ride. "stalled" is a state the ride leaves: the bike stands at rest, static friction holding
 * it, until an input changes (native/plant.h, PLANT_STALLED; docs/model.md); the line calls it
 * held, standing or stalled by what holds the bike (atRest.ts, as the summary and the chart do). With the board in
 * the loop the ride's clock runs on while it stands, since the board may switch the drive on;
 * its relays open (drive_mode 3, open) are the usual reason, and key 2 on the main screen is
 * power (native/firmware.c). A status event's time is the time of the change it reports, so
 * while the ride plays the line names no time: the Time readout runs on.
 */
import type { PlantStatus } from '../sim/plant.ts';
import type { StatusEvent } from '../sim/schedulerProtocol.ts';
import { atRest, capitalized } from './atRest.ts';
import { formatRideTime } from './rideTime.ts';

/** plant.h PLANT_MODE_OPEN: no relay closed, the motor is off the battery. */
const DRIVE_MODE_OPEN = 3;

export type RideStatusInput = Pick<StatusEvent, 'plantStatus' | 'playing' | 'warp' | 'time_s'> &
  Partial<Pick<StatusEvent, 'firmware' | 'settings' | 'model'>> & {
    /** The road model's state of charge now (the latest snapshot's), for a bike stalled on an empty pack. */
    soc?: number;
  };

const TERMINAL: Record<Exclude<PlantStatus, 'running' | 'stalled'>, string> = {
  distance: 'the end of the route',
  'voltage-low': 'the battery voltage fell to its lower limit',
  'voltage-high': 'the battery voltage rose to its upper limit',
  time: 'the time limit',
  'numeric-error': 'a numeric error (the last finite state is kept)',
  walk: 'a climb too steep to ride, and the rider does not walk (rider_walks = 0)',
};

/** True for a status no step leaves: the ride is over until Reset. */
export function isTerminalStatus(status: PlantStatus): boolean {
  return status !== 'running' && status !== 'stalled';
}

/** Why the bike stands (atRest.ts: standing, held or stalled), and what sets it moving. */
function standingText(s: RideStatusInput): string {
  const at = s.playing ? '' : ` at ${formatRideTime(s.time_s)}`;
  const rest = atRest({ road: s.model === 'road', settings: s.settings, soc: s.soc, board: s.firmware !== undefined });
  const head = `${capitalized(rest.word)}${at}`;
  if (s.firmware) {
    const clock = s.playing ? `; the ride's clock runs on at ${s.warp}×` : '';
    if (s.settings?.drive_mode === DRIVE_MODE_OPEN) {
      const then = s.playing ? '' : ', and Play';
      return `${head}: the board's relays have the drive off (press 2, Pwr, on the board's keypad for power${then})${clock}.`;
    }
    return `${head}: ${rest.why}${clock}; the board may still change the mode or gear.`;
  }
  return `${head}: ${rest.why}. Change an input (rider power, throttle, drive mode, route) and press Play.`;
}

/**
 * The line for a status event, or undefined when the status changes nothing the line says (a
 * fresh ride at t = 0, paused: the view's own "Ready" line stays).
 */
export function rideStatusText(s: RideStatusInput): string | undefined {
  if (s.plantStatus === 'stalled') return standingText(s);
  if (isTerminalStatus(s.plantStatus)) return `Ride ended at ${formatRideTime(s.time_s)} (min:s): ${TERMINAL[s.plantStatus as keyof typeof TERMINAL]}.`;
  if (s.playing) return `Riding at ${s.warp}× …`;
  if (s.time_s > 0) return `Paused at ${formatRideTime(s.time_s)} (min:s).`;
  return undefined;
}

/** What the status line says after Step: where the ride is and how long a step is. */
export function stepNote(s: Pick<StatusEvent, 'time_s' | 'dt_s' | 'plantStatus' | 'warp'> & Partial<Pick<StatusEvent, 'firmware' | 'settings'>>): string {
  if (s.plantStatus !== 'running') return rideStatusText({ ...s, playing: false })!;
  return `Stepped to ${formatRideTime(s.time_s)} (min:s): one step is ${s.dt_s} s of riding. Play runs the steps continuously.`;
}
