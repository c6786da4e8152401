/**
 * How many of a sweep's regeneration-mode rides regenerated nothing, and why (rideNotes.ts's
 * noRegenNote): a sweep of mode = battery, regen on a route where the rider never brakes gives two
 * equal rows, which read as "regeneration does nothing" unless the reason is beside them. Linear in
 * the outcomes.
 */
import { noRegenNote } from '../rideNotes.ts';
import type { SweepOutcome } from './types.ts';

export function noRegenCount(outcomes: readonly SweepOutcome[]): { none: number; regen: number; first?: string } {
  let none = 0, regen = 0;
  let first: string | undefined;
  for (const o of outcomes) {
    if (!o.ok || !o.summary.road || o.summary.mode !== 'regen') continue;
    regen++;
    const note = noRegenNote(o.summary);
    if (!note) continue;
    none++;
    first ??= note;
  }
  return { none, regen, first };
}

/** "2 of 3 rides in regeneration mode regenerated nothing (the first: …)", or '' when none did. */
export function noRegenText(outcomes: readonly SweepOutcome[]): string {
  const { none, regen, first } = noRegenCount(outcomes);
  if (none === 0) return '';
  return `${none} of ${regen} rides in regeneration mode regenerated nothing (the first: ${first!.replace(/^no energy regenerated: /, '')}).`;
}
