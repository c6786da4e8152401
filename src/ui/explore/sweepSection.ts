/**
 * The sweep part of the Explore view: the form, Run and Cancel, progress with the time
 * left, the failed points with their reasons, the chart, and the exports (CSV, JSON, PNG,
 * SVG, the HTML report and the share link). Results stream in as runs finish; the chart
 * redraws at most a few times a second while they do. Cancel stops every worker at once
 * (the pool terminates them) and keeps what had finished.
 */
import { showCutoffNote } from './cutoffNote.ts';
import { outcomesToCsv, outcomesToJson } from '../../sim/report/csv.ts';
import { buildReportHtml } from '../../sim/report/reportHtml.ts';
import { encodeShareState, SHARE_PARAM, type ExploreShare } from '../../sim/report/shareState.ts';
import type { ExploreView } from '../../sim/report/figures.ts';
import type { StartSweep, SweepHandle, SweepOutcome, SweepProgress, SweepSpec } from '../../sim/sweep/types.ts';
import { h } from '../board/dom.ts';
import { downloadText } from '../dom.ts';
import { Plotly, plotlySource } from '../plotly.ts';
import { loadStartSweep } from './pool.ts';
import { reportModel, specInputs } from './reportInputs.ts';
import { SweepChart } from './sweepChart.ts';
import { SweepForm } from './sweepForm.ts';
import { sweepRouteIds } from '../../sim/sweep/roads.ts';
import { NO_RIDE_ROUTE, RIDE_ROUTE_ID, type RideSweepRoad } from './rideRoute.ts';

/** While results stream in, the chart is redrawn at most this often. */
const STREAM_REDRAW_MS = 500;
/** Failed points listed one by one up to this many; the CSV has them all. */
const MAX_FAILURES_LISTED = 50;

export interface SweepSectionDeps {
  startSweep?: StartSweep;
  open(o: SweepOutcome): void;
  addToSet(o: SweepOutcome): void;
  /** The ride's drawn or imported route, if it has one (rideRoute.ts). */
  rideRoad?: () => RideSweepRoad | undefined;
}

const seconds = (s: number) => (s < 90 ? `${s.toFixed(1)} s` : `${(s / 60).toFixed(1)} min`);

export class SweepSection {
  readonly el: HTMLElement;
  readonly form: SweepForm;
  readonly chart: SweepChart;
  private readonly run = h('button', { type: 'button', 'data-testid': 'explore-run', text: 'Run sweep' });
  private readonly cancel = h('button', { type: 'button', class: 'secondary', 'data-testid': 'explore-cancel', text: 'Cancel', disabled: true });
  private readonly progress = h('progress', { max: 1, value: 0, 'data-testid': 'explore-progress' });
  readonly status = h('p', { class: 'hint', role: 'status', 'aria-live': 'polite', 'data-testid': 'explore-status' });
  private readonly failures = h('details', { class: 'explore-failures', 'data-testid': 'explore-failures', hidden: true });
  private readonly exports = h('div', { class: 'export-buttons', hidden: true });
  private handle: SweepHandle | undefined;
  private spec: SweepSpec | undefined;
  private outcomes: SweepOutcome[] = [];
  private lastRedraw = 0;
  private streamTimer = 0;

  constructor(private readonly deps: SweepSectionDeps) {
    this.form = new SweepForm(() => this.formChanged(), () => this.deps.rideRoad?.()?.name);
    this.chart = new SweepChart({ open: deps.open, addToSet: deps.addToSet, viewChanged: () => undefined });
    const button = (label: string, id: string, fn: () => void | Promise<void>) => {
      const b = h('button', { type: 'button', class: 'secondary', 'data-testid': id, text: label });
      b.addEventListener('click', () => void Promise.resolve(fn()).catch((e: Error) => this.say(`${label}: ${e.message}`, true)));
      return b;
    };
    this.exports.append(
      button('Data as CSV', 'explore-csv', () => downloadText('sweep.csv', 'text/csv', outcomesToCsv(this.outcomes))),
      button('Data as JSON', 'explore-json', () => downloadText('sweep.json', 'application/json', outcomesToJson(this.spec!, this.outcomes))),
      button('Chart as PNG', 'explore-png', () => this.image('png')),
      button('Chart as SVG', 'explore-svg', () => this.image('svg')),
      button('HTML report', 'explore-report', () => this.report()),
      button('Copy share link', 'explore-share', () => this.share()),
    );
    this.run.addEventListener('click', () => void this.start());
    this.cancel.addEventListener('click', () => this.stop());
    this.el = h(
      'div',
      { class: 'explore-sweep' },
      this.form.el,
      h('div', { class: 'explore-runbar' }, this.run, this.cancel, this.progress),
      this.status,
      this.failures,
      this.chart.el,
      this.exports,
    );
  }

