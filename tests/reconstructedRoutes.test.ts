/** The two reconstructed Cleveland routes against the thesis's numbers (chapter I, §7.2.1 Table 7.1). */
import { describe, expect, it } from 'vitest';
import { profileStats } from '../src/sim/elevation/profileStats.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { Plant } from '../src/sim/plant.ts';
import { runRide } from '../src/sim/run.ts';
import { findScenario } from '../src/sim/scenarios.ts';
import { checkGradeTable, parseRoute, type Route } from '../src/sim/routes.ts';
import { M_PER_FOOT, M_PER_MILE } from '../src/sim/units.ts';
import { core } from './helpers.ts';

/** What the plant climbs over a table: ∫ sin θ ds with θ linear between points (trapezoid). */
function plantRise_m(g: { distance_m: number[]; angle_rad: number[] }): number {
  let rise = 0;
  for (let k = 0; k + 1 < g.distance_m.length; k++) {
    rise += ((Math.sin(g.angle_rad[k]) + Math.sin(g.angle_rad[k + 1])) / 2) * (g.distance_m[k + 1] - g.distance_m[k]);
  }
  return rise;
}

const stats = (r: Route) => {
  const pts = r.points ?? [];
  const s = profileStats({ distance_m: pts.map((p) => p.distance_m), elevation_m: pts.map((p) => p.elevation_m as number) });
  return {
    distance_mi: s.distance_m / M_PER_MILE,
    min_ft: s.min_m / M_PER_FOOT,
    max_ft: s.max_m / M_PER_FOOT,
    climb_ft: s.climb_m / M_PER_FOOT,
    descent_ft: s.descent_m / M_PER_FOOT,
  };
};
const within = (value: number, target: number, rel: number) => expect(Math.abs(value / target - 1)).toBeLessThan(rel);

describe.each(['reconstructed-shaker-to-downtown', 'reconstructed-test-drive-1'])('%s', (id) => {
  const route = loadLibraryRoute(id);
  it('is labelled reconstructed, cites the thesis, is CC0, and says it is not a GPS trace', () => {
    expect(route.reconstructed).toBe(true);
    expect(route.source).toMatch(/Kalolia \(2012\)/);
    expect(route.licence).toMatch(/^CC0-1\.0/);
    expect(route.licence).toMatch(/general knowledge/);
    expect(route.notes).toMatch(/not a GPS trace/);
  });
  it('has a few hundred points in Cleveland and a grade table derived from them that the plant accepts', () => {
    const pts = route.points ?? [];
    expect(pts.length).toBeGreaterThan(30);
    expect(pts.length).toBeLessThan(500);
    for (const p of pts) {
      expect(p.lat_deg).toBeGreaterThan(41.46);
      expect(p.lat_deg).toBeLessThan(41.53);
      expect(p.lon_deg).toBeGreaterThan(-81.7);
      expect(p.lon_deg).toBeLessThan(-81.53);
    }
    checkGradeTable(route.grade, id);
    expect(Math.max(...route.grade.angle_rad.map(Math.abs))).toBeLessThan(0.08); // no street here is steeper than 8 %
    const plant = new Plant(core);
    plant.setGradeTable(route.grade.distance_m, route.grade.angle_rad);
    plant.destroy();
  });
});

describe('thesis numbers', () => {
  it('chapter I: Shaker Heights to downtown is about 9 miles, and downhill to the lake plain', () => {
    const s = stats(loadLibraryRoute('reconstructed-shaker-to-downtown'));
    within(s.distance_mi, 9, 0.03);
    expect(s.descent_ft).toBeGreaterThan(300);
    expect(s.min_ft).toBeGreaterThan(571); // above Lake Erie
  });
  it('test drive 1 (Table 7.1): 12 mi, 633–963 ft, 361 ft ascent, 561 ft descent, within 2 % after smoothing', () => {
    const s = stats(loadLibraryRoute('reconstructed-test-drive-1'));
    within(s.distance_mi, 12, 0.02);
    within(s.min_ft, 633, 0.02);
    within(s.max_ft, 963, 0.02);
    within(s.climb_ft, 361, 0.02);
    within(s.descent_ft, 561, 0.02);
  });
  it('the derived grade climbs what the profile climbs: ∫ sin θ ds matches the net −200 ft', () => {
    const { grade } = loadLibraryRoute('reconstructed-test-drive-1');
    expect(plantRise_m(grade) / M_PER_FOOT).toBeCloseTo(-200, -1);
  });
});

describe('riding the derived grade', () => {
  it('test drive 1 in battery mode: both integrators agree and the energy ledger balances', () => {
    const { grade } = loadLibraryRoute('reconstructed-test-drive-1');
    const settings = findScenario('thesis-s1-battery-70')!.settings;
    const adaptive = runRide(core, settings, grade, { integrator: 'adaptive' }).summary;
    const fixed = runRide(core, settings, grade, { integrator: 'fixed' }).summary;
    expect(adaptive.energy_balance_rel_error).toBeLessThan(1e-9);
    expect(fixed.energy_balance_rel_error).toBeLessThan(1e-9);
    expect(Math.abs(adaptive.distance_m / fixed.distance_m - 1)).toBeLessThan(1e-6);
    expect(adaptive.distance_m).toBeGreaterThan(12 * M_PER_MILE); // the battery outlasts the route, as in §7.2.1
  });
});

describe('route files with points (ebike-route/1, backward compatible)', () => {
  const base = { format: 'ebike-route/1', id: 'x', name: 'x', source: 'test source', licence: 'CC0-1.0', reconstructed: true };
  const points = [
    [41.5, -81.6, 200],
    [41.501, -81.6, 202],
    [41.502, -81.6, 204],
  ];
  it('a grade table, when present, wins over the points', () => {
    const r = parseRoute({ ...base, points, grade: { distance_unit: 'm', distance: [0], angle_rad: [0.01] } }, 'x.json');
    expect(r.grade).toEqual({ distance_m: [0], angle_rad: [0.01] });
    expect(r.points).toHaveLength(3);
  });
  it('without one, the grade comes from the points; grade_window_m 0 takes them as they are', () => {
    const r = parseRoute({ ...base, points, grade_window_m: 0 }, 'x.json');
    const theta = Math.atan(2 / r.points![1].distance_m);
    expect(r.grade.angle_rad[0]).toBeCloseTo(theta, 6);
    expect(r.grade.angle_rad[r.grade.angle_rad.length - 1]).toBe(0);
  });
  it.each([
    [{ points: [[41.5, -81.6, 1]] }, /x\.json: points must be an array of at least two/],
    [{ points: [[41.5, -81.6, 1], [41.5, 'a', 1]] }, /x\.json: points\[1\] must be \[lat_deg, lon_deg\] or \[lat_deg, lon_deg, elevation_m\]/],
    [{ points: [[41.5, -81.6, 1], [95, -81.6, 1]] }, /x\.json: points\[1\]: latitude 95° or longitude -81.6° is out of range/],
    [{ points: [[41.5, -81.6, 1], [41.6, -81.6]] }, /x\.json: points\[1\] has no elevation, needed to derive the grade/],
    [{ points, grade_window_m: -5 }, /"grade_window_m" must be a number of metres/],
    [{ points: [[41.5, -81.6, 1], [41.5, -81.6, 2]] }, /all points are at the same place/],
    [{}, /x\.json: "grade" is missing/], // the old message, unchanged
  ])('refuses %j with a message naming the field', (extra, message) => {
    expect(() => parseRoute({ ...base, ...extra }, 'x.json')).toThrow(message);
  });
});
