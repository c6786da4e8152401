/**
 * Live bond values on the drawing: each bond of a graph the plant computes shows the plant's
 * e_k, f_k and e_k·f_k (in the graph's own half-arrow convention, src/sim/bondgraph/plantBonds.ts).
 * Thickness follows |power|, colour its sign against the half-arrow, and a chevron points the way
 * power actually flows, so regeneration visibly turns the battery–motor bonds around. Values are
 * also data attributes (data-effort, data-flow, data-power-w, data-sign) and a table.
 *
 * Before the ride's first step the plant's outputs are its algebra at rest (the thesis plant's stall
 * current V/Re through R:Re, 124.5 W), a state no ride has: like the readouts (src/ui/readouts.ts),
 * the overlay then shows "—" on each live bond until a snapshot with time > 0 arrives.
 */
import { DOMAIN_UNITS, liveBondValues, mappingDomain, type BondLive, type LiveMapping } from '../../sim/bondgraph/plantBonds.ts';
import { outputId } from '../../sim/plant.ts';
import { fmt, h, minus } from './dom.ts';
import type { BondGraphSvg } from './svgView.ts';
import { Throttle } from './throttle.ts';

/** Bonds are drawn 1.5 px thin at zero power and up to 7.5 px at the largest power shown, but never
 * scaled up from less than this, so a bike at rest does not show 1 mW as a fat bond. */
const MIN_FULL_SCALE_W = 20;
const MIN_WIDTH_PX = 1.5;
const EXTRA_WIDTH_PX = 6;
const TABLE_INTERVAL_MS = 250;

/** Whether a snapshot is a state the ride reached (time > 0), not the plant's algebra at rest. */
export function hasRideState(outputs: ArrayLike<number>): boolean {
  return outputs[outputId('time_s')] > 0;
}

export const NO_STATE = '—';

const short = (x: number) => minus(Math.abs(x) >= 100 ? x.toFixed(0) : Math.abs(x) >= 10 ? x.toFixed(1) : x.toFixed(2));

export class LiveOverlay {
  readonly status = h('p', { class: 'bg-live-status', 'data-testid': 'bg-live-status', 'data-live': 'false', 'aria-live': 'polite' });
  readonly table = h('table', { class: 'bg-live-table', 'data-testid': 'bg-live-table' });
  private mapping: LiveMapping | undefined;
  private latest: Float64Array | undefined;
  private frame = 0;
  private readonly tableThrottle = new Throttle(TABLE_INTERVAL_MS, () => this.paintTable());
  private values: BondLive[] = [];
  /** Whether the drawing carries live values to clear (clearing 1,000 bonds every frame for nothing costs). */
  private liveShown = false;

  constructor(private readonly svg: BondGraphSvg) {}

  /** A new drawing or graph; undefined mapping: the graph has errors. */
  setMapping(mapping: LiveMapping | undefined, why?: string): void {
    this.mapping = mapping;
    // Called after each new drawing, whose bonds carry no live values yet.
    this.liveShown = false;
    this.describe(why);
    this.paint();
    this.paintTable();
  }

  onSnapshot(outputs: Float64Array): void {
    this.latest = hasRideState(outputs) ? outputs : undefined;
    if (!this.frame) this.frame = requestAnimationFrame(() => this.paint());
  }

  private describe(why?: string): void {
    const m = this.mapping;
    this.status.dataset.live = String(!!m?.live);
    let text: string;
    if (!m || !m.live) {
      text = `Not live: this graph is not the running plant (${m ? m.reason : (why ?? 'it has errors')}).`;
    } else {
      const reversed = m.reversed.length
        ? ` Half-arrows drawn against the plant's on bond${m.reversed.length > 1 ? 's' : ''} ${m.reversed.join(', ')}: their values are shown in this graph's direction.`
        : '';
      text =
        `Live: ${m.source ? "each bond shows the road model's effort, flow and power e·f" : "bond k shows the plant's e_k, f_k and power e_k·f_k"} — blue along the half-arrow, orange against it; the chevron points the way power flows.${reversed}` +
        (this.latest ? '' : ' Waiting for the ride (Play or Step).');
    }
    // Rewritten only on change: the paragraph is aria-live and paint() runs every frame.
    if (this.status.textContent !== text) this.status.textContent = text;
  }

