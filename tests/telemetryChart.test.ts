/**
 * The board's telemetry chart keeps drawing after a Plotly call fails (a hidden or detached
 * element, say): the failure is reported on the element, the next batch redraws everything
 * kept, and nothing is drawn twice. Plotly is replaced by a recorder; the chart's timer by
 * vitest's fake one.
 */
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';

type Call = { op: 'react' | 'extend'; xs: number[] };
const calls: Call[] = [];
let failNext = 0;

vi.mock('../src/ui/plotly.ts', () => {
  const maybeFail = () => {
    if (failNext > 0) {
      failNext--;
      return Promise.reject(new Error('Plotly: element is not attached'));
    }
    return Promise.resolve();
  };
  return {
    Plotly: {
      react: (_el: unknown, data: { x: number[] }[]) => {
        calls.push({ op: 'react', xs: [...data[0].x] });
        return maybeFail();
      },
      extendTraces: (_el: unknown, update: { x: number[][] }) => {
        calls.push({ op: 'extend', xs: [...update.x[0]] });
        return maybeFail();
      },
    },
  };
});

const { TelemetryChart } = await import('../src/ui/board/telemetryChart.ts');

const sample = (t_ms: number) => ({ t_ms, battery_v: 48, battery_a: 2, wheel_speed_mps: 5, pot_adc: 100 });

/** The x values the chart holds after the recorded calls: react replaces, extend appends. */
function plotted(): number[] {
  let xs: number[] = [];
  for (const c of calls) xs = c.op === 'react' ? c.xs : xs.concat(c.xs);
  return xs;
}

describe('telemetry chart', () => {
  beforeEach(() => {
    vi.useFakeTimers();
    (globalThis as { window?: unknown }).window = globalThis;
    calls.length = 0;
    failNext = 0;
  });
  afterEach(() => vi.useRealTimers());

  async function batch(chart: InstanceType<typeof TelemetryChart>, from_ms: number, n: number) {
    for (let k = 0; k < n; k++) chart.push(sample(from_ms + 100 * k));
    await vi.advanceTimersByTimeAsync(200);
  }

  it('draws each batch once, in order', async () => {
    const el = { dataset: {} as Record<string, string> } as unknown as HTMLElement;
    const chart = new TelemetryChart(el);
    await batch(chart, 1000, 3);
    await batch(chart, 1300, 2);
    expect(plotted()).toEqual([0, 0.1, 0.2, 0.3, 0.4]);
    expect(el.dataset.samples).toBe('5');
  });

  it('goes on after a failed call: the failure is shown, the next batch redraws all it kept', async () => {
    const el = { dataset: {} as Record<string, string> } as unknown as HTMLElement;
    const notes: string[] = [];
    const chart = new TelemetryChart(el, (text) => notes.push(text));
    await batch(chart, 0, 2);
    failNext = 1;
    await batch(chart, 200, 2);
    expect(el.dataset.chartError).toMatch(/not attached/);
    expect(notes).toEqual([expect.stringMatching(/could not draw \(Plotly: element is not attached\).*draws again/)]);
    expect(el.dataset.samples).toBe('2');
    await batch(chart, 400, 2);
    await batch(chart, 600, 1);
    expect(el.dataset.chartError).toBeUndefined();
    expect(notes.at(-1)).toBe('');
    expect(el.dataset.samples).toBe('7');
    // After the failure a redraw with every sample so far, then appends: each x exactly once.
    expect(calls.map((c) => c.op)).toEqual(['react', 'extend', 'react', 'extend']);
    expect(plotted()).toEqual([0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
  });

  it('a batch queued before the first draw ran is not drawn twice', async () => {
    const el = { dataset: {} as Record<string, string> } as unknown as HTMLElement;
    const chart = new TelemetryChart(el);
    for (let k = 0; k < 3; k++) chart.push(sample(100 * k));
    vi.advanceTimersByTime(200); // the first flush queues its draw
    for (let k = 3; k < 5; k++) chart.push(sample(100 * k));
    await vi.advanceTimersByTimeAsync(200);
    expect(plotted()).toEqual([0, 0.1, 0.2, 0.3, 0.4]);
  });

  it("plots the board's time across a wrap of its clock and straight on across a restart", async () => {
    const el = { dataset: {} as Record<string, string> } as unknown as HTMLElement;
    const chart = new TelemetryChart(el);
    for (const t of [2 ** 32 - 200, 2 ** 32 - 100, 0, 100, 5, 105]) chart.push(sample(t));
    await vi.advanceTimersByTimeAsync(200);
    const xs = plotted().map((x) => Math.round(x * 1000) / 1000);
    expect(xs).toEqual([0, 0.1, 0.2, 0.3, 0.3, 0.4]);
  });

  it('clear starts an empty chart and the clock afresh', async () => {
    const el = { dataset: {} as Record<string, string> } as unknown as HTMLElement;
    const chart = new TelemetryChart(el);
    await batch(chart, 5000, 2);
    await chart.clear();
    await batch(chart, 9000, 2);
    expect(plotted()).toEqual([0, 0.1]);
    expect(chart.samples).toBe(2);
  });
});
