/**
 * Performance curves in the page (src/sim/perfCurves.ts, the road model's own right-hand side
 * at each speed): battery power beside the load's power, motor thrust beside the load line,
 * system and motor efficiency, and battery current, against speed, for up to four set-ups
 * (preset, grade, throttle, wind, settings), each with its steady speed marked; the
 * dashboard's ride (this run and the kept one) drawn on top as operating points.
 *
 * Work happens only while the section is open: the wasm loads when it is first opened, the
 * curves are computed when a set-up changes (4 × 120 points, a few ms), and the ride's points
 * are redrawn at most once a second, only when the ride has new rows.
 */
import { MAX_SETUPS, operatingPoints, perfCurveSets, type PerfCurves, type PerfSetup } from '../../sim/perfCurves.ts';
import { PRESETS, type PresetId } from '../../sim/presets.ts';
import { SETTINGS } from '../../sim/plantLayout.generated.ts';
import type { Series, Settings } from '../../sim/plant.ts';
import type { Figure } from '../../sim/report/figures.ts';
import { loadEbikeBrowser } from '../../sim/wasm/loadBrowser.ts';
import type { EbikeCore } from '../../sim/wasm/ebikeCore.ts';
import { h } from '../board/dom.ts';
import { Plotly, PLOT_CONFIG } from '../plotly.ts';
import { TRACE_COLUMNS, type RideTrace, type RideTraces } from './rideTraces.ts';

const MPH = 0.44704;
const PALETTE = ['#0b5cad', '#c2410c', '#15803d', '#7c3aed'];
const RIDE_COLORS = { current: 'rgba(30, 41, 59, 0.45)', kept: 'rgba(190, 18, 60, 0.45)' };
const RIDE_REFRESH_MS = 1000;
/** The curves' speed axis ends between these (mph). */
const MIN_VMAX_MPH = 5;
const MAX_VMAX_MPH = 80;
/** A number field's value; an emptied one is NaN, not Number('')'s 0 (an emptied grade read as flat). */
const fieldNumber = (el: HTMLInputElement): number => (el.value.trim() === '' ? NaN : Number(el.value));
const shown = (el: HTMLInputElement): string => (el.value.trim() === '' ? '(empty)' : el.value);

/** Ride points drawn at most (every n-th row beyond): Plotly stays quick with a few thousand markers. */
export const MAX_RIDE_POINTS = 3000;
const ROAD_SETTINGS = new Map(SETTINGS.filter((s) => (s.models & 4) !== 0).map((s) => [s.name, s]));

interface SetupRow {
  el: HTMLElement;
  label: HTMLInputElement;
  preset: HTMLSelectElement;
  grade: HTMLInputElement;
  throttle: HTMLInputElement;
  wind: HTMLInputElement;
  settings: HTMLInputElement;
}

/** "rider_mass_kg = 90, gear_ratio = 2": road-model settings by name, each in its range. */
export function parseSettingsText(text: string): Settings | string {
  const out: Settings = {};
  for (const part of text.split(',').map((p) => p.trim()).filter(Boolean)) {
    const m = /^([a-z_][a-z0-9_]*)\s*=\s*(\S+)$/i.exec(part);
    if (!m) return `"${part}" is not name = number`;
    const row = ROAD_SETTINGS.get(m[1] as never);
    if (!row) return `${m[1]}: not a setting of the road model`;
    const v = Number(m[2]);
    if (!Number.isFinite(v) || v < row.min || v > row.max) return `${m[1]}: ${m[2]} is outside ${row.min} to ${row.max} ${row.unit}`;
    (out as Record<string, number>)[m[1]] = v;
  }
  return out;
}

export class CurvesView {
  readonly el: HTMLElement;
  readonly plot = h('div', { class: 'explore-plot', 'data-testid': 'curves-plot' });
  readonly message = h('p', { class: 'hint', role: 'status', 'data-testid': 'curves-message' });
  private readonly rowsEl = h('div', { class: 'curves-setups', 'data-testid': 'curves-setups' });
  private readonly vmax = h('input', { type: 'number', min: MIN_VMAX_MPH, max: MAX_VMAX_MPH, step: 1, value: 30, 'data-testid': 'curves-vmax' });
  private readonly rideOn = h('input', { type: 'checkbox', checked: true, 'data-testid': 'curves-ride' });
  private readonly add = h('button', { type: 'button', class: 'secondary', 'data-testid': 'curves-add', text: '+ set-up' });
  private readonly rows: SetupRow[] = [];
  private core: Promise<EbikeCore> | undefined;
  private curves: PerfCurves[] = [];
  private timer = 0;
  private drawnVersion = -1;
  private active = false;
  private disposed = false;

