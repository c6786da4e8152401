/**
 * The recorded series as CSV text, SI units, the drive mode by name.
 * The columns are the series' own: a model's (models.ts), so the thesis keeps its nine.
 */
import { DRIVE_MODES, type Series } from './plant.ts';

export function seriesToCsv(series: Series): string {
  const cols = series.columns;
  const modeCol = cols.indexOf('drive_mode');
  const lines = [cols.map((c) => (c === 'drive_mode' ? 'mode' : c)).join(',')];
  for (let r = 0; r < series.rows; r++) {
    const row = series.data.subarray(r * cols.length, (r + 1) * cols.length);
    lines.push(Array.from(row, (v, c) => (c === modeCol ? DRIVE_MODES[v] : String(v))).join(','));
  }
  return lines.join('\n') + '\n';
}
