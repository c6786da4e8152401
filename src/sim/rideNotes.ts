/**
 * Notes on a ride's summary: a number that is right but reads as a fault without its reason (not a
 * plausibility flag: nothing here is physically impossible, so the page shows it without a ⚠).
 *
 *   regenerated ≈ 0 Wh in regeneration mode (road model): the road model regenerates only while braking
 *   (native/plant.h, drive_mode 1: "road: regeneration when braking"), and its rider brakes only to the
 *   speed limit on descents (rider_speed_limit_mps, 0 = off) and for stop signs; a ride with neither never
 *   brakes, so it regenerates nothing.
 *
 *   max speed above 45 km/h with no speed limit set (road model): the rider brakes only to the speed limit
 *   (rider_speed_limit_mps, 0 = off) and for stop signs, so an unbraked descent runs to the speed that drag
 *   and the grade allow (55 km/h on the Shaker route's descents). Physically right, and a racer descends
 *   faster; but few riders let a loaded e-bike run so, and a range or a time ridden so is not theirs.
 *   45 km/h is the EU's speed-pedelec assistance limit (an assumption as a rider's braking speed).
 *
 * Pure functions of the summary, so the ride summary and the CLI say the same (docs/plausibility.md).
 */
import type { RunSummary } from './run.ts';

/** A summary field (dotted as in plausibility flags) and the note that explains it. */
export interface RideNote {
  field: string;
  note: string;
}

/** Half the summary's last digit (0.1 Wh): what shows as 0.0 counts as nothing. */
const NOTHING_WH = 0.05;

export function noRegenNote(s: Pick<RunSummary, 'mode' | 'road' | 'energy_wh' | 'settings'>): string | undefined {
  if (!s.road || s.mode !== 'regen' || !((s.energy_wh.regenerated ?? 0) < NOTHING_WH)) return undefined;
  const set = s.settings;
  if (set && set.ctrl_regen_on === 0 && set.regen_chain_on === 0) {
    return 'no energy regenerated: this bike has no regeneration path (the controller\'s regeneration and the regeneration chain are both off)';
  }
  if ((s.energy_wh.brakes ?? 0) < NOTHING_WH) {
    return 'no energy regenerated: regeneration acts when braking, and this rider never braked (the rider brakes only to the speed limit on descents and for stop signs) — set a speed limit for descents or place stop signs';
  }
  return `no energy regenerated: the rider braked (${s.energy_wh.brakes!.toFixed(1)} Wh into the friction brakes), but never where the regeneration strategy allows it or fast enough for the chain to charge`;
}

/** 45 km/h (EU speed-pedelec limit): above it, a ride with no speed limit says that nothing slowed it. */
export const UNBRAKED_NOTE_MPS = 12.5;

export function unbrakedNote(s: Pick<RunSummary, 'road' | 'max_speed_mps' | 'settings'>): string | undefined {
  if (!s.road || !(s.max_speed_mps > UNBRAKED_NOTE_MPS) || !s.settings || s.settings.rider_speed_limit_mps !== 0) return undefined;
  return 'above 45 km/h (28 mph) with no speed limit set: this rider brakes only to a speed limit (off) and for stop signs, so a descent runs to the speed drag and the grade allow — set a speed limit for descents (rider_speed_limit_mps) to ride as most riders do';
}

/** Every note on the summary, in the summary's order. */
export function rideNotes(s: RunSummary): RideNote[] {
  const out: RideNote[] = [];
  const fast = unbrakedNote(s);
  if (fast) out.push({ field: 'max_speed_mps', note: fast });
  const regen = noRegenNote(s);
  if (regen) out.push({ field: 'energy_wh.regenerated', note: regen });
  return out;
}

export const noteOfField = (notes: readonly RideNote[], field: string): string | undefined => notes.find((n) => n.field === field)?.note;
