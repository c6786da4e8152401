/**
 * Scenario sets in the page: pick a set, tick up to four of its runs, compare them (overlaid
 * speed, voltage and current; the difference table against the first), export and import sets
 * as versioned JSON, and add a sweep's picked point to a set of one's own. An import is all or
 * nothing: a corrupt file, one of another kind or from a newer version gives a message naming
 * the problem and leaves every set as it was.
 */
import { cellText, diffTable, METRICS } from '../../sim/scenarioSets/diffTable.ts';
import { MAX_COMPARED_RUNS, MAX_FILE_BYTES, MAX_RUNS_PER_SET, mergeSets, parseScenarioSets, serializeScenarioSets, type ScenarioRun, type ScenarioSet } from '../../sim/scenarioSets/schema.ts';
import type { Figure } from '../../sim/report/figures.ts';
import type { SweepMetrics, SweepOutcome } from '../../sim/sweep/types.ts';
import { h } from '../board/dom.ts';
import { downloadText } from '../dom.ts';
import { Plotly, PLOT_CONFIG } from '../plotly.ts';
import { SetStore } from './setStore.ts';

/** A ridden run: the sweep engine's outcome for it and, for the overlay, its series. */
export interface RiddenRun {
  run: ScenarioRun;
  outcome: SweepOutcome;
  series?: { time_s: Float64Array; speed_mps: Float64Array; voltage_v: Float64Array; current_a: Float64Array };
}

export type RideRuns = (runs: ScenarioRun[]) => Promise<RiddenRun[]>;

const MY_SET = 'My runs';
const PALETTE = ['#0b5cad', '#c2410c', '#15803d', '#7c3aed'];
const MPS_TO_MPH = 1 / 0.44704;

export function runText(r: ScenarioRun): string {
  const parts = [r.scenario ? `scenario ${r.scenario}` : `route ${r.route}`];
  if (r.model) parts.push(`model ${r.model}`);
  if (r.preset) parts.push(`preset ${r.preset}`);
  if (r.strategy) parts.push(`strategy ${r.strategy}`);
  for (const [k, v] of Object.entries(r.settings ?? {})) parts.push(`${k} = ${v}`);
  return parts.join(', ');
}

/** The overlay: speed, battery voltage and current against time, one colour per run. */
export function compareFigure(ridden: readonly RiddenRun[]): Figure {
  const data: object[] = [];
  const rows = [
    { key: 'speed_mps', label: 'speed (mph)', f: (x: number) => x * MPS_TO_MPH },
    { key: 'voltage_v', label: 'battery (V)', f: (x: number) => x },
    { key: 'current_a', label: 'current (A)', f: (x: number) => x },
  ] as const;
  ridden.forEach((r, k) => {
    if (!r.series) return;
    const t = Array.from(r.series.time_s, (s) => s / 60);
    rows.forEach((row, j) => {
      data.push({
        type: 'scatter', mode: 'lines', name: r.run.label, legendgroup: String(k), showlegend: j === 0,
        x: t, y: Array.from(r.series![row.key], row.f), xaxis: 'x', yaxis: j === 0 ? 'y' : `y${j + 1}`,
        line: { color: PALETTE[k % PALETTE.length], dash: k === 0 ? 'solid' : ['dash', 'dot', 'dashdot'][(k - 1) % 3] },
        hovertemplate: `${r.run.label}: %{y:.4g} ${row.label}<extra></extra>`,
      });
    });
  });
  const layout: Record<string, unknown> = { height: 560, margin: { l: 65, r: 20, t: 30, b: 45 }, xaxis: { title: { text: 'time (min)' }, anchor: 'y3' }, legend: { orientation: 'h', y: -0.12 }, hovermode: 'x' };
  rows.forEach((row, j) => (layout[j === 0 ? 'yaxis' : `yaxis${j + 1}`] = { title: { text: row.label }, domain: [1 - (j + 1) / 3 + 0.03, 1 - j / 3] }));
  return { title: 'Speed, battery voltage and current against time', data, layout };
}

export class SetsView {
  readonly el: HTMLElement;
  private readonly store: SetStore;
  private readonly select = h('select', { 'data-testid': 'sets-select', 'aria-label': 'scenario set' });
  private readonly description = h('p', { class: 'hint' });
  private readonly runs = h('ul', { class: 'sets-runs', 'data-testid': 'sets-runs' });
  readonly message = h('p', { class: 'hint', role: 'alert', 'data-testid': 'sets-message' });
  private readonly compareBtn = h('button', { type: 'button', 'data-testid': 'sets-compare', text: 'Compare ticked runs' });
  private readonly importInput = h('input', { type: 'file', accept: '.json,application/json', 'data-testid': 'sets-import' });
  private readonly deleteBtn = h('button', { type: 'button', class: 'secondary', 'data-testid': 'sets-delete', text: 'Delete this set' });
  readonly table = h('table', { class: 'sets-table', 'data-testid': 'sets-diff' });
  readonly plot = h('div', { class: 'explore-plot', 'data-testid': 'sets-plot' });
  private readonly reportBtn = h('button', { type: 'button', class: 'secondary', 'data-testid': 'sets-report', text: 'HTML report of this comparison', hidden: true });
  private compared: RiddenRun[] = [];

