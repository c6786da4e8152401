/**
 * Floating-point noise is drawn as no difference (src/sim/report/flatValues.ts): values the same
 * within a relative 1e-9 are one flat line on a y range around it, gains within it are exactly
 * 0 % on a neutral colour scale, and real differences (1e-6 relative and up) are drawn as they are.
 * The regeneration gain pairs by the road model's own switches, ctrl_regen_on and regen_chain_on.
 */
import { describe, expect, it } from 'vitest';
import { sweepFigure } from '../src/sim/report/figures.ts';
import { drawnSeries, flatRange, flatValue, gainColourRange, gainPct, SAME_REL_TOL, sameValue } from '../src/sim/report/flatValues.ts';
import { regenGain } from '../src/sim/report/sweepTable.ts';
import type { SweepMetrics, SweepOutcome } from '../src/sim/sweep/types.ts';

const metrics = (distance_mi: number, extra: Partial<SweepMetrics> = {}): SweepMetrics => ({
  distance_mi, time_s: 3000, energy_wh: 200, wh_per_mi: 200 / distance_mi, regenerated_wh: 0, final_voltage_v: 46, stop_reason: 'distance', ...extra,
});
const ok = (index: number, inputs: Record<string, number | string>, m: SweepMetrics): SweepOutcome => ({ index, inputs, ok: true, metrics: m, summary: {} as never });
/** Ranges of 14.19 mi that differ in the last bits, as a route's end reached along different paths. */
const NOISY = [14.19, 14.19 + 3e-12, 14.19 - 2e-12, 14.19 + 1e-12, 14.19 - 4e-12];

describe('values the same but for round-off', () => {
  it('are the same within a relative 1e-9 and not beyond', () => {
    expect(SAME_REL_TOL).toBe(1e-9);
    expect(sameValue(14.19, 14.19 + 1e-12)).toBe(true);
    expect(sameValue(14.19, 14.19 * (1 + 0.9e-9))).toBe(true);
    expect(sameValue(14.19, 14.19 * (1 + 1.1e-9))).toBe(false);
    expect(sameValue(0, 0)).toBe(true);
    expect(sameValue(0, 1e-300)).toBe(false);
  });

  it('snap to one flat value with a range around it, skipping holes; real differences are kept', () => {
    const mean = NOISY.reduce((s, x) => s + x, 0) / NOISY.length;
    expect(flatValue([...NOISY, null])).toBe(mean);
    const d = drawnSeries([NOISY[0], null, ...NOISY.slice(1)]);
    expect(new Set(d.values.filter((v) => v !== null))).toEqual(new Set([mean]));
    expect(d.values[1]).toBeNull();
    expect(d.range).toEqual(flatRange(mean));
    // The range is ±5 % of the value: its ticks are distinct numbers, not five "14.19".
    const [lo, hi] = d.range!;
    expect(lo).toBeCloseTo(14.19 * 0.95, 9);
    expect(hi).toBeCloseTo(14.19 * 1.05, 9);
    expect(flatRange(0)).toEqual([-1, 1]);
    const real = [14.19, 14.19 * (1 + 1e-6)];
    expect(drawnSeries(real)).toEqual({ values: real });
    expect(flatValue([])).toBeUndefined();
  });

  it('give a gain of exactly 0 % within the tolerance, the plain percentage beyond it', () => {
    expect(gainPct(14.19 + 3e-12, 14.19)).toBe(0);
    expect(gainPct(15, 12)).toBe(25);
    expect(gainPct(14.19 * (1 + 1e-6), 14.19)).toBeCloseTo(1e-4, 12);
    expect(gainColourRange([0, 0, null])).toEqual([-1, 1]);
    expect(gainColourRange([0.5, -2, null])).toEqual([-2, 2]);
  });
});

