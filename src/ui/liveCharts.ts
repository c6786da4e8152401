/**
 * Speed, pedal rpm, battery voltage and current against time or distance (and, for
 * the road model, state of charge and motor temperature), stacked Plotly subplots
 * streamed with extendTraces. Vertical marks show changes made mid-ride and the
 * stops, walks and rests the rider made. A kept run is overlaid dashed
 * for comparison (as the thesis's figures 5.15–5.19 overlay runs with and without
 * regeneration). A connected board's measured battery voltage and current can be
 * overlaid as markers (showMeasured/appendMeasured: the board panel's digital twin).
 */
import { Plotly } from './plotly.ts';
import type { Units } from './unitSystem.ts';

/** One sample of a ride, SI. */
export interface Sample {
  time_s: number;
  distance_m: number;
  speed_mps: number;
  pedal_rpm: number;
  voltage_v: number;
  current_a: number;
  /** Road model only (0 for the thesis variants). */
  soc: number;
  motor_temp_c: number;
  rider_state: number;
}

export type XAxis = 'time' | 'distance';

/**
 * A battery reading measured on a connected board, placed on the ride's axis at the
 * ride time (and distance) at which it arrived, so a digital twin overlays it on the
 * simulated voltage and current.
 */
export interface MeasuredSample {
  time_s: number;
  distance_m: number;
  voltage_v: number;
  current_a: number;
}

const MEASURED_CHANNELS = [
  { key: 'voltage_v', axis: 'y3', label: 'battery (V), measured', color: '#7f1d1d' },
  { key: 'current_a', axis: 'y4', label: 'current (A), measured', color: '#14532d' },
] as const;

interface Channel {
  key: 'speed_mps' | 'pedal_rpm' | 'voltage_v' | 'current_a' | 'soc' | 'motor_temp_c';
  label(u: Units): string;
  conv(u: Units): (x: number) => number;
  color: string;
}

const same = () => (x: number) => x;
const BASE_CHANNELS: Channel[] = [
  { key: 'speed_mps', label: (u) => `speed (${u.speedLabel})`, conv: (u) => u.speed, color: '#0b5cad' },
  { key: 'pedal_rpm', label: () => 'pedal (rpm)', conv: same, color: '#7c3aed' },
  { key: 'voltage_v', label: () => 'battery (V)', conv: same, color: '#c2410c' },
  { key: 'current_a', label: () => 'current (A)', conv: same, color: '#15803d' },
];
const ROAD_CHANNELS: Channel[] = [
  ...BASE_CHANNELS,
  { key: 'soc', label: () => 'charge (%)', conv: () => (x) => x * 100, color: '#0e7490' },
  { key: 'motor_temp_c', label: () => 'motor (°C)', conv: same, color: '#b45309' },
];

/** A vertical line across the charts, at a ride time and distance. */
export interface ChartMark {
  time_s: number;
  distance_m: number;
  label: string;
  /** rest: the bike at rest (plant status stalled), labelled held, standing or stalled (atRest.ts). */
  kind: 'change' | 'stop' | 'walk' | 'rest';
}

const MARK_COLOR: Record<ChartMark['kind'], string> = { change: '#475569', stop: '#dc2626', walk: '#a16207', rest: '#7f1d1d' };
/** Plotly draws every shape on every relayout: beyond this many, the oldest go (the summary still counts them). */
const MAX_MARKS = 60;

const CONFIG = { responsive: true, displaylogo: false, scrollZoom: true };
/*
 * Every streamed update redraws the whole figure (extendTraces is a full replot), seven axes
 * included. Plotly's default ticklabeloverflow, "hide past div", measures every tick label's box
 * on every redraw, a forced layout each; the margins keep the labels inside the div, so 'allow'
 * skips it, and fewer ticks on the small stacked lanes draw fewer labels. Measured over a 30 s
 * ride at 100× (bench/uiBench.ts's, headless Chromium): an update's median 31 → 21 ms, the
 * slowest 49–67 → 35–39 ms, and no task over 50 ms (1–8 before).
 */
const LANE_AXIS = { nticks: 4, ticklabeloverflow: 'allow' } as const;
const TIME_AXIS = { nticks: 8, ticklabeloverflow: 'allow' } as const;
const MAX_POINTS_PER_TRACE = 800;

/** A macrotask: a redraw after it runs in a task of its own, not in its caller's. */
const nextTask = (): Promise<void> => new Promise((resolve) => setTimeout(resolve, 0));

