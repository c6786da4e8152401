/** A recorded series cut down to a model's columns (the plant records them all). */
import type { Series, SeriesColumn } from './plant.ts';

export function selectColumns(series: Series, columns: readonly SeriesColumn[]): Series {
  if (columns.length === series.columns.length && columns.every((c, i) => c === series.columns[i])) return series;
  const from = columns.map((c) => {
    const k = series.columns.indexOf(c);
    if (k < 0) throw new RangeError(`series column "${c}" is not recorded`);
    return k;
  });
  const src = series.columns.length;
  const dst = columns.length;
  const data = new Float64Array(series.rows * dst);
  for (let r = 0; r < series.rows; r++) for (let c = 0; c < dst; c++) data[r * dst + c] = series.data[r * src + from[c]];
  return { columns, rows: series.rows, data };
}
