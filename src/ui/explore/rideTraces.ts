/**
 * The dashboard's ride as the performance curves need it: speed, battery voltage and current
 * (and road-model rider and motor figures where recorded) of the current run, one row per
 * simulated second at most, and of the run kept for comparison. Filled from the ride's
 * snapshots; a restart starts the current trace afresh; the dashboard's Keep copies it.
 */
import type { SnapshotEvent } from '../../sim/schedulerProtocol.ts';

export const TRACE_COLUMNS = ['time_s', 'speed_mps', 'voltage_v', 'current_a', 'grade_rad'] as const;
export type TraceColumn = (typeof TRACE_COLUMNS)[number];

/** A ride of 10 h at one row a second; beyond, every second row is dropped (the curve's dots stay representative). */
export const MAX_TRACE_ROWS = 36_000;
const ROW_INTERVAL_S = 1;

export interface RideTrace {
  label: string;
  rows: number;
  columns: Record<TraceColumn, number[]>;
}

const empty = (label: string): RideTrace => ({ label, rows: 0, columns: { time_s: [], speed_mps: [], voltage_v: [], current_a: [], grade_rad: [] } });

export class RideTraces {
  current: RideTrace = empty('this ride');
  kept: RideTrace | undefined;
  /** Bumped on every change, so a view can tell whether to redraw. */
  version = 0;

  add(snap: SnapshotEvent): void {
    if (snap.restart) this.current = empty('this ride');
    const n = snap.columns.length;
    const idx = TRACE_COLUMNS.map((c) => snap.columns.indexOf(c as never));
    const t = this.current.columns.time_s;
    for (let r = 0; r < snap.rows; r++) {
      const time = snap.data[r * n + idx[0]];
      // The same rows as the dashboard's CSV export keeps: one a simulated second.
      if (t.length && time < t[t.length - 1] + ROW_INTERVAL_S) continue;
      TRACE_COLUMNS.forEach((c, j) => this.current.columns[c].push(idx[j] >= 0 ? snap.data[r * n + idx[j]] : Number.NaN));
      this.current.rows++;
    }
    if (this.current.rows > MAX_TRACE_ROWS) {
      for (const c of TRACE_COLUMNS) this.current.columns[c] = this.current.columns[c].filter((_, k) => k % 2 === 0);
      this.current.rows = this.current.columns.time_s.length;
    }
    if (snap.rows) this.version++;
  }

  keep(label = 'kept run'): void {
    this.kept = { label, rows: this.current.rows, columns: Object.fromEntries(TRACE_COLUMNS.map((c) => [c, this.current.columns[c].slice()])) as RideTrace['columns'] };
    this.version++;
  }
}
