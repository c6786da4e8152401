/**
 * The connected board's telemetry against the board's own clock: battery voltage and
 * current, wheel speed and the CVT pot reading, four stacked Plotly subplots. Its own
 * chart because a USB board's clock has nothing to do with the ride's: the board
 * streams whether or not a ride is playing. Redraws at most CHART_HZ times a second.
 */
import { Plotly } from '../plotly.ts';
import { boardClockStep } from '../../serial/boardClock.ts';
import type { TelemetrySample } from '../../serial/messages.ts';

const CHANNELS = [
  { key: 'battery_v', label: 'battery V', color: '#c2410c' },
  { key: 'battery_a', label: 'current A', color: '#15803d' },
  { key: 'wheel_speed_mps', label: 'wheel m/s', color: '#0b5cad' },
  { key: 'pot_adc', label: 'pot ADC', color: '#7c3aed' },
] as const;

const CONFIG = { responsive: true, displaylogo: false };
const CHART_HZ = 8;
/** 10 Hz telemetry: the last 100 s. */
const MAX_POINTS = 1000;

export class TelemetryChart {
  private pending: TelemetrySample[] = [];
  /** What the chart shows (the last MAX_POINTS samples, t_ms on the unwrapped clock): a redraw after a
   * failed Plotly call puts them all back. */
  private shown: TelemetrySample[] = [];
  private count = 0;
  /** The last sample's board time, and the board time since the first sample (whole ms: exact). */
  private last_ms: number | undefined;
  private elapsed_ms = 0;
  private timer = 0;
  private drawn = false;
  private queue: Promise<void> = Promise.resolve();

  /** note: a sentence for the user while a chart call has failed, '' once one succeeds again. */
  constructor(
    private readonly el: HTMLElement,
    private readonly note: (text: string) => void = () => undefined,
  ) {}

  /** The board's clock as seconds since the first sample, across wraps and restarts (boardClock.ts). */
  private time_s(t_ms: number): number {
    if (this.last_ms !== undefined) this.elapsed_ms += boardClockStep(this.last_ms, t_ms).step_ms;
    this.last_ms = t_ms;
    return this.elapsed_ms / 1000;
  }

  push(s: TelemetrySample): void {
    this.pending.push({ ...s, t_ms: this.time_s(s.t_ms) * 1000 });
    if (!this.timer) this.timer = window.setTimeout(() => this.flush(), 1000 / CHART_HZ);
  }

  get samples(): number {
    return this.count;
  }

  async clear(): Promise<void> {
    this.pending = [];
    this.shown = [];
    this.count = 0;
    this.last_ms = undefined;
    this.elapsed_ms = 0;
    const none = this.shown;
    await this.run(() => this.draw(none));
  }

  /** Chart calls in order. One that fails (Plotly throws on a detached or hidden element, say) is
   * reported on the element and the next call redraws from `shown`: a rejected link would otherwise
   * skip every call after it, and the chart would stop for good while the board kept streaming. */
  private run(job: () => Promise<void>): Promise<void> {
    this.queue = this.queue.then(job).then(
      () => {
        if (this.el.dataset.chartError === undefined) return;
        delete this.el.dataset.chartError;
        this.note('');
      },
      (err: unknown) => {
        this.drawn = false;
        const why = err instanceof Error ? err.message : String(err);
        this.el.dataset.chartError = why;
        this.note(`The telemetry chart could not draw (${why}); it draws again, with the last ${MAX_POINTS} samples, when the next ones come. The serial log below has every line.`);
      },
    );
    return this.queue;
  }

  /** The whole chart afresh, with rows (`shown` as it was when the call was queued: later rows come
   * by their own calls). */
  private async draw(rows: TelemetrySample[]): Promise<void> {
    this.drawn = true;
    const xs = rows.map((r) => r.t_ms / 1000);
    const data = CHANNELS.map((c, k) => ({
      x: xs, y: rows.map((r) => r[c.key]), name: c.label, type: 'scatter', mode: 'lines', line: { color: c.color, width: 1.5 },
      xaxis: 'x', yaxis: k === 0 ? 'y' : `y${k + 1}`, showlegend: false,
    }));
    const axes: Record<string, object> = {};
    CHANNELS.forEach((c, k) => (axes[k === 0 ? 'yaxis' : `yaxis${k + 1}`] = { title: { text: c.label, font: { size: 11 } }, domain: [1 - (k + 1) * 0.25 + 0.04, 1 - k * 0.25], nticks: 4, ticklabeloverflow: 'allow' }));
    await Plotly.react(this.el, data, { margin: { l: 55, r: 10, t: 8, b: 36 }, xaxis: { title: { text: 'board time (s)' }, anchor: 'y4', ticklabeloverflow: 'allow' }, ...axes }, CONFIG);
  }

  private flush(): void {
    this.timer = 0;
    const rows = this.pending;
    this.pending = [];
    if (rows.length === 0) return;
    this.count += rows.length;
    this.shown = this.shown.concat(rows);
    if (this.shown.length > MAX_POINTS) this.shown = this.shown.slice(this.shown.length - MAX_POINTS);
    const count = this.count, upTo = this.shown;
    void this.run(async () => {
      // A chart not drawn yet (or to be drawn again) gets these rows with the rest.
      if (!this.drawn) await this.draw(upTo);
      else {
        const xs = rows.map((r) => r.t_ms / 1000);
        await Plotly.extendTraces(this.el, { x: CHANNELS.map(() => xs), y: CHANNELS.map((c) => rows.map((r) => r[c.key])) }, [0, 1, 2, 3], MAX_POINTS);
      }
      this.el.dataset.samples = String(count);
    });
  }
}
