/**
 * Under the sweep's status line: how many points the low-voltage cut-off ended with charge left
 * (src/sim/sweep/cutoffCount.ts), so a range chart is not read as the battery's range. Its own line,
 * shown only when some point did.
 */
import { cutoffChargeLeftText } from '../../sim/sweep/cutoffCount.ts';
import type { SweepOutcome } from '../../sim/sweep/types.ts';

export function showCutoffNote(status: HTMLElement, outcomes: readonly SweepOutcome[]): void {
  let line = status.parentElement?.querySelector<HTMLElement>('[data-testid="explore-cutoff"]') ?? null;
  if (!line) {
    line = document.createElement('p');
    line.className = 'hint flagged';
    line.dataset.testid = 'explore-cutoff';
    status.after(line);
  }
  const text = cutoffChargeLeftText(outcomes);
  line.textContent = text;
  line.hidden = text === '';
}