  private say(text: string, error = false): void {
    this.status.textContent = text;
    this.status.classList.toggle('error', error);
  }

  private formChanged(): void {
    // The form fills itself once while it is built, before this.form is set.
    if (this.form && !this.handle) this.run.disabled = typeof this.form.read() === 'string';
  }

  get running(): boolean {
    return this.handle !== undefined;
  }

  /** Starts the form's sweep (or the given one, from a share link), drawing with `view` once done. */
  async start(specIn?: SweepSpec, view?: ExploreView): Promise<void> {
    if (this.handle) return;
    this.form.refreshRideRoute();
    if (specIn) this.form.fill(specIn);
    const read = this.form.read();
    if (typeof read === 'string') return this.say(read, true);
    // The ride's route as it is now: the sweep keeps riding it if the ride's route changes meanwhile.
    const rideRoad = sweepRouteIds(read.spec).includes(RIDE_ROUTE_ID) ? this.deps.rideRoad?.() : undefined;
    if (sweepRouteIds(read.spec).includes(RIDE_ROUTE_ID) && !rideRoad) return this.say(`The sweep cannot start: ${NO_RIDE_ROUTE}.`, true);
    let startSweep: StartSweep;
    try {
      startSweep = this.deps.startSweep ?? (await loadStartSweep());
    } catch (e) {
      return this.say(`The sweep cannot start: ${(e as Error).message}`, true);
    }
    this.spec = read.spec;
    this.outcomes = [];
    this.failures.hidden = true;
    this.failures.replaceChildren();
    this.exports.hidden = true;
    this.chart.setOutcomes([]);
    this.progress.max = read.points;
    this.progress.value = 0;
    this.run.disabled = true;
    this.cancel.disabled = false;
    this.say(`Starting ${read.points} runs…`);
    const t0 = performance.now();
    let handle: SweepHandle;
    try {
      handle = startSweep(read.spec, {
        ...(rideRoad ? { roads: { [RIDE_ROUTE_ID]: { road: rideRoad.road, route: rideRoad.route } } } : {}),
        onResult: (o) => {
          this.outcomes.push(o);
          this.streamed();
        },
        onProgress: (p) => this.showProgress(p),
      });
    } catch (e) {
      // A spec the planner refuses (the form checks first, but a share link or a caller may not): said, and the form usable again.
      this.run.disabled = false;
      this.cancel.disabled = true;
      return this.say(`The sweep cannot start: ${(e as Error).message}`, true);
    }
    this.handle = handle;
    let all: SweepOutcome[];
    try {
      all = await handle.done;
    } catch (e) {
      all = this.outcomes.slice();
      this.say(`The sweep stopped: ${(e as Error).message}`, true);
    }
    const cancelled = this.el.dataset.cancelled === 'true';
    this.handle = undefined;
    this.run.disabled = false;
    this.cancel.disabled = true;
    clearTimeout(this.streamTimer);
    this.streamTimer = 0;
    this.outcomes = all.slice().sort((a, b) => a.index - b.index);
    const failed = this.outcomes.filter((o) => !o.ok);
    const s = ((performance.now() - t0) / 1000).toFixed(1);
    if (!this.status.classList.contains('error')) {
      this.say(cancelled
        ? `Cancelled: ${this.outcomes.length} of ${read.points} runs had finished (${failed.length} failed); every worker stopped.`
        : `Done: ${read.points} runs in ${s} s, ${failed.length} failed.`);
    }
    delete this.el.dataset.cancelled;
    this.showFailures(failed);
    showCutoffNote(this.status, this.outcomes);
    this.chart.setOutcomes(this.outcomes, view);
    this.exports.hidden = this.outcomes.length === 0;
    this.el.dataset.state = cancelled ? 'cancelled' : 'done';
  }

  stop(): void {
    if (!this.handle) return;
    this.el.dataset.cancelled = 'true';
    this.handle.cancel();
    this.cancel.disabled = true;
  }

  private streamed(): void {
    const now = performance.now();
    if (now - this.lastRedraw >= STREAM_REDRAW_MS) {
      this.lastRedraw = now;
      this.chart.setOutcomes(this.outcomes.slice());
    } else if (!this.streamTimer) {
      this.streamTimer = window.setTimeout(() => {
        this.streamTimer = 0;
        if (this.handle) this.streamed();
      }, STREAM_REDRAW_MS);
    }
  }

  private showProgress(p: SweepProgress): void {
    this.progress.max = p.total;
    this.progress.value = p.done;
    const eta = p.eta_s === null ? '' : `, about ${seconds(p.eta_s)} left`;
    this.say(`${p.done} of ${p.total} runs${p.failed ? ` (${p.failed} failed)` : ''}, ${seconds(p.elapsed_s)}${eta}`);
  }

