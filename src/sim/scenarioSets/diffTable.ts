/**
 * The difference table of up to four runs against the first (the baseline): each metric's
 * value per run, and its difference from the baseline as Δ and, where it means something,
 * as a percentage.
 *
 * A percentage of a near-zero baseline says nothing (issue 12's "−5829.7 %"), so against a
 * baseline whose magnitude is below the metric's NEAR_ZERO threshold only Δ is shown, and
 * the cell says why. The thresholds are stated here and in docs/explorer.md: they are about
 * a hundred times each metric's display resolution, so a percentage shown is good to ~1 %.
 */
import type { SweepMetrics } from '../sweep/types.ts';

export type MetricKey = Exclude<keyof SweepMetrics, 'stop_reason'>;

export interface MetricInfo {
  key: MetricKey;
  label: string;
  unit: string;
  digits: number;
  /** Below this baseline magnitude the difference is shown as Δ only. */
  nearZero: number;
  /** To the shown unit from SweepMetrics' own (time_s is shown in minutes). */
  scale: number;
}

export const METRICS: readonly MetricInfo[] = [
  { key: 'distance_mi', label: 'range', unit: 'mi', digits: 2, nearZero: 0.5, scale: 1 },
  { key: 'time_s', label: 'time', unit: 'min', digits: 1, nearZero: 5, scale: 1 / 60 },
  { key: 'energy_wh', label: 'net battery energy', unit: 'Wh', digits: 1, nearZero: 5, scale: 1 },
  { key: 'wh_per_mi', label: 'energy per distance', unit: 'Wh/mi', digits: 2, nearZero: 1, scale: 1 },
  { key: 'regenerated_wh', label: 'regenerated', unit: 'Wh', digits: 1, nearZero: 5, scale: 1 },
  { key: 'final_voltage_v', label: 'final voltage', unit: 'V', digits: 2, nearZero: 1, scale: 1 },
];

export const metricInfo = (key: MetricKey): MetricInfo => METRICS.find((m) => m.key === key)!;

export interface DiffCell {
  /** The run's value in the shown unit; null where the run has none (e.g. Wh/mi of a ride under 0.01 mi). */
  value: number | null;
  /** Against the baseline; absent for the baseline itself or where either value is missing. */
  delta?: number;
  /** Percent of |baseline|; absent when the baseline is near zero (then nearZero is true). */
  percent?: number;
  nearZero?: boolean;
}

export interface DiffRow {
  metric: MetricInfo;
  cells: DiffCell[];
}

export interface ComparedRun {
  label: string;
  metrics: SweepMetrics;
}

export function diffTable(runs: readonly ComparedRun[], metrics: readonly MetricInfo[] = METRICS): DiffRow[] {
  if (runs.length === 0) return [];
  return metrics.map((m) => {
    const value = (r: ComparedRun) => {
      const v = r.metrics[m.key];
      return v === null || !Number.isFinite(v) ? null : v * m.scale;
    };
    const base = value(runs[0]);
    const cells = runs.map((r, k): DiffCell => {
      const v = value(r);
      if (k === 0 || v === null || base === null) return { value: v };
      const delta = v - base;
      return Math.abs(base) < m.nearZero ? { value: v, delta, nearZero: true } : { value: v, delta, percent: (delta / Math.abs(base)) * 100 };
    });
    return { metric: m, cells };
  });
}

/** "-0.00" is a rounding artefact, not a sign. */
export function fixed(v: number, digits: number): string {
  return Math.abs(v) < 0.5 * 10 ** -digits ? (0).toFixed(digits) : v.toFixed(digits);
}

const signed = (v: number, digits: number) => {
  const s = fixed(v, digits);
  return s.startsWith('-') || Number(s) === 0 ? s.replace('-', '−') : `+${s}`;
};

/** A cell as text: "12.34", "+1.20 (+10.8 %)", or "+1.20 (baseline under 5 Wh: no %)". */
export function cellText(cell: DiffCell, m: MetricInfo): string {
  if (cell.value === null) return '—';
  const v = fixed(cell.value, m.digits);
  if (cell.delta === undefined) return v;
  const d = signed(cell.delta, m.digits);
  if (cell.nearZero) return `${v} (${d}; baseline under ${m.nearZero} ${m.unit}: no %)`;
  return `${v} (${d}, ${signed(cell.percent!, 1)} %)`;
}