  private paint(): void {
    this.frame = 0;
    const m = this.mapping;
    const live = m?.live && this.latest;
    this.values = live ? liveBondValues(m, this.latest!) : [];
    // The running plant's graph before the ride has state: every bond it computes says "—".
    const waiting = m?.live ? m.signs : undefined;
    if (!live && !waiting && !this.liveShown) {
      this.tableThrottle.request();
      return;
    }
    this.liveShown = !!live || !!waiting;
    if (live) this.status.dataset.timeS = String(this.latest![outputId('time_s')]);
    const byBond = new Map(this.values.map((v) => [v.bond, v]));
    const full_w = Math.max(MIN_FULL_SCALE_W, ...this.values.map((v) => Math.abs(v.power_w)));
    for (const [k, d] of this.svg.bonds) {
      const v = byBond.get(k);
      const g = d.group;
      if (!v) {
        for (const a of ['data-effort', 'data-flow', 'data-power-w', 'data-sign']) g.removeAttribute(a);
        g.classList.remove('bg-pos', 'bg-neg', 'bg-zero');
        d.line.style.strokeWidth = '';
        const none = !live && waiting?.has(k);
        d.value.textContent = none ? NO_STATE : '';
        if (none) d.title.textContent = `bond ${k}: ${d.bond.from} → ${d.bond.to}; no ride yet (press Play, Step or To the end)`;
        d.arrow.setAttribute('d', '');
        continue;
      }
      g.setAttribute('data-effort', String(v.effort));
      g.setAttribute('data-flow', String(v.flow));
      g.setAttribute('data-power-w', String(v.power_w));
      g.setAttribute('data-sign', String(v.sign));
      g.classList.toggle('bg-pos', v.sign > 0);
      g.classList.toggle('bg-neg', v.sign < 0);
      g.classList.toggle('bg-zero', v.sign === 0);
      const width_px = MIN_WIDTH_PX + EXTRA_WIDTH_PX * Math.sqrt(Math.abs(v.power_w) / full_w);
      d.line.style.strokeWidth = `${width_px.toFixed(2)}px`;
      d.value.textContent = `${short(v.power_w)} W`;
      d.arrow.setAttribute('d', v.sign === 0 ? '' : chevron(d.geometry.mid, d.geometry.dir, d.geometry.normal, v.sign, 4 + width_px / 2));
      d.title.textContent = `bond ${k}: ${d.bond.from} → ${d.bond.to}; e = ${fmt(v.effort, 4)}, f = ${fmt(v.flow, 4)}, e·f = ${fmt(v.power_w, 4)} W`;
    }
    if (m?.live) this.describe();
    // The table shows what was just drawn; throttled, with a last call, so it ends on the final values.
    this.tableThrottle.request();
  }

  private paintTable(): void {
    const unit = (k: number) => {
      const d = mappingDomain(this.mapping, k);
      return d ? DOMAIN_UNITS[d] : undefined;
    };
    const head = h('tr', {}, h('th', {}, 'bond'), h('th', {}, 'effort e'), h('th', {}, 'flow f'), h('th', {}, 'power e·f'));
    const m = this.mapping;
    const waiting = m?.live && !this.values.length ? [...m.signs.keys()].sort((a, b) => a - b) : [];
    this.table.replaceChildren(
      h('caption', {}, this.values.length ? 'Live bond values' : m?.live ? 'Live bond values: no ride yet (press Play, Step or To the end)' : 'Live bond values: none (not the running plant)'),
      head,
      ...waiting.map((k) => h('tr', { 'data-bond': k, 'data-state': 'none' }, h('td', {}, String(k)), h('td', {}, NO_STATE), h('td', {}, NO_STATE), h('td', {}, NO_STATE))),
      ...this.values.map((v) =>
        h(
          'tr',
          { 'data-bond': v.bond },
          h('td', {}, String(v.bond)),
          h('td', {}, `${minus(fmt(v.effort, 4))} ${unit(v.bond)?.effort ?? ''}`),
          h('td', {}, `${minus(fmt(v.flow, 4))} ${unit(v.bond)?.flow ?? ''}`),
          h('td', { class: v.sign < 0 ? 'bg-neg-text' : '' }, `${minus(fmt(v.power_w, 4))} W`),
        ),
      ),
    );
  }
}

/** A filled triangle at `mid` pointing along ±dir, wider than the line it sits on (half-size r). */
function chevron(mid: { x: number; y: number }, dir: { x: number; y: number }, normal: { x: number; y: number }, sign: number, r: number): string {
  const d = { x: dir.x * sign, y: dir.y * sign };
  const tip = { x: mid.x + d.x * r * 1.2, y: mid.y + d.y * r * 1.2 };
  const a = { x: mid.x - d.x * r + normal.x * r, y: mid.y - d.y * r + normal.y * r };
  const b = { x: mid.x - d.x * r - normal.x * r, y: mid.y - d.y * r - normal.y * r };
  const p = (q: { x: number; y: number }) => `${q.x.toFixed(1)} ${q.y.toFixed(1)}`;
  return `M${p(tip)} L${p(a)} L${p(b)} Z`;
}
