/**
 * Where the energy went: the plant's ledger as two stacked Plotly bars, sources (battery out,
 * pedal work, energy released by descending or slowing down) and sinks (Re loss, frictions,
 * rolling, climbing, speeding up, regenerated back into the battery). The bars agree in height
 * because the plant's ledger balances (src/sim/bondgraph/ledger.ts). On a road ride the bars are
 * the road model's terms (roadLedger.ts: drag, brakes, drivetrain, motor copper and iron,
 * controller, rectifier, converter, battery internal, rider and walking work), with the
 * regenerated energy as a third bar beside the balance. Redrawn at most 4 times a second.
 */
import { Plotly } from '../plotly.ts';
import { ledgerBars, type LedgerBars } from '../../sim/bondgraph/ledger.ts';
import type { RoadSettings } from '../../sim/bondgraph/roadGraph.ts';
import { roadLedgerBars } from '../../sim/bondgraph/roadLedger.ts';
import { fmt, h } from './dom.ts';
import { Throttle } from './throttle.ts';

const J_PER_WH = 3600;
const REDRAW_INTERVAL_MS = 250;
const COLORS: Record<string, string> = {
  battery_out_j: '#0b5cad',
  pedal_work_j: '#7c3aed',
  potential_released_j: '#0e7490',
  kinetic_released_j: '#65a30d',
  re_loss_j: '#c2410c',
  friction_rear_j: '#a16207',
  friction_front_hub_j: '#ca8a04',
  rolling_loss_j: '#78716c',
  potential_gained_j: '#0891b2',
  kinetic_gained_j: '#84cc16',
  battery_in_j: '#15803d',
  walking_work_j: '#db2777',
  drag_loss_j: '#475569',
  brake_loss_j: '#b91c1c',
  bearing_loss_j: '#a16207',
  drivetrain_loss_j: '#9333ea',
  motor_copper_loss_j: '#ea580c',
  motor_iron_loss_j: '#92400e',
  controller_loss_j: '#be123c',
  rectifier_loss_j: '#4d7c0f',
  converter_loss_j: '#0f766e',
  battery_internal_loss_j: '#1e3a8a',
  battery_rc_stored_j: '#60a5fa',
  regen_energy_j: '#16a34a',
};
const CATEGORIES = ['sources', 'sinks'];
const ROAD_CATEGORIES = ['sources', 'sinks', 'regenerated'];

export class LedgerChart {
  readonly el: HTMLElement;
  private readonly plot = h('div', { class: 'bg-ledger-plot', 'data-testid': 'bg-ledger-plot' });
  private readonly caption = h('p', { class: 'hint', 'data-testid': 'bg-ledger-caption' }, 'Waiting for the ride.');
  private latest: Float64Array | undefined;
  private road: RoadSettings | undefined;
  private drawn = false;
  /** Drawn at all only once init() has run (the panel first seen): until then a status or snapshot only
   * updates what the first draw shows. */
  private live = false;
  private readonly throttle = new Throttle(REDRAW_INTERVAL_MS, () => void (this.live && this.draw()));

  constructor() {
    this.el = h('div', { class: 'bg-ledger', 'data-testid': 'bg-ledger' }, h('h3', {}, 'Energy ledger: where the battery and pedal energy went'), this.plot, this.caption);
  }

  onSnapshot(outputs: Float64Array): void {
    this.latest = outputs;
    this.throttle.request();
  }

  /** Which model's ledger the outputs are (the ride's model_variant, from its status). */
  setRoad(road: RoadSettings | undefined): void {
    if (road === undefined && this.road === undefined) return;
    this.road = road;
    this.el.dataset.model = road ? 'road' : 'thesis';
    this.throttle.request();
  }

  /** The chart as it stands (empty before the first ride, so the panel's layout does not jump), and
   * from now on every update. */
  async init(): Promise<void> {
    this.live = true;
    if (!this.drawn) await this.draw();
  }

  private traces(bars: LedgerBars | undefined, regenerated_j: number | undefined): object[] {
    const parts = bars ? [...bars.sources.map((p) => ({ p, side: 0 })), ...bars.sinks.map((p) => ({ p, side: 1 }))] : [];
    if (regenerated_j !== undefined) parts.push({ p: { key: 'regen_energy_j', label: 'regenerated (part of charged in)', value_j: regenerated_j }, side: 2 });
    const x = regenerated_j !== undefined ? ROAD_CATEGORIES : CATEGORIES;
    return parts.map(({ p, side }) => ({
      type: 'bar',
      name: p.label,
      x,
      y: x.map((_, i) => (i === side ? p.value_j / J_PER_WH : 0)),
      marker: { color: COLORS[p.key] ?? '#888' },
      meta: p.key,
      hovertemplate: `${p.label}: %{y:.3f} Wh<extra></extra>`,
    }));
  }

  private async draw(): Promise<void> {
    const roadBars = this.latest && this.road ? roadLedgerBars(this.latest, this.road) : undefined;
    const bars = roadBars ?? (this.latest ? ledgerBars(this.latest) : undefined);
    const layout = {
      barmode: 'stack',
      margin: { l: 56, r: 10, t: 10, b: 10 },
      yaxis: { title: { text: 'energy (Wh)' }, rangemode: 'tozero' },
      xaxis: { type: 'category' },
      // Below the bars: the panel's column is narrow and eleven entries beside them squeeze the bars.
      legend: { orientation: 'h', y: -0.12, yanchor: 'top', traceorder: 'normal', font: { size: 11 } },
      height: this.road ? 640 : 460,
    };
    // The road ledger's 21 legend entries need the taller chart: the element must grow with it, or
    // the chart spills over the sections below and covers their headings.
    this.plot.style.height = `${layout.height}px`;
    await Plotly.react(this.plot, this.traces(bars, roadBars?.regenerated_j), layout, { displaylogo: false, responsive: true });
    this.drawn = true;
    if (bars) {
      this.el.dataset.sourcesJ = String(bars.sources_j);
      this.el.dataset.sinksJ = String(bars.sinks_j);
      this.el.dataset.parts = [...bars.sources, ...bars.sinks].map((p) => p.key).join(' ');
      const gap = Math.abs(bars.sources_j - bars.sinks_j) / Math.max(bars.sources_j, 1e-300);
      const regen = roadBars ? ` Regenerated into the battery: ${fmt(roadBars.regenerated_j / J_PER_WH, 4)} Wh (part of “charged into the battery”, so outside the balance).` : '';
      this.caption.textContent = `Sources ${fmt(bars.sources_j / J_PER_WH, 4)} Wh, sinks ${fmt(bars.sinks_j / J_PER_WH, 4)} Wh (relative difference ${gap.toExponential(1)}).${regen}`;
    }
  }
}