describe('sweep charts of a flat metric', () => {
  // Rider mass × ctrl_regen_on, every range 14.19 mi but for round-off (both reach the route's end).
  const outcomes: SweepOutcome[] = [];
  [60, 80, 100].forEach((mass, i) => [0, 1].forEach((on, j) => {
    const k = i * 2 + j;
    outcomes.push(ok(k, { rider_mass_kg: mass, ctrl_regen_on: on }, metrics(NOISY[k % NOISY.length], { energy_wh: on ? 180 - i : 200 + i, regenerated_wh: on ? 20 : 0 })));
  }));

  it('draw the range as one flat line on a fixed y range, other panels on their own', () => {
    const f = sweepFigure(outcomes, { chart: 'lines', metric: 'distance_mi', x: 'rider_mass_kg', y: 'ctrl_regen_on' });
    const range = (f.data as { y: (number | null)[]; yaxis: string }[]).filter((t) => t.yaxis === 'y');
    expect(range).toHaveLength(2);
    expect(new Set(range.flatMap((t) => t.y)).size).toBe(1);
    const layout = f.layout as Record<string, { range?: [number, number]; autorange?: boolean }>;
    expect(layout.yaxis.autorange).toBe(false);
    expect(layout.yaxis.range![0]).toBeLessThan(14.19 * 0.96);
    expect(layout.yaxis.range![1]).toBeGreaterThan(14.19 * 1.04);
    // Net energy really differs: autoranged.
    expect(layout.yaxis3.range).toBeUndefined();
  });

  it('pair by ctrl_regen_on (0 the baseline) and show the range gain as 0 % on a neutral scale', () => {
    const gain = regenGain(outcomes, 'distance_mi', 0.005)!;
    expect(gain.input).toBe('ctrl_regen_on');
    expect(gain.off).toBe(0);
    expect(gain.points.map((p) => [p.index, p.partner])).toEqual([[1, 0], [3, 2], [5, 4]]);
    for (const p of gain.points) expect(p.gain_pct).toBe(0);
    const heat = sweepFigure([...outcomes, ...outcomes.map((o) => ({ ...o, index: o.index + 6, inputs: { ...o.inputs, cda_m2: 0.6 } }))].map((o) => (o.inputs.cda_m2 ? o : { ...o, inputs: { ...o.inputs, cda_m2: 0.5 } })), {
      chart: 'gain', metric: 'distance_mi', x: 'rider_mass_kg', y: 'cda_m2',
    }).data[0] as { type: string; z: (number | null)[][]; zmin: number; zmax: number; colorscale: string };
    expect(heat.type).toBe('heatmap');
    expect(heat.z.flat()).toEqual([0, 0, 0, 0, 0, 0]);
    expect([heat.zmin, heat.zmax]).toEqual([-1, 1]);
    expect(heat.colorscale).toBe('RdBu');
    const energy = regenGain(outcomes, 'energy_wh', 5)!;
    expect(energy.points[0].gain_pct).toBeCloseTo(-10, 10);
    const line = sweepFigure(outcomes, { chart: 'gain', metric: 'distance_mi', x: 'rider_mass_kg' });
    expect((line.layout as { yaxis: { range?: number[] } }).yaxis.range).toEqual([-1, 1]);
  });

  it('pair by the passive chain\'s regen_chain_on, and name every accepted input when there is none', () => {
    const chain = outcomes.map((o) => ({ ...o, inputs: { rider_mass_kg: o.inputs.rider_mass_kg, regen_chain_on: o.inputs.ctrl_regen_on } }));
    expect(regenGain(chain, 'energy_wh', 5)!.input).toBe('regen_chain_on');
    const none = sweepFigure(outcomes.filter((o) => o.inputs.ctrl_regen_on === 1), { chart: 'gain', metric: 'distance_mi', x: 'rider_mass_kg' });
    const text = (none.layout as { title: { text: string } }).title.text;
    for (const name of ['strategy', '"off"', 'drive_mode', 'ctrl_regen_on', 'regen_chain_on']) expect(text).toContain(name);
  });
});