  constructor(private readonly traces: RideTraces) {
    this.add.addEventListener('click', () => {
      this.addRow({ label: `set-up ${this.rows.length + 1}`, preset: 'prototype', grade: 0.03, throttle: 1 });
      void this.compute();
    });
    this.vmax.addEventListener('change', () => void this.compute());
    this.rideOn.addEventListener('change', () => void this.draw());
    this.el = h(
      'div',
      { class: 'explore-curves' },
      h('p', { class: 'hint', text: 'Road model. Each curve point is the simulation\'s own right-hand side at that speed, from the set-up\'s start state. The load line is drag + rolling + grade + bearings; the marked point is the steady speed where the drive as set meets it.' }),
      this.rowsEl,
      h('div', { class: 'explore-view' }, this.add, h('label', {}, 'top speed (mph)', this.vmax), h('label', { class: 'inline' }, this.rideOn, 'the ride\'s operating points (this run and the kept one)')),
      this.message,
      this.plot,
    );
    this.addRow({ label: 'prototype, 3 % climb', preset: 'prototype', grade: 0.03, throttle: 1 });
    this.addRow({ label: 'prototype, flat', preset: 'prototype', grade: 0, throttle: 1 });
  }

  private addRow(s: PerfSetup & { label: string }): void {
    const k = this.rows.length;
    const input = (attrs: Record<string, string | number>, id: string) => h('input', { ...attrs, 'data-testid': `curves-${id}-${k}` });
    const preset = h('select', { 'data-testid': `curves-preset-${k}` });
    for (const p of PRESETS) preset.add(new Option(p.label, p.id));
    preset.value = s.preset ?? 'prototype';
    const row: SetupRow = {
      el: h('div', { class: 'curves-setup' }),
      label: input({ type: 'text', value: s.label }, 'label'),
      preset,
      grade: input({ type: 'number', step: 0.5, min: -30, max: 30, value: (s.grade * 100).toFixed(1) }, 'grade'),
      throttle: input({ type: 'number', step: 0.1, min: 0, max: 1, value: s.throttle ?? 1 }, 'throttle'),
      wind: input({ type: 'number', step: 1, min: -30, max: 30, value: s.headwind_mps ?? 0 }, 'wind'),
      settings: input({ type: 'text', placeholder: 'rider_mass_kg = 90, gear_ratio = 2', value: '' }, 'settings'),
    };
    const remove = h('button', { type: 'button', class: 'secondary small', 'aria-label': `remove set-up ${k + 1}`, text: '×' });
    remove.addEventListener('click', () => {
      this.rows.splice(this.rows.indexOf(row), 1);
      row.el.remove();
      this.add.disabled = this.rows.length >= MAX_SETUPS;
      void this.compute();
    });
    row.el.append(
      h('span', { class: 'curves-swatch', style: `background:${PALETTE[k % PALETTE.length]}` }),
      h('label', {}, 'label', row.label), h('label', {}, 'preset', row.preset), h('label', {}, 'grade (%)', row.grade),
      h('label', {}, 'throttle (0–1)', row.throttle), h('label', {}, 'headwind (m/s)', row.wind), h('label', {}, 'settings', row.settings), remove,
    );
    for (const c of [row.label, row.preset, row.grade, row.throttle, row.wind, row.settings]) c.addEventListener('change', () => void this.compute());
    this.rows.push(row);
    this.rowsEl.append(row.el);
    this.add.disabled = this.rows.length >= MAX_SETUPS;
  }

