/** The reconstructed road-test routes of chapter VII against the figures the thesis states (Tables 7.1, 7.2, §7.2.3). */
import { describe, expect, it } from 'vitest';
import { profileStats } from '../src/sim/elevation/profileStats.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { LIBRARY_ROUTES } from '../src/sim/routeLibrary.ts';
import { checkGradeTable, type Route } from '../src/sim/routes.ts';
import { M_PER_FOOT, M_PER_MILE } from '../src/sim/units.ts';

const stats = (r: Route) => {
  const pts = r.points ?? [];
  const s = profileStats({ distance_m: pts.map((p) => p.distance_m), elevation_m: pts.map((p) => p.elevation_m as number) });
  return { mi: s.distance_m / M_PER_MILE, min_ft: s.min_m / M_PER_FOOT, max_ft: s.max_m / M_PER_FOOT, up_ft: s.climb_m / M_PER_FOOT, down_ft: s.descent_m / M_PER_FOOT };
};
const within = (value: number, target: number, rel: number) => expect(Math.abs(value / target - 1)).toBeLessThan(rel);
const ROAD_TESTS = ['reconstructed-test-drive-1', 'reconstructed-test-drive-2', 'reconstructed-test-drive-3'];

describe.each(ROAD_TESTS)('%s', (id) => {
  const route = loadLibraryRoute(id);
  it('is in the library, labelled reconstructed, cites the thesis, and says it is not a GPS trace', () => {
    expect(LIBRARY_ROUTES.map((r) => r.id)).toContain(id);
    expect(route.reconstructed).toBe(true);
    expect(route.source).toMatch(/Kalolia \(2012\)/);
    expect(route.licence).toMatch(/^CC0-1\.0/);
    expect(route.notes).toMatch(/not a GPS trace/);
  });
  // Test drive 2's Table 7.2 climbs 1232 ft within a 758 ft range in 14.19 mi: the rolling pitches that need
  // reach 12 % on the smoothed profile (or were GPS noise the app counted; docs/validation.md treats both).
  const maxGrade = id === 'reconstructed-test-drive-2' ? 0.12 : 0.08;
  it(`lies in Cleveland, with no grade beyond ${maxGrade * 100} %`, () => {
    for (const p of route.points ?? []) {
      expect(p.lat_deg).toBeGreaterThan(41.46);
      expect(p.lat_deg).toBeLessThan(41.54);
      expect(p.lon_deg).toBeGreaterThan(-81.71);
      expect(p.lon_deg).toBeLessThan(-81.53);
    }
    checkGradeTable(route.grade, id);
    expect(Math.max(...route.grade.angle_rad.map(Math.abs))).toBeLessThan(maxGrade);
  });
  it('has its stops on the route, at least 100 m apart, and the notes say how many', () => {
    const stops = route.stops_m ?? [];
    for (let k = 1; k < stops.length; k++) expect(stops[k] - stops[k - 1]).toBeGreaterThan(100);
    if (stops.length > 0) {
      expect(stops[stops.length - 1]).toBeLessThan(route.points![route.points!.length - 1].distance_m);
      expect(route.notes).toContain(`${stops.length} `);
    }
  });
});

describe('the stated figures', () => {
  it('test drive 1 (§7.2.1): many stop signals, and 6.7 min stood still (78 min − 12 mi / 10.1 mph) at about 20 s a stop', () => {
    const stops = loadLibraryRoute('reconstructed-test-drive-1').stops_m ?? [];
    expect(stops.length).toBeGreaterThanOrEqual(15);
    const stood_s = 78 * 60 - (12 / 10.1) * 3600;
    expect(stood_s / stops.length).toBeGreaterThan(10);
    expect(stood_s / stops.length).toBeLessThan(40);
  });
  it('test drive 2 (Table 7.2): 14.19 mi, 144–902 ft, 1232 ft up, 1424 ft down, within 1 % after smoothing', () => {
    const s = stats(loadLibraryRoute('reconstructed-test-drive-2'));
    within(s.mi, 14.19, 0.01);
    within(s.min_ft, 144, 0.01);
    within(s.max_ft, 902, 0.01);
    within(s.up_ft, 1232, 0.01);
    within(s.down_ft, 1424, 0.01);
    expect(loadLibraryRoute('reconstructed-test-drive-2').stops_m!.length).toBeGreaterThan(5); // regeneration at stop signals
  });
  it('test drive 3 (§7.2.3): 12 mi, a flat start then a descent, climbs later, and no stops', () => {
    const route = loadLibraryRoute('reconstructed-test-drive-3');
    const s = stats(route);
    within(s.mi, 12, 0.01);
    const pts = route.points!;
    const at = (mi: number) => pts.find((p) => p.distance_m >= mi * M_PER_MILE)!.elevation_m as number;
    const firstDescent = pts.findIndex((p, i) => i > 0 && (pts[i - 1].elevation_m as number) - (p.elevation_m as number) > 1);
    expect(pts[firstDescent].distance_m / M_PER_MILE).toBeGreaterThan(2); // an initial flat drive surface
    expect(at(0) - at(7)).toBeGreaterThan(50 * M_PER_FOOT); // then downhill
    expect(at(11.9) - at(9)).toBeGreaterThan(50 * M_PER_FOOT); // then uphill sections
    expect(route.stops_m ?? []).toHaveLength(0);
  });
});
