/**
 * A sweep's outcomes as tables: the inputs that vary, a slice through the others, and the
 * regeneration gain. Pure functions of the outcomes, shared by the page's charts and the
 * report's, so both draw the same numbers. Cost is linear in the outcomes (a Map per key).
 */
import type { SweepMetrics, SweepOutcome, SweepValue } from '../sweep/types.ts';
import type { MetricKey } from '../scenarioSets/diffTable.ts';
import { gainPct } from './flatValues.ts';

export type OkOutcome = Extract<SweepOutcome, { ok: true }>;

/** Every input name in order of first appearance, with its distinct values in order of appearance. */
export function inputValues(outcomes: readonly SweepOutcome[]): Map<string, SweepValue[]> {
  const out = new Map<string, SweepValue[]>();
  const seen = new Map<string, Set<SweepValue>>();
  for (const o of outcomes) {
    for (const [k, v] of Object.entries(o.inputs)) {
      if (!out.has(k)) {
        out.set(k, []);
        seen.set(k, new Set());
      }
      if (!seen.get(k)!.has(v)) {
        seen.get(k)!.add(v);
        out.get(k)!.push(v);
      }
    }
  }
  return out;
}

/** The inputs that take more than one value: the ones a chart can put on an axis. */
export function varyingInputs(outcomes: readonly SweepOutcome[]): string[] {
  return [...inputValues(outcomes)].filter(([, v]) => v.length > 1).map(([k]) => k);
}

export const sortValues = (values: readonly SweepValue[]): SweepValue[] =>
  [...values].sort((a, b) => (typeof a === 'number' && typeof b === 'number' ? a - b : String(a).localeCompare(String(b))));

/** The outcomes whose inputs equal `fixed` on every named input (a slice through the sweep). */
export function slice<T extends SweepOutcome>(outcomes: readonly T[], fixed: Record<string, SweepValue>): T[] {
  const keys = Object.keys(fixed);
  return outcomes.filter((o) => keys.every((k) => !(k in o.inputs) || o.inputs[k] === fixed[k]));
}

/** A metric's value, or null where the run has none or failed. */
export function metricOf(o: SweepOutcome, key: MetricKey): number | null {
  if (!o.ok) return null;
  const v = (o.metrics as SweepMetrics)[key];
  return typeof v === 'number' && Number.isFinite(v) ? v : null;
}

/** Values of a metric on a grid of two inputs: z[j][i] at (xs[i], ys[j]); null holes where no run (or a failed one) is. */
export interface Grid2d {
  xs: SweepValue[];
  ys: SweepValue[];
  z: (number | null)[][];
  /** The outcome index at each cell, -1 for a hole. */
  index: number[][];
}

export function grid2d(outcomes: readonly SweepOutcome[], x: string, y: string, value: (o: SweepOutcome) => number | null): Grid2d {
  const values = inputValues(outcomes);
  const xs = sortValues(values.get(x) ?? []);
  const ys = sortValues(values.get(y) ?? []);
  const xi = new Map(xs.map((v, i) => [v, i]));
  const yi = new Map(ys.map((v, j) => [v, j]));
  const z = ys.map(() => xs.map((): number | null => null));
  const index = ys.map(() => xs.map(() => -1));
  for (const o of outcomes) {
    const i = xi.get(o.inputs[x]), j = yi.get(o.inputs[y]);
    if (i === undefined || j === undefined) continue;
    z[j][i] = value(o);
    index[j][i] = o.index;
  }
  return { xs, ys, z, index };
}

/**
 * The inputs that switch regeneration off, and their "off" value: a strategy axis with 'off',
 * a drive_mode axis with battery mode (by name or number 0) beside the regeneration mode, the
 * road model's controller switch ctrl_regen_on or its passive chain's switch regen_chain_on
 * with 0 (native/plant.h). The gain compares each point with its partner that differs only there;
 * the first of these the sweep has is the one used.
 */
export const REGEN_OFF: readonly { input: string; off: readonly SweepValue[] }[] = [
  { input: 'strategy', off: ['off'] },
  { input: 'drive_mode', off: ['battery', 0] },
  { input: 'ctrl_regen_on', off: [0] },
  { input: 'regen_chain_on', off: [0] },
];

/** The accepted on/off inputs as a sentence, for the chart's message when a sweep has none. */
export const REGEN_OFF_TEXT = 'a strategy axis with "off", a drive_mode axis with battery mode, or a ctrl_regen_on or regen_chain_on axis with 0 and 1';

export interface RegenGain {
  /** The input that switches regeneration off, and the value that does. */
  input: string;
  off: SweepValue;
  /** One per outcome with regeneration on and a partner without: gain = (with − without) / |without| × 100. */
  points: { index: number; partner: number; inputs: Record<string, SweepValue>; with: number; without: number; gain_pct: number | null }[];
}

const keyOf = (inputs: Record<string, SweepValue>, skip: string) =>
  JSON.stringify(Object.keys(inputs).filter((k) => k !== skip).sort().map((k) => [k, inputs[k]]));

/** The on/off input the gain pairs by: the first of REGEN_OFF the sweep varies with its "off" value among the values. */
export function regenSwitch(outcomes: readonly SweepOutcome[]): { input: string; off: SweepValue } | undefined {
  const values = inputValues(outcomes);
  for (const { input, off } of REGEN_OFF) {
    const vs = values.get(input) ?? [];
    const offValue = vs.find((v) => off.includes(v));
    if (offValue !== undefined && vs.length >= 2) return { input, off: offValue };
  }
  return undefined;
}

/**
 * The regeneration gain in % of `metric` (range by default), or undefined when the sweep
 * has no on/off input. A gain against a baseline below nearZero is null, not a percentage.
 */
export function regenGain(outcomes: readonly SweepOutcome[], metric: MetricKey, nearZero: number): RegenGain | undefined {
  const sw = regenSwitch(outcomes);
  if (sw) {
    const { input, off: offValue } = sw;
    const without = new Map<string, SweepOutcome>();
    for (const o of outcomes) if (o.inputs[input] === offValue) without.set(keyOf(o.inputs, input), o);
    const points: RegenGain['points'] = [];
    for (const o of outcomes) {
      if (o.inputs[input] === offValue) continue;
      const partner = without.get(keyOf(o.inputs, input));
      if (!partner) continue;
      const a = metricOf(o, metric), b = metricOf(partner, metric);
      if (a === null || b === null) continue;
      points.push({ index: o.index, partner: partner.index, inputs: o.inputs, with: a, without: b, gain_pct: Math.abs(b) < nearZero ? null : gainPct(a, b) });
    }
    return { input, off: offValue, points };
  }
  return undefined;
}