  private showFailures(failed: SweepOutcome[]): void {
    this.failures.hidden = failed.length === 0;
    if (!failed.length) return;
    const list = h('ul', { 'data-testid': 'explore-failure-list' });
    for (const o of failed.slice(0, MAX_FAILURES_LISTED)) {
      if (o.ok) continue;
      const inputs = Object.entries(o.inputs).map(([k, v]) => `${k} = ${v}`).join(', ');
      list.append(h('li', { text: `run #${o.index} (${inputs}): ${o.error}` }));
    }
    const more = failed.length > MAX_FAILURES_LISTED ? ` (the first ${MAX_FAILURES_LISTED} listed; the CSV has all)` : '';
    this.failures.replaceChildren(h('summary', { text: `${failed.length} failed run${failed.length === 1 ? '' : 's'}${more}` }), list);
    this.failures.open = true;
  }

  private async image(format: 'png' | 'svg'): Promise<void> {
    await this.chart.settled();
    await Plotly.downloadImage(this.chart.plot, { format, filename: `sweep-${this.chart.view?.chart ?? 'chart'}`, width: 1100, height: this.chart.plot.clientHeight || 500 });
  }

  shareState(): ExploreShare | undefined {
    return this.spec && this.chart.view ? { v: 1, spec: this.spec, view: this.chart.view } : undefined;
  }

  shareUrl(): string | undefined {
    const s = this.shareState();
    if (!s) return undefined;
    const url = new URL(location.href);
    url.hash = '';
    url.searchParams.set(SHARE_PARAM, encodeShareState(s));
    return url.toString();
  }

  private async share(): Promise<void> {
    // The link carries the spec, not the drawn or imported route it names: another page would ride its own.
    if (this.spec && sweepRouteIds(this.spec).includes(RIDE_ROUTE_ID)) {
      return this.say('This sweep rides the ride\'s drawn or imported route, which a link does not carry: export the route ("Route as GPX" in the Ride view) and the sweep (Data as JSON) instead.', true);
    }
    const url = this.shareUrl();
    if (!url) return;
    history.replaceState(null, '', url);
    await navigator.clipboard?.writeText(url).then(
      () => this.say('Share link copied: it re-runs this sweep and shows this chart.'),
      () => this.say(`Share link: ${url}`),
    );
  }

  /** The report's charts: the one shown, then lines, a range map and the gain where the sweep has them and they differ. */
  private async report(): Promise<void> {
    const view = this.chart.view!;
    const kinds: ExploreView[] = [view];
    const add = (v: ExploreView) => {
      if (!kinds.some((k) => k.chart === v.chart && k.metric === v.metric && k.x === v.x && k.y === v.y)) kinds.push(v);
    };
    add({ ...view, chart: 'lines' });
    if (view.y) add({ ...view, chart: 'heatmap', metric: 'distance_mi' });
    const gain = this.chart.figure({ ...view, chart: 'gain', metric: 'distance_mi' });
    if (gain && gain.data.length) add({ ...view, chart: 'gain', metric: 'distance_mi' });
    const figures = kinds.map((v) => this.chart.figure(v)!).filter((f) => f.data.length);
    const model = this.outcomes.find((o) => o.ok);
    const modelId = model?.ok ? model.summary.model : this.spec!.base.model ?? 'thesis';
    const failed = this.outcomes.filter((o) => !o.ok);
    this.say('Building the report…');
    const html = buildReportHtml(
      {
        title: `E-bike sweep: ${this.outcomes.length} runs`,
        kind: 'sweep',
        generated_at: new Date().toISOString(),
        model: await reportModel(modelId),
        inputs: specInputs(this.spec!),
        figures,
        tables: failed.length ? [{ title: 'Failed runs', header: ['run', 'inputs', 'reason'], rows: failed.map((o) => [String(o.index), JSON.stringify(o.inputs), o.ok ? '' : o.error]) }] : [],
        csv: outcomesToCsv(this.outcomes),
        json: outcomesToJson(this.spec!, this.outcomes),
        share_url: this.safeShareUrl(),
      },
      await plotlySource(),
    );
    downloadText('sweep-report.html', 'text/html', html);
    this.say(`Report saved (${(html.length / 1e6).toFixed(1)} MB, opens offline).`);
  }

  private safeShareUrl(): string | undefined {
    try {
      return this.shareUrl();
    } catch {
      return undefined;
    }
  }

  dispose(): void {
    this.handle?.cancel();
    clearTimeout(this.streamTimer);
    this.chart.dispose();
  }
}
