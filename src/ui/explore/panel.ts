/**
 * The Explore view: what-if sweeps on the worker pool with their charts and exports, the
 * performance curves, and scenario sets. It follows the views' contract (issue 12):
 * mountExplorePanel(element, context) → dispose, and after dispose nothing is subscribed,
 * no worker runs and no timer is left. Idle, it does nothing: Plotly loads with the first
 * chart, the pool's workers start with the first sweep and the ride worker with the first
 * comparison; the only standing work is copying the ride's rows for the curves (≤ 1 a second).
 */
import type { SnapshotEvent } from '../../sim/schedulerProtocol.ts';
import type { ExploreView, Figure } from '../../sim/report/figures.ts';
import { outcomesToCsv } from '../../sim/report/csv.ts';
import { buildReportHtml } from '../../sim/report/reportHtml.ts';
import { decodeShareState, SHARE_PARAM } from '../../sim/report/shareState.ts';
import type { StartSweep, SweepOutcome } from '../../sim/sweep/types.ts';
import { h } from '../board/dom.ts';
import { downloadText } from '../dom.ts';
import type { DashboardState } from '../dashboardState.ts';
import { CurvesView } from './curvesView.ts';
import { dashboardStateOf } from './openRun.ts';
import { plotlySource } from '../plotly.ts';
import { reportModel } from './reportInputs.ts';
import { RideTraces } from './rideTraces.ts';
import { RunRider } from './rideRuns.ts';
import { runText, SetsView, type RiddenRun } from './setsView.ts';
import { SweepSection } from './sweepSection.ts';
import { RIDE_ROUTE_ID, type RideSweepRoad } from './rideRoute.ts';
import './explore.css';

export interface ExploreContext {
  /** The ride's snapshots (issue 12: the context's bus instance). */
  bus: { observeSnapshots(fn: (snap: SnapshotEvent) => void): () => void };
  /** The ride's drawn or imported route as a sweep road, if it has one (rideRoute.ts). */
  rideRoad?: () => RideSweepRoad | undefined;
  /** The dashboard, for "open in the ride". */
  dashboard?: { state(): DashboardState; open(next: DashboardState, notes: string[]): void };
  /** The dashboard's "Keep run for compare" button: the curves keep the same run. */
  keepButton?: HTMLElement;
  /** The sweep engine's startSweep (default: its browser pool). */
  startSweep?: StartSweep;
}