export class LiveCharts {
  private units!: Units;
  private xAxis: XAxis = 'time';
  private current: Sample[] = [];
  private kept: Sample[] = [];
  private keptLabel = '';
  /** Measured traces are drawn only once a board's readings are overlaid (showMeasured). */
  private measuredOn = false;
  private measured: MeasuredSample[] = [];
  private channels: Channel[] = BASE_CHANNELS;
  private marks: ChartMark[] = [];

  /** Bumped by every change to what is drawn: a reset knows whether the lanes are still the blank ones it drew. */
  private drawnVersion = 0;
  private blankKey: string | undefined;

  constructor(private readonly el: HTMLElement) {}

  /** The road model adds state of charge and motor temperature; takes effect at the next reset. */
  setRoadChannels(on: boolean): void {
    this.channels = on ? ROAD_CHANNELS : BASE_CHANNELS;
  }

  get channelKeys(): readonly string[] {
    return this.channels.map((c) => c.key);
  }

  private x(s: Sample): number {
    return this.xAxis === 'time' ? s.time_s / 60 : this.units.distance(s.distance_m);
  }

  private traces(samples: Sample[], kept: boolean): object[] {
    return this.channels.map((c, k) => ({
      x: samples.map((s) => this.x(s)),
      y: samples.map((s) => c.conv(this.units)(s[c.key])),
      name: kept ? `${c.label(this.units)}, ${this.keptLabel}` : c.label(this.units),
      type: 'scatter',
      mode: 'lines',
      xaxis: 'x',
      yaxis: k === 0 ? 'y' : `y${k + 1}`,
      line: { color: c.color, dash: kept ? 'dash' : 'solid', width: kept ? 1.5 : 2 },
      opacity: kept ? 0.6 : 1,
      showlegend: kept,
    }));
  }

  private layout(): object {
    const xTitle = this.xAxis === 'time' ? 'time (min)' : `distance (${this.units.distanceLabel})`;
    const axes: Record<string, object> = {};
    const n = this.channels.length;
    this.channels.forEach((c, k) => {
      axes[k === 0 ? 'yaxis' : `yaxis${k + 1}`] = { title: { text: c.label(this.units) }, domain: [1 - (k + 1) / n + 0.03, 1 - k / n], ...LANE_AXIS };
    });
    return {
      margin: { l: 60, r: 20, t: 10, b: 40 },
      legend: { orientation: 'h', y: -0.08 },
      xaxis: { title: { text: xTitle }, anchor: `y${n}`, ...TIME_AXIS },
      ...axes,
      hovermode: 'x unified',
      shapes: this.markShapes(),
      annotations: this.markLabels(),
    };
  }

  private markX(m: ChartMark): number {
    return this.xAxis === 'time' ? m.time_s / 60 : this.units.distance(m.distance_m);
  }

  private markShapes(): object[] {
    return this.marks.map((m) => ({
      type: 'line', xref: 'x', yref: 'paper', x0: this.markX(m), x1: this.markX(m), y0: 0, y1: 1,
      line: { color: MARK_COLOR[m.kind], width: 1, dash: m.kind === 'change' ? 'dot' : 'dash' },
    }));
  }

  private markLabels(): object[] {
    return this.marks.map((m, k) => ({
      x: this.markX(m), xref: 'x', yref: 'paper', y: 1 - (k % 4) * 0.03, yanchor: 'top', xanchor: 'left',
      text: m.label, showarrow: false, font: { size: 10, color: MARK_COLOR[m.kind] }, bgcolor: 'rgba(255,255,255,0.7)',
    }));
  }

  /** Adds marks (mid-ride changes, stops, walks, rests) to the present run. */
  async addMarks(marks: ChartMark[]): Promise<void> {
    if (marks.length === 0 || !this.units) return;
    this.drawnVersion++;
    this.marks.push(...marks);
    if (this.marks.length > MAX_MARKS) this.marks = this.marks.slice(-MAX_MARKS);
    const t0 = performance.now();
    const drawn = Plotly.relayout(this.el, { shapes: this.markShapes(), annotations: this.markLabels() });
    performance.measure('charts:marks', { start: t0, end: performance.now() });
    await drawn;
  }

  get chartMarks(): readonly ChartMark[] {
    return this.marks;
  }

  /** Clears the present run (the kept one stays) and redraws in these units. */
  async reset(units: Units, xAxis: XAxis): Promise<void> {
    this.units = units;
    this.xAxis = xAxis;
    this.current = [];
    this.measured = [];
    this.marks = [];
    // A route change resets twice (the page's load, then the ride's first snapshot): the
    // second would redraw the same empty lanes, six subplots, for nothing.
    const key = [this.xAxis, units.distanceLabel, units.speedLabel, this.channelKeys.join(), this.kept.length, this.keptLabel, this.measuredOn].join('|');
    if (this.blankKey === key) return;
    // In a task of its own: the caller's work (the profile, the Bike section) has had its own.
    await nextTask();
    const drawn = this.redraw();
    const version = this.drawnVersion;
    await drawn;
    if (version === this.drawnVersion) this.blankKey = key;
  }

