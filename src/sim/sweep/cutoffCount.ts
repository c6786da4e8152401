/**
 * How many of a sweep's rides the low-voltage cut-off ended with charge left (plausibility.ts's
 * cutoffChargeLeftFlag): their distances are the cut-off's, not the pack's, so a chart of range over
 * the sweep shows them beside rides that ran the pack down. Linear in the outcomes.
 */
import { CUTOFF_FLAG_FIELD, cutoffChargeLeftFlag } from '../plausibility.ts';
import type { SweepOutcome } from './types.ts';

const cutOffWithCharge = (o: Extract<SweepOutcome, { ok: true }>): boolean =>
  o.plausibility_flags ? o.plausibility_flags.some((f) => f.field === CUTOFF_FLAG_FIELD) : cutoffChargeLeftFlag(o.summary) !== undefined;

export function cutoffChargeLeftCount(outcomes: readonly SweepOutcome[]): { flagged: number; ok: number } {
  let flagged = 0, ok = 0;
  for (const o of outcomes) {
    if (!o.ok) continue;
    ok++;
    if (cutOffWithCharge(o)) flagged++;
  }
  return { flagged, ok };
}

/** "3 of 12 points ended on the low-voltage cut-off with charge left: …", or '' when none did. */
export function cutoffChargeLeftText(outcomes: readonly SweepOutcome[]): string {
  const { flagged, ok } = cutoffChargeLeftCount(outcomes);
  if (flagged === 0) return '';
  return `⚠ ${flagged} of ${ok} points ended on the low-voltage cut-off with charge left: their range is the cut-off's (the pack sagged under load), not the battery's; each point's flag says by how much.`;
}
