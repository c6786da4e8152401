/**
 * Under the sweep's status line: how many points the low-voltage cut-off ended with charge left
 * (src/sim/sweep/cutoffCount.ts), so a range chart is not read as the battery's range. Its own line,
 * shown only when some point did.
 */
import { cutoffChargeLeftText } from '../../sim/sweep/cutoffCount.ts';
import { noRegenText } from '../../sim/sweep/noRegenCount.ts';
import type { SweepOutcome } from '../../sim/sweep/types.ts';

function noteLine(status: HTMLElement, testid: string, className: string, text: string): void {
  let line = status.parentElement?.querySelector<HTMLElement>(`[data-testid="${testid}"]`) ?? null;
  if (!line) {
    line = document.createElement('p');
    line.className = className;
    line.dataset.testid = testid;
    status.after(line);
  }
  line.textContent = text;
  line.hidden = text === '';
}

/** Also the regeneration-mode rides that regenerated nothing, with the reason (rideNotes.ts): a note, not a flag. */
export function showCutoffNote(status: HTMLElement, outcomes: readonly SweepOutcome[]): void {
  noteLine(status, 'explore-no-regen', 'hint', noRegenText(outcomes));
  noteLine(status, 'explore-cutoff', 'hint flagged', cutoffChargeLeftText(outcomes));
}