  async redraw(units = this.units, xAxis = this.xAxis): Promise<void> {
    this.units = units;
    this.xAxis = xAxis;
    this.drawnVersion++;
    this.blankKey = undefined;
    const t0 = performance.now();
    const drawn = Plotly.react(this.el, [...this.traces(this.current, false), ...this.traces(this.kept, true), ...this.measuredTraces()], this.layout(), CONFIG);
    performance.measure('charts:redraw', { start: t0, end: performance.now() });
    await drawn;
  }

  private mx(m: MeasuredSample): number {
    return this.xAxis === 'time' ? m.time_s / 60 : this.units.distance(m.distance_m);
  }

  /** After the present and kept runs' traces (2 × channels), so their indices stay fixed. */
  private measuredTraces(): object[] {
    if (!this.measuredOn) return [];
    return MEASURED_CHANNELS.map((c) => ({
      x: this.measured.map((m) => this.mx(m)),
      y: this.measured.map((m) => m[c.key]),
      name: c.label,
      type: 'scatter',
      mode: 'markers',
      marker: { color: c.color, size: 4, symbol: 'circle-open' },
      xaxis: 'x',
      yaxis: c.axis,
      showlegend: true,
    }));
  }

  /** Turns the measured battery traces on (empty) or off; off forgets them. */
  async showMeasured(on: boolean): Promise<void> {
    this.measuredOn = on;
    this.measured = [];
    if (this.units) await this.redraw();
  }

  /** Adds measured readings to the overlay (ignored while it is off). */
  async appendMeasured(samples: MeasuredSample[]): Promise<void> {
    if (!this.measuredOn || samples.length === 0 || !this.units) return;
    this.drawnVersion++;
    this.blankKey = undefined;
    this.measured.push(...samples);
    const drawn = (this.el as HTMLElement & { data?: unknown[] }).data?.length ?? 0;
    if (this.measured.length > MAX_POINTS_PER_TRACE || drawn < 10) {
      if (this.measured.length > MAX_POINTS_PER_TRACE) this.measured = this.measured.filter((_, k) => k % 2 === 1 || k === this.measured.length - 1);
      await this.redraw();
      return;
    }
    const xs = samples.map((m) => this.mx(m));
    const first = 2 * this.channels.length;
    await Plotly.extendTraces(this.el, { x: MEASURED_CHANNELS.map(() => xs), y: MEASURED_CHANNELS.map((c) => samples.map((m) => m[c.key])) }, [first, first + 1]);
  }

  get measuredSamples(): readonly MeasuredSample[] {
    return this.measured;
  }

  /** Streams new samples onto the present run's traces. */
  async append(samples: Sample[]): Promise<void> {
    if (samples.length === 0) return;
    this.drawnVersion++;
    this.blankKey = undefined;
    this.current.push(...samples);
    // Plotly redraws a whole trace on every update, so a long ride is thinned to
    // every other point whenever it outgrows the bound: the cost per update stays flat.
    if (this.current.length > MAX_POINTS_PER_TRACE) {
      this.current = this.current.filter((_, k) => k % 2 === 1 || k === this.current.length - 1);
      await this.redraw();
      return;
    }
    const xs = samples.map((s) => this.x(s));
    const t0 = performance.now();
    const drawn = Plotly.extendTraces(
      this.el,
      { x: this.channels.map(() => xs), y: this.channels.map((c) => samples.map((s) => c.conv(this.units)(s[c.key]))) },
      this.channels.map((_, k) => k),
    );
    performance.measure('charts:append', { start: t0, end: performance.now() });
    await drawn;
  }

  /** Keeps the present run as the dashed overlay. */
  async keep(label: string): Promise<Sample[]> {
    this.kept = this.current.slice();
    this.keptLabel = label;
    await this.redraw();
    return this.kept;
  }

  /** The kept overlay as stored before a reload (src/ui/state/keptRunStore.ts); drawn with the next redraw or reset. */
  restoreKept(samples: Sample[], label: string): void {
    this.kept = samples.slice();
    this.keptLabel = label;
    this.blankKey = undefined;
  }

  get keptSamples(): readonly Sample[] {
    return this.kept;
  }

  get samples(): readonly Sample[] {
    return this.current;
  }
}
