/**
 * Where the energy went: the plant's ledger as two stacked Plotly bars, sources (battery out,
 * pedal work, energy released by descending or slowing down) and sinks (Re loss, frictions,
 * rolling, climbing, speeding up, regenerated back into the battery). The bars agree in height
 * because the plant's ledger balances (src/sim/bondgraph/ledger.ts). Redrawn at most 4 times a
 * second during a ride.
 */
import Plotly from 'plotly.js-basic-dist-min';
import { ledgerBars, type LedgerBars } from '../../sim/bondgraph/ledger.ts';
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
};
const CATEGORIES = ['sources', 'sinks'];

export class LedgerChart {
  readonly el: HTMLElement;
  private readonly plot = h('div', { class: 'bg-ledger-plot', 'data-testid': 'bg-ledger-plot' });
  private readonly caption = h('p', { class: 'hint', 'data-testid': 'bg-ledger-caption' }, 'Waiting for the ride.');
  private latest: Float64Array | undefined;
  private drawn = false;
  private readonly throttle = new Throttle(REDRAW_INTERVAL_MS, () => void this.draw());

  constructor() {
    this.el = h('div', { class: 'bg-ledger', 'data-testid': 'bg-ledger' }, h('h3', {}, 'Energy ledger: where the battery and pedal energy went'), this.plot, this.caption);
  }

  onSnapshot(outputs: Float64Array): void {
    this.latest = outputs;
    this.throttle.request();
  }

  /** An empty chart before the first ride, so the panel's layout does not jump. */
  async init(): Promise<void> {
    if (!this.drawn) await this.draw();
  }

  private traces(bars: LedgerBars | undefined): object[] {
    const parts = bars ? [...bars.sources.map((p) => ({ p, side: 0 })), ...bars.sinks.map((p) => ({ p, side: 1 }))] : [];
    return parts.map(({ p, side }) => ({
      type: 'bar',
      name: p.label,
      x: CATEGORIES,
      y: side === 0 ? [p.value_j / J_PER_WH, 0] : [0, p.value_j / J_PER_WH],
      marker: { color: COLORS[p.key] ?? '#888' },
      meta: p.key,
      hovertemplate: `${p.label}: %{y:.3f} Wh<extra></extra>`,
    }));
  }

  private async draw(): Promise<void> {
    const bars = this.latest ? ledgerBars(this.latest) : undefined;
    const layout = {
      barmode: 'stack',
      margin: { l: 56, r: 10, t: 10, b: 10 },
      yaxis: { title: { text: 'energy (Wh)' }, rangemode: 'tozero' },
      xaxis: { type: 'category' },
      // Below the bars: the panel's column is narrow and eleven entries beside them squeeze the bars.
      legend: { orientation: 'h', y: -0.12, yanchor: 'top', traceorder: 'normal', font: { size: 11 } },
      height: 460,
    };
    await Plotly.react(this.plot, this.traces(bars), layout, { displaylogo: false, responsive: true });
    this.drawn = true;
    if (bars) {
      this.el.dataset.sourcesJ = String(bars.sources_j);
      this.el.dataset.sinksJ = String(bars.sinks_j);
      const gap = Math.abs(bars.sources_j - bars.sinks_j) / Math.max(bars.sources_j, 1e-300);
      this.caption.textContent = `Sources ${fmt(bars.sources_j / J_PER_WH, 4)} Wh, sinks ${fmt(bars.sinks_j / J_PER_WH, 4)} Wh (relative difference ${gap.toExponential(1)}).`;
    }
  }
}
