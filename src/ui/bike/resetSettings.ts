/**
 * Settings that act only when a ride is reset: the plant copies them into the start state
 * (road.c road_reset: start_speed_mps, start_soc, motor_start_temp_c; thesis.c thesis_reset:
 * start_voltage_v, start_speed_mps) and never reads them again, so a change mid-ride does
 * nothing until the next reset. native/plant.h has no flag for this; its table says it in
 * the description ("Bike speed at reset"), and this list is read from those words, so a new
 * setting described "… at reset" joins it without a change here (tests/resetSettings.test.ts
 * checks the list against the plant itself).
 */
import type { SettingRow } from './catalog.ts';

export const actsAtReset = (row: Pick<SettingRow, 'description'>): boolean => /\bat reset\b/i.test(row.description);

/**
 * The reset-time settings whose value now differs from the one the ride started with: a change
 * made after the ride started, waiting for the next reset. Name → the value that will apply.
 */
export function pendingAtReset(rows: readonly SettingRow[], rideStartedWith: Record<string, number>, now: Record<string, number>): Record<string, number> {
  const out: Record<string, number> = {};
  for (const row of rows) {
    if (!actsAtReset(row)) continue;
    const v = now[row.name], was = rideStartedWith[row.name];
    if (v !== undefined && was !== undefined && v !== was) out[row.name] = v;
  }
  return out;
}

/** Of a set of inputs for the running ride, those the ride can take now (not the reset-time ones). */
export function liveInputs<T extends Record<string, number>>(rows: readonly SettingRow[], inputs: T): Partial<T> {
  const atReset = new Set(rows.filter(actsAtReset).map((r) => r.name as string));
  return Object.fromEntries(Object.entries(inputs).filter(([n]) => !atReset.has(n))) as Partial<T>;
}
