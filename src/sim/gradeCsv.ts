/**
 * A grade table as CSV: a header "distance_m,angle_rad" (or "distance_m,grade_pct",
 * rise over run in percent), then one point per line. Errors name the line.
 */
import { checkGradeTable, RouteFormatError, type GradeTable } from './routes.ts';

export function parseGradeCsv(text: string, fileName: string): GradeTable {
  const lines = text.split(/\r?\n/).map((l) => l.trim());
  const header = (lines[0] ?? '').split(',').map((h) => h.trim());
  const kind = header[1];
  if (header.length !== 2 || header[0] !== 'distance_m' || (kind !== 'angle_rad' && kind !== 'grade_pct')) {
    throw new RouteFormatError(
      `${fileName}: line 1 must be the header "distance_m,angle_rad" or "distance_m,grade_pct" (got "${lines[0] ?? ''}")`,
    );
  }
  const table: GradeTable = { distance_m: [], angle_rad: [] };
  lines.slice(1).forEach((line, k) => {
    if (line === '' || line.startsWith('#')) return;
    const cells = line.split(',');
    const nums = cells.map((c) => (c.trim() === '' ? NaN : Number(c)));
    if (cells.length !== 2 || !nums.every(Number.isFinite)) {
      throw new RouteFormatError(`${fileName}: line ${k + 2} is not two numbers: "${line}"`);
    }
    table.distance_m.push(nums[0]);
    table.angle_rad.push(kind === 'angle_rad' ? nums[1] : Math.atan(nums[1] / 100));
  });
  checkGradeTable(table, fileName);
  return table;
}