  /** The set-ups as typed, or what is wrong with the first bad one. */
  setups(): PerfSetup[] | string {
    const out: PerfSetup[] = [];
    for (const [k, r] of this.rows.entries()) {
      const settings = parseSettingsText(r.settings.value);
      if (typeof settings === 'string') return `set-up ${k + 1}: ${settings}`;
      const grade = fieldNumber(r.grade) / 100, throttle = fieldNumber(r.throttle), wind = fieldNumber(r.wind);
      if (!(Math.abs(grade) <= 0.3)) return `set-up ${k + 1}: grade ${shown(r.grade)} % is outside −30 to 30 %`;
      if (!(throttle >= 0 && throttle <= 1)) return `set-up ${k + 1}: throttle ${shown(r.throttle)} is outside 0 to 1`;
      if (!(Math.abs(wind) <= 30)) return `set-up ${k + 1}: headwind ${shown(r.wind)} m/s is outside −30 to 30`;
      out.push({ label: r.label.value || `set-up ${k + 1}`, preset: r.preset.value as PresetId, settings, grade, throttle, headwind_mps: wind });
    }
    return out;
  }

  /** The section was opened or closed: only an open one works. */
  setActive(on: boolean): void {
    this.active = on && !this.disposed;
    clearInterval(this.timer);
    this.timer = 0;
    if (!this.active) return;
    if (!this.curves.length) void this.compute();
    this.timer = window.setInterval(() => {
      if (this.rideOn.checked && this.traces.version !== this.drawnVersion) void this.draw();
    }, RIDE_REFRESH_MS);
  }

  async compute(): Promise<void> {
    if (!this.active) return;
    const vmax_mph = fieldNumber(this.vmax);
    // Refused, not clamped: a top speed typed as 200 mph once drew to 80 without a word.
    const setups = vmax_mph >= MIN_VMAX_MPH && vmax_mph <= MAX_VMAX_MPH ? this.setups() : `top speed ${shown(this.vmax)} mph is outside ${MIN_VMAX_MPH} to ${MAX_VMAX_MPH} mph`;
    this.vmax.toggleAttribute('aria-invalid', typeof setups === 'string' && setups.startsWith('top speed'));
    if (typeof setups === 'string') {
      this.message.textContent = setups;
      this.message.classList.add('error');
      return;
    }
    this.message.classList.remove('error');
    if (setups.length === 0) {
      this.curves = [];
      this.message.textContent = 'Add a set-up.';
      return this.draw();
    }
    try {
      this.core ??= loadEbikeBrowser();
      const core = await this.core;
      const vmax_mps = vmax_mph * MPH;
      this.curves = perfCurveSets(core, setups, { v_min_mps: 0.25, v_max_mps: vmax_mps, points: 120 });
      this.message.textContent = this.curves
        .map((c) => `${c.setup.label}: ${c.steady.status === 'found' ? `steady at ${(c.steady.speed_mps! / MPH).toFixed(1)} mph, ${c.steady.point.battery_current_a.toFixed(1)} A` : c.steady.status === 'above' ? 'still faster at the search limit' : 'slows at every speed (cannot hold any)'}`)
        .join(' · ');
    } catch (e) {
      this.message.textContent = `The curves could not be computed: ${(e as Error).message}`;
      this.message.classList.add('error');
      return;
    }
    await this.draw();
  }

  figure(): Figure {
    return curvesFigure(this.curves, this.rideOn.checked ? [this.traces.current, this.traces.kept] : []);
  }

  private async draw(): Promise<void> {
    if (!this.active || this.disposed) return;
    this.drawnVersion = this.traces.version;
    const f = this.figure();
    await Plotly.react(this.plot, f.data, f.layout, PLOT_CONFIG);
    this.plot.dataset.setups = String(this.curves.length);
  }

  dispose(): void {
    this.disposed = true;
    this.setActive(false);
    Plotly.purge(this.plot);
  }
}

/** A trace as the series perfCurves.operatingPoints reads. */
function traceSeries(r: RideTrace): Series {
  const data = new Float64Array(r.rows * TRACE_COLUMNS.length);
  for (let i = 0; i < r.rows; i++) TRACE_COLUMNS.forEach((c, j) => (data[i * TRACE_COLUMNS.length + j] = r.columns[c][i]));
  return { columns: TRACE_COLUMNS as unknown as Series['columns'], rows: r.rows, data };
}

function thin<T>(xs: readonly T[], max: number): T[] {
  if (xs.length <= max) return xs.slice();
  const step = Math.ceil(xs.length / max);
  return xs.filter((_, k) => k % step === 0);
}

