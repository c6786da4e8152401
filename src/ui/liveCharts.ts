/**
 * Speed, pedal rpm, battery voltage and current against time or distance, four
 * stacked Plotly subplots streamed with extendTraces. A kept run is overlaid dashed
 * for comparison (as the thesis's figures 5.15–5.19 overlay runs with and without
 * regeneration). A connected board's measured battery voltage and current can be
 * overlaid as markers (showMeasured/appendMeasured: the board panel's digital twin).
 */
import Plotly from 'plotly.js-basic-dist-min';
import type { Units } from './unitSystem.ts';

/** One sample of a ride, SI. */
export interface Sample {
  time_s: number;
  distance_m: number;
  speed_mps: number;
  pedal_rpm: number;
  voltage_v: number;
  current_a: number;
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

const CHANNELS = [
  { key: 'speed_mps', label: (u: Units) => `speed (${u.speedLabel})`, conv: (u: Units) => u.speed, color: '#0b5cad' },
  { key: 'pedal_rpm', label: () => 'pedal (rpm)', conv: () => (x: number) => x, color: '#7c3aed' },
  { key: 'voltage_v', label: () => 'battery (V)', conv: () => (x: number) => x, color: '#c2410c' },
  { key: 'current_a', label: () => 'current (A)', conv: () => (x: number) => x, color: '#15803d' },
] as const;

const CONFIG = { responsive: true, displaylogo: false, scrollZoom: true };
const MAX_POINTS_PER_TRACE = 800;

export class LiveCharts {
  private units!: Units;
  private xAxis: XAxis = 'time';
  private current: Sample[] = [];
  private kept: Sample[] = [];
  private keptLabel = '';
  /** Measured traces are drawn only once a board's readings are overlaid (showMeasured). */
  private measuredOn = false;
  private measured: MeasuredSample[] = [];

  constructor(private readonly el: HTMLElement) {}

  private x(s: Sample): number {
    return this.xAxis === 'time' ? s.time_s / 60 : this.units.distance(s.distance_m);
  }

  private traces(samples: Sample[], kept: boolean): object[] {
    return CHANNELS.map((c, k) => ({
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
    CHANNELS.forEach((c, k) => {
      axes[k === 0 ? 'yaxis' : `yaxis${k + 1}`] = { title: { text: c.label(this.units) }, domain: [1 - (k + 1) * 0.25 + 0.03, 1 - k * 0.25] };
    });
    return {
      margin: { l: 60, r: 20, t: 10, b: 40 },
      legend: { orientation: 'h', y: -0.08 },
      xaxis: { title: { text: xTitle }, anchor: 'y4' },
      ...axes,
      hovermode: 'x unified',
    };
  }

  /** Clears the present run (the kept one stays) and redraws in these units. */
  async reset(units: Units, xAxis: XAxis): Promise<void> {
    this.units = units;
    this.xAxis = xAxis;
    this.current = [];
    this.measured = [];
    await this.redraw();
  }

  async redraw(units = this.units, xAxis = this.xAxis): Promise<void> {
    this.units = units;
    this.xAxis = xAxis;
    await Plotly.react(this.el, [...this.traces(this.current, false), ...this.traces(this.kept, true), ...this.measuredTraces()], this.layout(), CONFIG);
  }

  private mx(m: MeasuredSample): number {
    return this.xAxis === 'time' ? m.time_s / 60 : this.units.distance(m.distance_m);
  }

  /** After the present and kept runs' eight traces, so their indices stay 0–7. */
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
    this.measured.push(...samples);
    const drawn = (this.el as HTMLElement & { data?: unknown[] }).data?.length ?? 0;
    if (this.measured.length > MAX_POINTS_PER_TRACE || drawn < 10) {
      if (this.measured.length > MAX_POINTS_PER_TRACE) this.measured = this.measured.filter((_, k) => k % 2 === 1 || k === this.measured.length - 1);
      await this.redraw();
      return;
    }
    const xs = samples.map((m) => this.mx(m));
    await Plotly.extendTraces(this.el, { x: MEASURED_CHANNELS.map(() => xs), y: MEASURED_CHANNELS.map((c) => samples.map((m) => m[c.key])) }, [8, 9]);
  }

  get measuredSamples(): readonly MeasuredSample[] {
    return this.measured;
  }

  /** Streams new samples onto the present run's traces. */
  async append(samples: Sample[]): Promise<void> {
    if (samples.length === 0) return;
    this.current.push(...samples);
    // Plotly redraws a whole trace on every update, so a long ride is thinned to
    // every other point whenever it outgrows the bound: the cost per update stays flat.
    if (this.current.length > MAX_POINTS_PER_TRACE) {
      this.current = this.current.filter((_, k) => k % 2 === 1 || k === this.current.length - 1);
      await this.redraw();
      return;
    }
    const xs = samples.map((s) => this.x(s));
    await Plotly.extendTraces(
      this.el,
      { x: CHANNELS.map(() => xs), y: CHANNELS.map((c) => samples.map((s) => c.conv(this.units)(s[c.key]))) },
      [0, 1, 2, 3],
    );
  }

  /** Keeps the present run as the dashed overlay. */
  async keep(label: string): Promise<Sample[]> {
    this.kept = this.current.slice();
    this.keptLabel = label;
    await this.redraw();
    return this.kept;
  }

  get samples(): readonly Sample[] {
    return this.current;
  }
}
