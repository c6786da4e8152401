/**
 * The sweep's chart: the view's controls (chart kind, metric, x, y, the values the other
 * inputs are held at), one Plotly chart, and the picked point (hover shows a point's inputs;
 * a click picks it: its inputs and results, "open in the ride" and "add to a set"). Redraws
 * are requested, not made: at most one per animation frame, and none while nothing changed.
 */
import type { SweepOutcome, SweepValue } from '../../sim/sweep/types.ts';
import { METRICS, cellText, metricInfo } from '../../sim/scenarioSets/diffTable.ts';
import { CHART_KINDS, defaultView, fixedInputs, sweepFigure, type ExploreView, type Figure } from '../../sim/report/figures.ts';
import { inputValues, varyingInputs } from '../../sim/report/sweepTable.ts';
import { h } from '../board/dom.ts';
import { Plotly, PLOT_CONFIG } from '../plotly.ts';

const CHART_LABEL: Record<ExploreView['chart'], string> = { lines: 'lines against one input', heatmap: 'heatmap against two', contour: 'contour against two', gain: 'regeneration gain (%)' };

export interface PickedPoint {
  outcome: SweepOutcome;
}

export class SweepChart {
  readonly el: HTMLElement;
  readonly plot = h('div', { class: 'explore-plot', 'data-testid': 'explore-plot' });
  private readonly chart = h('select', { 'data-testid': 'explore-chart' });
  private readonly metric = h('select', { 'data-testid': 'explore-metric' });
  private readonly x = h('select', { 'data-testid': 'explore-x' });
  private readonly y = h('select', { 'data-testid': 'explore-y' });
  private readonly fixedEl = h('div', { class: 'explore-fixed', 'data-testid': 'explore-fixed' });
  readonly picked = h('div', { class: 'explore-picked', 'data-testid': 'explore-picked', 'aria-live': 'polite' });
  private outcomes: SweepOutcome[] = [];
  private byIndex = new Map<number, SweepOutcome>();
  private viewState: ExploreView | undefined;
  private frame = 0;
  private drawn: Promise<void> = Promise.resolve();
  private listening = false;
  private disposed = false;

  constructor(private readonly actions: { open(o: SweepOutcome): void; addToSet(o: SweepOutcome): void; viewChanged(): void }) {
    for (const k of CHART_KINDS) this.chart.add(new Option(CHART_LABEL[k], k));
    for (const m of METRICS) this.metric.add(new Option(`${m.label} (${m.unit})`, m.key));
    this.el = h(
      'div',
      { class: 'explore-chart', hidden: true },
      h('div', { class: 'explore-view' }, h('label', {}, 'Chart', this.chart), h('label', {}, 'Metric (maps, gain)', this.metric), h('label', {}, 'x', this.x), h('label', {}, 'y / one line per', this.y)),
      this.fixedEl,
      this.plot,
      this.picked,
    );
    for (const c of [this.chart, this.metric, this.x, this.y]) c.addEventListener('change', () => this.fromControls());
  }

  get view(): ExploreView | undefined {
    return this.viewState;
  }

  /** New outcomes (streamed or final); the view is kept where it still fits them. */
  setOutcomes(outcomes: SweepOutcome[], view?: ExploreView): void {
    this.outcomes = outcomes;
    this.byIndex = new Map(outcomes.map((o) => [o.index, o]));
    this.el.hidden = outcomes.length === 0;
    const inputs = [...inputValues(outcomes).keys()];
    const next = view ?? this.viewState;
    this.viewState = next && inputs.includes(next.x) ? next : defaultView(outcomes);
    this.controls();
    this.request();
  }

