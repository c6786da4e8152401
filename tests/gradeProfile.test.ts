/**
 * Grade tables and profiles at any size: gradeProfile against the closed-form
 * integral, mergeRows against its own bound at every dropped row, the grid cap, and
 * the library routes' tables unchanged (tolerance 0 reproduces the recorded fixture).
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { gradeFromElevation, MAX_GRID_NODES, mergeRows } from '../src/sim/elevation/gradeFromElevation.ts';
import { gradeProfile, MAX_PROFILE_POINTS } from '../src/sim/gradeProfile.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { IMPORT_GRADE_TOLERANCE_RAD, routeGradeTable } from '../src/sim/routeImport/gradeTable.ts';
import { buildRoute } from '../src/sim/routeImport/buildRoute.ts';
import { checkGradeTable, MAX_ANGLE_RAD } from '../src/sim/routes.ts';

/** ∫ sin θ over a segment where θ goes linearly from t1 to t2 over L metres. */
const exactRise = (L: number, t1: number, t2: number) => (t1 === t2 ? L * Math.sin(t1) : (L * (Math.cos(t1) - Math.cos(t2))) / (t2 - t1));

/** θ at x of a table (piecewise linear, the later row of a step from the step on). */
function angleAt(g: { distance_m: ArrayLike<number>; angle_rad: ArrayLike<number> }, x: number): number {
  const n = g.distance_m.length;
  let lo = 0;
  let hi = n - 1;
  if (x <= g.distance_m[0]) return g.angle_rad[0];
  if (x >= g.distance_m[n - 1]) return g.angle_rad[n - 1];
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (g.distance_m[mid] <= x) lo = mid;
    else hi = mid;
  }
  const t = (x - g.distance_m[lo]) / (g.distance_m[hi] - g.distance_m[lo]);
  return g.angle_rad[lo] + t * (g.angle_rad[hi] - g.angle_rad[lo]);
}

describe('gradeProfile', () => {
  const table = { distance_m: [0, 1000, 1000, 3000, 5000], angle_rad: [0.02, 0.02, -0.01, 0.3, 0] };
  const exact = exactRise(1000, 0.02, 0.02) + exactRise(2000, -0.01, 0.3) + exactRise(2000, 0.3, 0);

  it('climbs ∫ sin θ dx: the closed form within 1e-9 m, with every point or with few', () => {
    const dense = gradeProfile(table, 6000);
    const sparse = gradeProfile(table, 6000, 100, 7);
    expect(Math.abs(dense.elevation_m.at(-1)! - exact)).toBeLessThan(1e-9);
    expect(Math.abs(sparse.elevation_m.at(-1)! - exact)).toBeLessThan(1e-9);
    expect(sparse.distance_m).toEqual([0, 1000, 2000, 3000, 4000, 5000, 6000]);
    // At 3000 m: 1000·sin 0.02 + the ramp from −0.01 to 0.3 over 2000 m.
    expect(Math.abs(sparse.elevation_m[3] - exactRise(1000, 0.02, 0.02) - exactRise(2000, -0.01, 0.3))).toBeLessThan(1e-9);
    expect(sparse.grade_pct[3]).toBeCloseTo(100 * Math.tan(0.3), 12);
  });
  it('a step shows as two points at one distance, before and after; points at most step_m apart', () => {
    const p = gradeProfile(table, 6000);
    const at1000 = p.distance_m.flatMap((x, k) => (x === 1000 ? [p.grade_pct[k]] : []));
    expect(at1000.map((g) => g / 100)).toEqual([Math.tan(0.02), Math.tan(-0.01)]);
    for (let k = 1; k < p.distance_m.length; k++) expect(p.distance_m[k] - p.distance_m[k - 1]).toBeLessThanOrEqual(100 + 1e-9);
  });
  it(`a table of 1 000 000 rows gives at most ${MAX_PROFILE_POINTS} points, and the same climb as the closed form`, () => {
    const n = 1_000_000;
    const g = { distance_m: Array.from({ length: n }, (_, k) => 10 * k), angle_rad: Array.from({ length: n }, (_, k) => 0.05 * Math.sin(k / 300)) };
    let rise = 0;
    for (let k = 0; k + 1 < n; k++) rise += exactRise(10, g.angle_rad[k], g.angle_rad[k + 1]);
    const p = gradeProfile(g, 10 * (n - 1));
    expect(p.distance_m.length).toBe(MAX_PROFILE_POINTS);
    expect(Math.abs(p.elevation_m.at(-1)! - rise)).toBeLessThan(1e-6);
  });
  it('an empty table is flat; a zero length is no profile', () => {
    expect(gradeProfile({ distance_m: [], angle_rad: [] }, 500).elevation_m.every((h) => h === 0)).toBe(true);
    expect(gradeProfile(table, 0).distance_m).toEqual([]);
  });
});