  constructor(private readonly deps: { ride: RideRuns; report(ridden: RiddenRun[], figure: Figure, rows: string[][], header: string[]): Promise<void> }) {
    this.store = new SetStore();
    if (this.store.note) this.say(this.store.note, true);
    const exportAll = h('button', { type: 'button', class: 'secondary', 'data-testid': 'sets-export-all', text: 'Export my sets' });
    const exportOne = h('button', { type: 'button', class: 'secondary', 'data-testid': 'sets-export', text: 'Export this set' });
    exportAll.addEventListener('click', () => downloadText('scenario-sets.json', 'application/json', serializeScenarioSets(this.store.user)));
    exportOne.addEventListener('click', () => {
      const s = this.current();
      if (s) downloadText(`${s.name.replace(/[^\w.-]+/g, '-').slice(0, 60)}.json`, 'application/json', serializeScenarioSets([s]));
    });
    this.importInput.addEventListener('change', () => {
      const f = this.importInput.files?.[0];
      this.importInput.value = '';
      if (f) void this.importFile(f);
    });
    this.deleteBtn.addEventListener('click', () => this.deleteCurrent());
    this.select.addEventListener('change', () => this.showSet());
    this.compareBtn.addEventListener('click', () => void this.compare());
    this.reportBtn.addEventListener('click', () => void this.report());
    this.el = h(
      'div',
      { class: 'explore-sets' },
      h('div', { class: 'explore-view' }, h('label', {}, 'Set', this.select), h('label', { class: 'file' }, 'Import sets (JSON)', this.importInput)),
      this.description,
      this.runs,
      h('div', { class: 'export-buttons' }, this.compareBtn, exportOne, exportAll, this.deleteBtn, this.reportBtn),
      this.message,
      this.table,
      this.plot,
    );
    this.fillSelect();
  }

  private say(text: string, error = false): void {
    this.message.textContent = text;
    this.message.classList.toggle('error', error);
  }

  private fillSelect(keep = this.select.value): void {
    this.select.replaceChildren(...this.store.all().map((s) => new Option(this.store.isBuiltIn(s.name) ? `${s.name} (built in)` : s.name, s.name)));
    if (this.store.all().some((s) => s.name === keep)) this.select.value = keep;
    this.showSet();
  }

  private current(): ScenarioSet | undefined {
    return this.store.all().find((s) => s.name === this.select.value);
  }

  /** The names of the sets the page holds (the tests read it to see that nothing changed). */
  names(): string[] {
    return this.store.all().map((s) => s.name);
  }

  private showSet(): void {
    const s = this.current();
    this.description.textContent = s?.description ?? '';
    this.deleteBtn.disabled = !s || this.store.isBuiltIn(s.name);
    this.runs.replaceChildren(
      ...(s?.runs ?? []).map((r, k) => {
        const box = h('input', { type: 'checkbox', 'data-run': k, checked: k < MAX_COMPARED_RUNS });
        box.addEventListener('change', () => this.limitTicks());
        return h('li', {}, h('label', { class: 'inline' }, box, h('strong', { text: r.label }), h('span', { class: 'hint', text: runText(r) })));
      }),
    );
    this.limitTicks();
  }

  private ticked(): number[] {
    return [...this.runs.querySelectorAll<HTMLInputElement>('input[data-run]')].filter((b) => b.checked).map((b) => Number(b.dataset.run));
  }

  private limitTicks(): void {
    const n = this.ticked().length;
    for (const b of this.runs.querySelectorAll<HTMLInputElement>('input[data-run]')) b.disabled = !b.checked && n >= MAX_COMPARED_RUNS;
    this.compareBtn.disabled = n === 0;
  }

