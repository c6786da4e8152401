/**
 * A sweep's outcomes as CSV (RFC 4180: comma-separated, CRLF rows, fields with a comma, a
 * quote or a line break quoted and their quotes doubled) and as JSON. Numbers are written
 * with JavaScript's shortest round-trip form, so a value read back is the same double.
 * A failed point has its error and empty metric cells; a missing Wh/mi is an empty cell.
 */
import type { SweepOutcome, SweepSpec } from '../sweep/types.ts';
import { inputValues } from './sweepTable.ts';

export const METRIC_COLUMNS = ['distance_mi', 'time_s', 'energy_wh', 'wh_per_mi', 'regenerated_wh', 'final_voltage_v', 'stop_reason'] as const;

export function csvField(v: string | number | null | undefined): string {
  if (v === null || v === undefined) return '';
  const s = typeof v === 'number' ? (Number.isFinite(v) ? String(v) : '') : v;
  return /[",\r\n]/.test(s) || s !== s.trim() ? `"${s.replace(/"/g, '""')}"` : s;
}

export function outcomesToCsv(outcomes: readonly SweepOutcome[]): string {
  const inputs = [...inputValues(outcomes).keys()];
  const header = ['index', ...inputs, 'ok', ...METRIC_COLUMNS, 'error', 'error_field'];
  const rows = [header.map(csvField).join(',')];
  for (const o of outcomes) {
    const cells: (string | number | null | undefined)[] = [o.index, ...inputs.map((k) => o.inputs[k]), o.ok ? 'true' : 'false'];
    if (o.ok) cells.push(...METRIC_COLUMNS.map((k) => o.metrics[k]), '', '');
    else cells.push(...METRIC_COLUMNS.map(() => ''), o.error, o.field ?? '');
    rows.push(cells.map(csvField).join(','));
  }
  return `${rows.join('\r\n')}\r\n`;
}

/** The sweep's spec and outcomes (without the full summaries, which the CSV lacks too, unless asked). */
export function outcomesToJson(spec: SweepSpec, outcomes: readonly SweepOutcome[], withSummaries = false): string {
  const slim = outcomes.map((o) => (o.ok && !withSummaries ? { index: o.index, inputs: o.inputs, ok: true, metrics: o.metrics, ...(o.plausibility_flags ? { plausibility_flags: o.plausibility_flags } : {}) } : o));
  return `${JSON.stringify({ format: 'ebike-sweep-results', version: 1, spec, outcomes: slim }, null, 1)}\n`;
}
