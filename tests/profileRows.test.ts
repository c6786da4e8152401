/**
 * The profile plot's row choice (src/ui/profileRows.ts): a long profile is drawn with
 * at most MAX_DRAWN_PROFILE_POINTS points, yet its ends, its lowest and highest points
 * and its steepest grade are among them.
 */
import { describe, expect, it } from 'vitest';
import { drawnRows, MAX_DRAWN_PROFILE_POINTS, type Profile } from '../src/ui/profileRows.ts';

function profile(n: number): Profile {
  const distance_m = Array.from({ length: n }, (_, k) => k * 10);
  const elevation_m = distance_m.map((x) => 200 + 50 * Math.sin(x / 7000) + 3 * Math.sin(x / 130));
  const grade_pct = elevation_m.map((e, k) => (k === 0 ? 0 : (100 * (e - elevation_m[k - 1])) / 10));
  return { distance_m, elevation_m, grade_pct };
}

describe('drawnRows', () => {
  it('draws every row of a profile within the bound', () => {
    expect(drawnRows(profile(MAX_DRAWN_PROFILE_POINTS))).toEqual(Array.from({ length: MAX_DRAWN_PROFILE_POINTS }, (_, k) => k));
  });

  it('thins 20 000 rows to the bound, keeping the ends and the extremes, in order', () => {
    const p = profile(20_000);
    // A spike a single row wide, far from any bucket edge: a stride would miss it.
    p.elevation_m[12_345] = 900;
    p.grade_pct[7_777] = -35;
    const rows = drawnRows(p);
    expect(rows.length).toBeLessThanOrEqual(MAX_DRAWN_PROFILE_POINTS);
    expect(rows.length).toBeGreaterThan(MAX_DRAWN_PROFILE_POINTS / 2);
    expect(rows[0]).toBe(0);
    expect(rows.at(-1)).toBe(19_999);
    for (let j = 1; j < rows.length; j++) expect(rows[j]).toBeGreaterThan(rows[j - 1]);
    const lowest = p.elevation_m.indexOf(Math.min(...p.elevation_m));
    expect(rows).toContain(lowest);
    expect(rows).toContain(12_345);
    expect(rows).toContain(7_777);
  });
});