  async importFile(f: File): Promise<void> {
    if (f.size > MAX_FILE_BYTES) return this.say(`${f.name}: ${f.size} bytes; a scenario-set file is at most ${MAX_FILE_BYTES}. Nothing was imported.`, true);
    let sets: ScenarioSet[];
    try {
      sets = parseScenarioSets(await f.text());
    } catch (e) {
      return this.say(`${f.name} was not imported: ${(e as Error).message}`, true);
    }
    const before = new Set(this.store.all().map((s) => s.name));
    // Merged after the built-in sets too, so an imported copy of one is renamed, not mistaken for it.
    const user = mergeSets(this.store.all(), sets).slice(this.store.builtIn.length);
    this.store.replaceUser(user);
    const added = user.filter((s) => !before.has(s.name));
    this.fillSelect(added[0]?.name);
    this.say(`Imported ${added.length} set${added.length === 1 ? '' : 's'} from ${f.name}: ${added.map((s) => s.name).join(', ')}.`);
  }

  private deleteCurrent(): void {
    const s = this.current();
    if (!s || this.store.isBuiltIn(s.name)) return;
    this.store.replaceUser(this.store.user.filter((x) => x !== s));
    this.fillSelect();
    this.say(`Deleted "${s.name}" (export first to keep a copy).`);
  }

  /** A sweep's point, as a run of the user's own set. */
  addRun(run: ScenarioRun): void {
    const mine = this.store.user.find((s) => s.name === MY_SET);
    if (mine && mine.runs.length >= MAX_RUNS_PER_SET) return this.say(`"${MY_SET}" already has ${MAX_RUNS_PER_SET} runs; delete or export it first.`, true);
    const next = mine ? { ...mine, runs: [...mine.runs, run] } : { name: MY_SET, description: 'Runs picked from sweeps.', runs: [run] };
    this.store.replaceUser(mine ? this.store.user.map((s) => (s === mine ? next : s)) : [...this.store.user, next]);
    this.fillSelect(MY_SET);
    this.say(`Added "${run.label}" to "${MY_SET}".`);
  }

  async compare(): Promise<void> {
    const s = this.current();
    if (!s) return;
    const runs = this.ticked().map((k) => s.runs[k]);
    this.compareBtn.disabled = true;
    this.say(`Riding ${runs.length} run${runs.length === 1 ? '' : 's'}…`);
    try {
      this.compared = await this.deps.ride(runs);
    } catch (e) {
      this.say(`The comparison could not be ridden: ${(e as Error).message}`, true);
      return;
    } finally {
      this.limitTicks();
    }
    const failed = this.compared.filter((r) => !r.outcome.ok);
    const okRuns = this.compared.filter((r): r is RiddenRun & { outcome: { ok: true; metrics: SweepMetrics } } => r.outcome.ok);
    const { header, rows } = this.tableRows(okRuns);
    this.table.replaceChildren(
      h('tr', {}, ...header.map((c) => h('th', { text: c }))),
      ...rows.map((r) => h('tr', {}, h('th', { text: r[0] }), ...r.slice(1).map((c) => h('td', { text: c })))),
    );
    const f = compareFigure(okRuns);
    await Plotly.react(this.plot, f.data, f.layout, PLOT_CONFIG);
    this.reportBtn.hidden = okRuns.length === 0;
    const near = METRICS.map((m) => `${m.label} ${m.nearZero} ${m.unit}`).join(', ');
    this.say(
      (failed.length ? `${failed.length} run(s) failed: ${failed.map((r) => `${r.run.label}: ${r.outcome.ok ? '' : r.outcome.error}`).join('; ')}. ` : '') +
        `Differences are against "${okRuns[0]?.run.label ?? '—'}"; against a baseline below ${near} only the difference is shown, as a percentage of it would mean nothing.`,
      failed.length > 0,
    );
  }

  private tableRows(okRuns: { run: ScenarioRun; outcome: { metrics: SweepMetrics } }[]): { header: string[]; rows: string[][] } {
    const rows = diffTable(okRuns.map((r) => ({ label: r.run.label, metrics: r.outcome.metrics })));
    return {
      header: ['', ...okRuns.map((r, k) => (k === 0 ? `${r.run.label} (baseline)` : r.run.label))],
      rows: [
        ['inputs', ...okRuns.map((r) => runText(r.run))],
        ...rows.map((row) => [`${row.metric.label} (${row.metric.unit})`, ...row.cells.map((c) => cellText(c, row.metric))]),
        ['ended by', ...okRuns.map((r) => r.outcome.metrics.stop_reason)],
      ],
    };
  }

  private async report(): Promise<void> {
    const okRuns = this.compared.filter((r) => r.outcome.ok) as (RiddenRun & { outcome: { ok: true; metrics: SweepMetrics } })[];
    const { header, rows } = this.tableRows(okRuns);
    await this.deps.report(this.compared, compareFigure(okRuns), rows, header);
  }

  dispose(): void {
    Plotly.purge(this.plot);
  }
}
