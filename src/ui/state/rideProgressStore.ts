/**
 * How far the ride had got, kept across a reload so that the page can say what a reload did to it.
 * A reload does not resume a ride (docs/app-shell.md, "What a reload keeps"): the plant's state
 * lives in the ride Worker, and a resumed ride would need every state of the plant and the
 * board stored and checked; the ride starts again at its start with the user's settings, and the
 * page says where it had been. Only the position is stored: a few dozen characters.
 */
import { formatRideTime } from '../rideTime.ts';
import type { Units } from '../unitSystem.ts';

export const RIDE_PROGRESS_KEY = 'ebike-dashboard/ride-progress';
export const RIDE_PROGRESS_VERSION = 1;

export interface RideProgress {
  routeName: string;
  time_s: number;
  distance_m: number;
}

const MAX_NAME = 200;

/** The stored progress, or undefined for none, another version, or anything that does not check out. */
export function parseRideProgress(text: string | null | undefined): RideProgress | undefined {
  if (!text) return undefined;
  let raw: unknown;
  try {
    raw = JSON.parse(text);
  } catch {
    return undefined;
  }
  if (typeof raw !== 'object' || raw === null) return undefined;
  const r = raw as Record<string, unknown>;
  const ok =
    r.version === RIDE_PROGRESS_VERSION &&
    typeof r.routeName === 'string' &&
    r.routeName.length <= MAX_NAME &&
    typeof r.time_s === 'number' &&
    Number.isFinite(r.time_s) &&
    r.time_s > 0 &&
    typeof r.distance_m === 'number' &&
    Number.isFinite(r.distance_m) &&
    r.distance_m >= 0;
  return ok ? { routeName: r.routeName as string, time_s: r.time_s as number, distance_m: r.distance_m as number } : undefined;
}

/** Remembers the ride's position; a ride at its start (t = 0) clears it. */
export function saveRideProgress(p: RideProgress, storage: Storage | undefined = globalThis.localStorage): void {
  try {
    if (!(p.time_s > 0)) storage?.removeItem(RIDE_PROGRESS_KEY);
    else storage?.setItem(RIDE_PROGRESS_KEY, JSON.stringify({ version: RIDE_PROGRESS_VERSION, routeName: p.routeName.slice(0, MAX_NAME), time_s: p.time_s, distance_m: p.distance_m }));
  } catch {
    // A full quota or private mode: only the reload's note is lost.
  }
}

export function loadRideProgress(storage: Storage | undefined = globalThis.localStorage): RideProgress | undefined {
  try {
    return parseRideProgress(storage?.getItem(RIDE_PROGRESS_KEY));
  } catch {
    return undefined;
  }
}

/** What the page says after a reload that cut a ride short. */
export function rideProgressNote(p: RideProgress, u: Units): string {
  return (
    `Before the reload the ride on ${p.routeName} was at ${formatRideTime(p.time_s)} (min:s), ${u.distance(p.distance_m).toFixed(2)} ${u.distanceLabel}. ` +
    'A reload does not resume a ride: it starts again at its start, with your settings.'
  );
}