/** Four stacked panels against speed (mph): power, thrust with the load line, efficiency, battery current. */
export function curvesFigure(curves: readonly PerfCurves[], rides: readonly (RideTrace | undefined)[]): Figure {
  const data: object[] = [];
  const panels = ['y', 'y2', 'y3', 'y4'];
  curves.forEach((c, k) => {
    const color = PALETTE[k % PALETTE.length];
    const x = Array.from(c.speed_mps, (v) => v / MPH);
    const line = (y: Float64Array, axis: number, name: string, dash = 'solid', scale = 1, show = false) => ({
      type: 'scatter', mode: 'lines', x, y: Array.from(y, (v) => v * scale), yaxis: panels[axis], name: `${c.setup.label}${name}`,
      legendgroup: String(k), showlegend: show, line: { color, dash, width: dash === 'solid' ? 2 : 1.5 },
      hovertemplate: `${c.setup.label}${name}: %{y:.4g} at %{x:.1f} mph<extra></extra>`,
    });
    data.push(
      line(c.drive.battery_power_w, 0, '', 'solid', 1, true),
      line(c.drive.load_power_w, 0, ', load', 'dot'),
      line(c.drive.motor_thrust_n, 1, ', motor thrust'),
      line(c.drive.load_force_n, 1, ', load line', 'dot'),
      line(c.drive.system_efficiency, 2, ', system efficiency', 'solid', 100),
      line(c.drive.motor_efficiency, 2, ', motor efficiency', 'dash', 100),
      line(c.drive.battery_current_a, 3, ', battery current'),
    );
    if (c.steady.status === 'found') {
      const p = c.steady.point;
      const v = c.steady.speed_mps! / MPH;
      [p.battery_power_w, p.load_force_n, p.system_efficiency * 100, p.battery_current_a].forEach((y, axis) =>
        data.push({ type: 'scatter', mode: 'markers', x: [v], y: [y], yaxis: panels[axis], name: `${c.setup.label}, steady`, legendgroup: String(k), showlegend: false, marker: { color, size: 10, symbol: 'diamond' }, hovertemplate: `${c.setup.label}: steady at %{x:.2f} mph<extra></extra>` }),
      );
    }
  });
  rides.forEach((r, k) => {
    if (!r || r.rows === 0) return;
    const op = operatingPoints(traceSeries(r));
    const idx = thin(Array.from({ length: op.speed_mps.length }, (_, i) => i), MAX_RIDE_POINTS);
    const color = k === 0 ? RIDE_COLORS.current : RIDE_COLORS.kept;
    const x = idx.map((i) => op.speed_mps[i] / MPH);
    const marker = { color, size: 4 };
    data.push(
      { type: 'scatter', mode: 'markers', x, y: idx.map((i) => op.battery_power_w[i]), yaxis: 'y', name: `ride: ${r.label}`, legendgroup: `ride${k}`, marker, hovertemplate: `${r.label}: %{y:.4g} W at %{x:.1f} mph<extra></extra>` },
      { type: 'scatter', mode: 'markers', x, y: idx.map((i) => op.battery_current_a[i]), yaxis: 'y4', name: `ride: ${r.label}`, legendgroup: `ride${k}`, showlegend: false, marker, hovertemplate: `${r.label}: %{y:.3g} A at %{x:.1f} mph<extra></extra>` },
    );
  });
  const titles = ['battery power (W)', 'thrust, load line (N)', 'efficiency (%)', 'battery current (A)'];
  const layout: Record<string, unknown> = { height: 820, margin: { l: 70, r: 20, t: 20, b: 45 }, xaxis: { title: { text: 'speed (mph)' }, anchor: 'y4' }, legend: { orientation: 'h', y: -0.06 }, hovermode: 'closest' };
  titles.forEach((t, j) => (layout[j === 0 ? 'yaxis' : `yaxis${j + 1}`] = { title: { text: t, font: { size: 11 } }, domain: [1 - (j + 1) / 4 + 0.025, 1 - j / 4 - 0.005], ...(j === 2 ? { range: [0, 100] } : {}) }));
  return { title: 'Performance curves against speed', data, layout };
}
