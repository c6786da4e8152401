/**
 * The causality walkthrough: Restart / Back / Next / To the end over the steps of the SCAP log
 * (src/sim/bondgraph/walkthrough.ts), one bond per step, with that step's log lines. It only tells
 * the drawing which strokes to show; the assignment itself is the core's. A loaded graph opens
 * at step 1 (issue 12: opening at "step 16 of 16" skipped the lesson): the first stroke and why,
 * with To the end one click away. The same steps loaded again (the ride's model changed, the graph
 * did not) keep the student's place.
 */
import { shownAfter, type WalkStep } from '../../sim/bondgraph/walkthrough.ts';
import { h } from './dom.ts';

export type ShowCausality = (stroked: Set<number>, current: number | undefined, derivative: Set<string>) => void;

const KIND_WORDS: Record<string, string> = {
  source: 'source',
  propagate: 'propagation',
  'storage-integral': 'storage, integral causality',
  'storage-derivative': 'derivative causality',
  resistor: 'resistor (arbitrary: algebraic loop)',
  arbitrary: 'arbitrary',
  conflict: 'causal conflict',
};

/** The step a loaded graph opens at (clamped to the steps there are). */
export const FIRST_STEP = 1;

/** Same bonds, strokes and log lines, in order: a re-analysis of an unchanged graph. */
function sameSteps(a: WalkStep[], b: WalkStep[]): boolean {
  if (a.length !== b.length || a.length === 0) return false;
  return a.every((s, i) => s.bond === b[i].bond && s.strokeAt === b[i].strokeAt && s.entries.length === b[i].entries.length && s.entries.every((e, j) => e.explanation === b[i].entries[j].explanation));
}

export class WalkthroughController {
  readonly el: HTMLElement;
  private steps: WalkStep[] = [];
  private position = 0;
  private readonly positionText = h('span', { class: 'bg-walk-position', 'data-testid': 'bg-walk-position' });
  private readonly log = h('div', { class: 'bg-walk-log', 'data-testid': 'bg-walk-log', 'aria-live': 'polite' });
  private readonly history = h('ol', { class: 'bg-walk-history', 'data-testid': 'bg-walk-history' });
  private readonly buttons: Record<'restart' | 'back' | 'next' | 'end', HTMLButtonElement>;

  constructor(private readonly show: ShowCausality) {
    const button = (key: string, text: string, go: () => void) => {
      const b = h('button', { type: 'button', class: 'secondary', 'data-testid': `bg-walk-${key}` }, text);
      b.addEventListener('click', go);
      return b;
    };
    this.buttons = {
      restart: button('restart', 'Restart', () => this.go(0)),
      back: button('back', 'Back', () => this.go(this.position - 1)),
      next: button('next', 'Next', () => this.go(this.position + 1)),
      end: button('end', 'To the end', () => this.go(this.steps.length)),
    };
    this.el = h(
      'div',
      { class: 'bg-walkthrough', 'data-testid': 'bg-walkthrough' },
      h('h3', {}, 'Causality, step by step (SCAP, §3.4)'),
      h('div', { class: 'bg-walk-buttons' }, this.buttons.restart, this.buttons.back, this.buttons.next, this.buttons.end, this.positionText),
      this.log,
      h('details', {}, h('summary', {}, 'Steps so far'), this.history),
    );
  }

  load(steps: WalkStep[]): void {
    const same = sameSteps(this.steps, steps);
    this.steps = steps;
    this.go(same ? this.position : FIRST_STEP);
  }

  /** Where the walkthrough stands: 0 before the first step, steps.length at the end. */
  get at(): { position: number; of: number } {
    return { position: this.position, of: this.steps.length };
  }

  private go(k: number): void {
    this.position = Math.max(0, Math.min(this.steps.length, k));
    const { bonds, derivative } = shownAfter(this.steps, this.position);
    const current = this.position > 0 ? this.steps[this.position - 1] : undefined;
    this.show(bonds, current?.bond, derivative);
    this.positionText.textContent = `step ${this.position} of ${this.steps.length}`;
    this.buttons.restart.disabled = this.buttons.back.disabled = this.position === 0;
    this.buttons.next.disabled = this.buttons.end.disabled = this.position === this.steps.length;
    this.log.replaceChildren(
      ...(current
        ? current.entries.map((e) =>
            h('p', { 'data-kind': e.step, class: e.step === 'conflict' ? 'error' : '' }, h('strong', {}, `${KIND_WORDS[e.step] ?? e.step}: `), e.explanation),
          )
        : [
            h(
              'p',
              {},
              this.steps.length
                ? 'No strokes yet. Next assigns the sources first, then the storages in integral causality, then the R elements, then any bond left — each followed by its consequences through the junctions and two-ports.'
                : 'This graph has no causality to show.',
            ),
          ]),
    );
    this.history.replaceChildren(
      ...this.steps.slice(0, this.position).map((st) =>
        h('li', {}, st.entries.map((e) => `${st.bond !== undefined ? `bond ${st.bond}` : '—'} · ${KIND_WORDS[e.step] ?? e.step} · ${e.element}`).join('; ')),
      ),
    );
  }
}