  private controls(): void {
    const v = this.viewState!;
    const vary = varyingInputs(this.outcomes);
    const names = vary.length ? vary : [...inputValues(this.outcomes).keys()];
    const fill = (s: HTMLSelectElement, values: string[], value: string | undefined) => {
      if (s.options.length !== values.length || [...s.options].some((o, k) => o.value !== values[k])) s.replaceChildren(...values.map((n) => new Option(n || '(none)', n)));
      s.value = value ?? '';
    };
    this.chart.value = v.chart;
    this.metric.value = v.metric;
    fill(this.x, names, v.x);
    fill(this.y, ['', ...names], v.y);
    const fixed = fixedInputs(this.outcomes, v);
    const all = inputValues(this.outcomes);
    this.fixedEl.replaceChildren(
      ...Object.entries(fixed).map(([name, value]) => {
        const s = h('select', { 'data-testid': `explore-fixed-${name}` });
        for (const val of all.get(name) ?? []) s.add(new Option(String(val), JSON.stringify(val)));
        s.value = JSON.stringify(value);
        s.addEventListener('change', () => {
          this.viewState = { ...this.viewState!, fixed: { ...this.viewState!.fixed, [name]: JSON.parse(s.value) as SweepValue } };
          this.request();
          this.actions.viewChanged();
        });
        return h('label', {}, `${name} held at`, s);
      }),
    );
  }

  private fromControls(): void {
    this.viewState = {
      chart: this.chart.value as ExploreView['chart'],
      metric: this.metric.value as ExploreView['metric'],
      x: this.x.value,
      ...(this.y.value ? { y: this.y.value } : {}),
      ...(this.viewState?.fixed ? { fixed: this.viewState.fixed } : {}),
    };
    this.controls();
    this.request();
    this.actions.viewChanged();
  }

  /** The figure the chart shows now (the report takes the same). */
  figure(view = this.viewState): Figure | undefined {
    return view && this.outcomes.length ? sweepFigure(this.outcomes, view) : undefined;
  }

  private request(): void {
    if (this.frame || this.disposed) return;
    this.frame = requestAnimationFrame(() => {
      this.frame = 0;
      this.drawn = this.drawn.then(() => this.draw());
    });
  }

  /** Resolves once the chart shows the present outcomes. */
  async settled(): Promise<void> {
    while (this.frame) await new Promise((r) => requestAnimationFrame(() => r(undefined)));
    await this.drawn;
  }

  private async draw(): Promise<void> {
    const f = this.figure();
    if (!f || this.disposed) return;
    const el = await Plotly.react(this.plot, f.data, f.layout, PLOT_CONFIG);
    this.plot.dataset.points = String(this.outcomes.length);
    if (this.listening) return;
    this.listening = true;
    el.on('plotly_click', (e) => {
      const p = e.points[0];
      const k = typeof p?.customdata === 'number' ? p.customdata : Number(p?.customdata);
      const o = this.byIndex.get(k);
      if (o) this.pick(o);
    });
  }

  pick(o: SweepOutcome): void {
    const inputs = Object.entries(o.inputs).map(([k, v]) => `${k} = ${v}`).join(', ');
    const result = o.ok
      ? METRICS.map((m) => `${m.label} ${cellText({ value: o.metrics[m.key] === null ? null : (o.metrics[m.key] as number) * m.scale }, m)} ${m.unit}`).join(' · ') + ` · ended by ${o.metrics.stop_reason}`
      : `failed: ${o.error}`;
    const open = h('button', { type: 'button', 'data-testid': 'explore-open-run', text: 'Open in the ride' });
    open.disabled = !o.ok;
    open.addEventListener('click', () => this.actions.open(o));
    const add = h('button', { type: 'button', class: 'secondary', 'data-testid': 'explore-add-to-set', text: 'Add to scenario set' });
    add.disabled = !o.ok;
    add.addEventListener('click', () => this.actions.addToSet(o));
    this.picked.dataset.index = String(o.index);
    this.picked.replaceChildren(h('p', {}, h('strong', { text: `Run #${o.index}: ` }), inputs), h('p', { class: 'hint', text: result }), open, add);
  }

  dispose(): void {
    this.disposed = true;
    if (this.frame) cancelAnimationFrame(this.frame);
    Plotly.purge(this.plot);
  }
}

export { metricInfo };