describe('merging grade rows', () => {
  it('keeps θ, drawn straight between kept rows, within the tolerance at every dropped row', () => {
    const n = 20_000;
    const x = Float64Array.from({ length: n }, (_, k) => 10 * k + (k % 3));
    const theta = Float64Array.from(x, (v) => 0.04 * Math.sin(v / 900) + 0.01 * Math.sin(v / 137));
    for (const tol of [1e-3, 1e-5, 1e-8]) {
      const kept = mergeRows(x, theta, tol);
      const merged = { distance_m: kept.map((k) => x[k]), angle_rad: kept.map((k) => theta[k]) };
      let worst = 0;
      for (let k = 0; k < n; k++) worst = Math.max(worst, Math.abs(angleAt(merged, x[k]) - theta[k]));
      expect(worst).toBeLessThanOrEqual(tol * (1 + 1e-9));
      expect(kept[0]).toBe(0);
      expect(kept.at(-1)).toBe(n - 1);
      if (tol === 1e-3) expect(kept.length).toBeLessThan(n / 10);
    }
  });
  it('a constant grade and a steady ramp of grade each become two rows', () => {
    const x = Array.from({ length: 1000 }, (_, k) => 10 * k);
    expect(mergeRows(x, x.map(() => 0.03), 1e-12)).toEqual([0, 999]);
    expect(mergeRows(x, x.map((v) => 1e-5 * v), 1e-9)).toEqual([0, 999]);
  });
  it('an imported route: at most 100 rows a km (10 m nodes), θ within the tolerance of the unmerged table', () => {
    const n = 5000;
    const lat = Array.from({ length: n }, (_, k) => 41.4 + k * 4.5e-5);
    const route = buildRoute(
      { lat_deg: lat, lon_deg: lat.map(() => -81.7), elevation_m: lat.map((_, k) => 200 + 15 * Math.sin(k / 200) + (k % 7) * 0.1) },
      { name: 'r', source: 'r', licence: 'x', format: 'gpx', where: 'r', warnings: [] },
    );
    const length_km = route.points.at(-1)!.distance_m / 1000;
    const merged = routeGradeTable(route).grade;
    const full = routeGradeTable(route, { tolerance_rad: 0 }).grade;
    checkGradeTable(merged, 'merged');
    expect(merged.distance_m.length).toBeLessThan(full.distance_m.length);
    expect(full.distance_m.length).toBeLessThanOrEqual(100 * length_km + 3);
    for (let k = 0; k < full.distance_m.length - 2; k++) {
      // (the last row is the step to flat after the end, where both tables agree by construction)
      expect(Math.abs(angleAt(merged, full.distance_m[k]) - full.angle_rad[k])).toBeLessThanOrEqual(IMPORT_GRADE_TOLERANCE_RAD * (1 + 1e-9));
    }
  });
});

describe('the grid cap', () => {
  it(`20 000 km between two points: at most ${MAX_GRID_NODES} nodes (a 100 m step, a window of at least 4 steps), merged to 3 rows at the exact grade`, () => {
    const L = 20_000_000;
    const r = gradeFromElevation({ distance_m: [0, L], elevation_m: [100, 300] }, MAX_ANGLE_RAD, { tolerance_rad: 1e-9 });
    expect(r.profile.distance_m.length).toBeLessThanOrEqual(MAX_GRID_NODES);
    expect(r.step_m).toBeCloseTo(L / (MAX_GRID_NODES - 1), 9);
    expect(gradeFromElevation({ distance_m: [0, 2_000_000], elevation_m: [0, 10] }, MAX_ANGLE_RAD).step_m).toBe(10); // 2 000 km: still 10 m
    expect(r.window_m).toBeGreaterThanOrEqual(4 * r.step_m);
    expect(r.grade.distance_m.length).toBe(3); // start, end, flat after the end
    expect(r.grade.angle_rad[0]).toBeCloseTo(Math.atan(200 / L), 15);
  });
});

describe('the library routes keep their tables', () => {
  it('reconstructed-test-drive-1 derives exactly the 1 950 rows recorded in tests/fixtures/road/test-drive-1.txt', () => {
    const lines = readFileSync(new URL('./fixtures/road/test-drive-1.txt', import.meta.url), 'utf8').split('\n');
    const start = lines.findIndex((l) => l.startsWith('grade '));
    const rows = Number(lines[start].split(' ')[1]);
    const recorded = lines.slice(start + 1, start + 1 + rows).map((l) => l.trim().split(/\s+/).map(Number));
    const { grade } = loadLibraryRoute('reconstructed-test-drive-1');
    expect(rows).toBe(1950);
    expect(grade.distance_m.length).toBe(rows);
    recorded.forEach(([x, a], k) => {
      expect(Math.abs(grade.distance_m[k] - x)).toBeLessThanOrEqual(1e-12 * Math.max(1, x));
      expect(Math.abs(grade.angle_rad[k] - a)).toBeLessThanOrEqual(1e-16);
    });
  });
});