export function mountExplorePanel(el: HTMLElement, ctx: ExploreContext): () => void {
  const traces = new RideTraces();
  const unsubscribe = ctx.bus.observeSnapshots((s) => traces.add(s));
  const onKeep = () => traces.keep();
  ctx.keepButton?.addEventListener('click', onKeep);
  const rider = new RunRider();

  let sets: SetsView;
  const sweep = new SweepSection({
    startSweep: ctx.startSweep,
    ...(ctx.rideRoad ? { rideRoad: ctx.rideRoad } : {}),
    open: (o) => openRun(o),
    addToSet: (o) => {
      const spec = sweep.shareState()?.spec;
      // A set names its routes by id and rides them from the library: the ride's own route is not one.
      if (spec && [spec.base.route, o.inputs.route].includes(RIDE_ROUTE_ID)) {
        sweep.status.textContent = 'A run on the ride\'s drawn or imported route cannot go in a scenario set: sets ride library routes and thesis scenarios.';
        return;
      }
      const base = spec?.base ?? {};
      const settings = { ...(base.settings ?? {}) };
      const run: Record<string, unknown> = { ...base, label: Object.entries(o.inputs).map(([k, v]) => `${k} ${v}`).join(', ').slice(0, 120) || `run #${o.index}` };
      for (const [k, v] of Object.entries(o.inputs)) {
        if (['scenario', 'route', 'model', 'preset', 'strategy'].includes(k)) run[k] = v;
        else if (k === 'drive_mode' && typeof v === 'string') settings.drive_mode = ['battery', 'regen', 'manual', 'open'].indexOf(v);
        else if (typeof v === 'number') settings[k] = v;
      }
      if (run.scenario && run.route) delete run[base.scenario ? 'route' : 'scenario'];
      sets.addRun({ ...run, settings, ...(spec?.rules ? { rules: spec.rules } : {}) } as never);
    },
  });
  sets = new SetsView({ ride: rider.ride, report: (ridden, figure, rows, header) => comparisonReport(ridden, figure, rows, header) });

  function openRun(o: SweepOutcome): void {
    if (!o.ok) return;
    if (!ctx.dashboard) return void (sweep.status.textContent = 'This page has no ride view to open the run in.');
    const strategy = (o.inputs.strategy as string | undefined) ?? sweep.shareState()?.spec.base.strategy;
    const { state, notes } = dashboardStateOf(o.summary, ctx.dashboard.state(), strategy);
    ctx.dashboard.open(state, notes);
    sweep.status.textContent = `Run #${o.index} opened in the ride${notes.length ? ` (${notes.join('; ')})` : ''}.`;
  }

  async function comparisonReport(ridden: RiddenRun[], figure: Figure, rows: string[][], header: string[]): Promise<void> {
    const first = ridden.find((r) => r.outcome.ok);
    const outcomes = ridden.map((r, k) => ({ ...r.outcome, index: k, inputs: { label: r.run.label } }));
    const html = buildReportHtml(
      {
        title: `E-bike comparison: ${ridden.map((r) => r.run.label).join(' / ')}`,
        kind: 'comparison',
        generated_at: new Date().toISOString(),
        model: await reportModel(first?.outcome.ok ? first.outcome.summary.model : 'thesis'),
        inputs: ridden.map((r) => ({
          section: r.run.label,
          rows: [['run', runText(r.run)] as [string, string], ...Object.entries(r.outcome.ok ? r.outcome.summary.settings ?? {} : {}).map(([k, v]) => [k, String(v)] as [string, string])],
        })),
        figures: [figure],
        tables: [{ title: 'Differences against the first run', header, rows, note: 'Against a baseline below each metric\'s stated threshold only the difference is shown (docs/explorer.md).' }],
        csv: outcomesToCsv(outcomes),
        json: `${JSON.stringify({ format: 'ebike-comparison', version: 1, runs: ridden.map((r) => ({ run: r.run, outcome: r.outcome })) }, null, 1)}\n`,
      },
      await plotlySource(),
    );
    downloadText('comparison-report.html', 'text/html', html);
  }

  const section = (title: string, body: HTMLElement, open: boolean, id: string) => h('details', { class: 'explore-section', open, 'data-testid': id }, h('summary', { text: title }), body);
  const curves = new CurvesView(traces);
  const curvesSection = section('Performance curves', curves.el, false, 'explore-curves');
  curvesSection.addEventListener('toggle', () => curves.setActive((curvesSection as HTMLDetailsElement).open));
  el.replaceChildren(
    h('h2', { text: 'Explore: what-if sweeps, performance curves and scenario sets' }),
    h('p', { class: 'hint', text: 'Sweep any setting over a grid or a sample on a pool of workers; hover a point for its inputs, click it to pick it and open that run in the ride. Compare scenario sets side by side. Reports open offline.' }),
    section('Sweeps', sweep.el, true, 'explore-sweeps'),
    curvesSection,
    section('Scenario sets', sets.el, false, 'explore-sets'),
  );

  // A share link: check it, fill the form, re-run the sweep and show its view; a bad one is said and changes nothing.
  const shared = new URLSearchParams(location.search).get(SHARE_PARAM);
  if (shared !== null) {
    try {
      const s = decodeShareState(shared);
      void sweep.start(s.spec, s.view as ExploreView);
      el.scrollIntoView?.();
    } catch (e) {
      sweep.status.textContent = `The share link was not used: ${(e as Error).message}.`;
      sweep.status.classList.add('error');
    }
  }

  return () => {
    unsubscribe();
    ctx.keepButton?.removeEventListener('click', onKeep);
    sweep.dispose();
    curves.dispose();
    sets.dispose();
    rider.dispose();
    el.replaceChildren();
  };
}
