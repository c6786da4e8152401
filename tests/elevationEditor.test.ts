/**
 * Editing elevations on the profile: the axis's minimum span, the handle spacing,
 * an edit's change and note in the page's units, and (through the route job, as the
 * page runs it) that the shown profile passes through the height the handle was
 * released at, smoothing and all.
 */
import { describe, expect, it } from 'vitest';
import { landingDelta_m, profileAt } from '../src/sim/elevation/dragElevation.ts';
import { flatElevation } from '../src/sim/elevation/applyElevations.ts';
import { importRoute } from '../src/sim/routeImport/importRoute.ts';
import { xmldomParser } from '../src/sim/routeImport/xmldomParser.ts';
import { runRouteJob, type JobContext } from '../src/sim/worker/routeJob.ts';
import { editAt, elevationAxisRange, handleDistances_m, handleSpacing_m, MIN_SPAN_FT, MIN_SPAN_M } from '../src/ui/elevationEditor.ts';
import { UNITS } from '../src/ui/unitSystem.ts';

describe('the elevation axis', () => {
  it('spans at least 50 m, or 150 ft on an imperial page, centred on a flat route', () => {
    const [slo, shi] = elevationAxisRange([200, 200.3, 199.9], UNITS.si)!;
    expect(slo).toBeCloseTo(200.1 - MIN_SPAN_M / 2, 9);
    expect(shi).toBeCloseTo(200.1 + MIN_SPAN_M / 2, 9);
    const [lo, hi] = elevationAxisRange([656, 657], UNITS.imperial)!;
    expect(hi - lo).toBeCloseTo(MIN_SPAN_FT, 9);
    expect((hi + lo) / 2).toBeCloseTo(656.5, 9);
  });
  it('a real hill gets its own span plus 10 %, and room above and below while editing', () => {
    const [lo, hi] = elevationAxisRange([100, 400], UNITS.si)!;
    expect([lo, hi]).toEqual([250 - 165, 250 + 165]);
    const [elo, ehi] = elevationAxisRange([100, 400], UNITS.si, true)!;
    expect(ehi - elo).toBeCloseTo(330 * 1.5, 9);
    expect(elevationAxisRange([], UNITS.si)).toBeUndefined();
  });
});

describe('handles', () => {
  it('a round spacing (1, 2 or 5 × 10ⁿ m) giving about 30 handles, at least 20 m apart', () => {
    expect(handleSpacing_m(14_000)).toBe(500);
    expect(handleSpacing_m(3_000)).toBe(100);
    expect(handleSpacing_m(100)).toBe(20);
    expect(handleSpacing_m(1_000_000)).toBe(50_000);
  });
  it('from the start every s metres, and the end (none within s/4 of it)', () => {
    const profile = { distance_m: [0, 500, 1234], elevation_m: [200, 210, 220], grade_pct: [2, 2, 0] };
    expect(handleDistances_m(profile)).toEqual([0, 50, 100, 150, 200, 250, 300, 350, 400, 450, 500, 550, 600, 650, 700, 750, 800, 850, 900, 950, 1000, 1050, 1100, 1150, 1200, 1234]);
  });
  it('an edit: the change from the shown profile, the neighbours as the ends, the place in the page units', () => {
    const profile = { distance_m: [0, 1000, 2000], elevation_m: [200, 220, 200], grade_pct: [2, -2, 0] };
    const handles = [0, 500, 1000, 1500, 2000];
    const e = editAt(profile, handles, 1, 260, UNITS.imperial);
    expect(e).toEqual({ left_m: 0, at_m: 500, right_m: 1000, delta_m: 50, elevation_m: 260, where: '0.31 mi' });
    expect(editAt(profile, handles, 4, 99_999, UNITS.si)).toMatchObject({ left_m: 1500, at_m: 2000, right_m: 2000, elevation_m: 9000, where: '2.00 km' });
  });
});

describe('an edit lands where the pointer was released', () => {
  it('landingDelta_m: for a linear smoothing f(Δ) = f₀ + cΔ, returns Δ/c', () => {
    // Shown 200 m before, the handle released at 250 m (Δ = 50), the trial reached 246 m: c = 0.92.
    expect(landingDelta_m(50, 250, 246)).toBeCloseTo(50 / 0.92, 9);
    expect(landingDelta_m(50, 250, 250.001)).toBe(50);
    expect(landingDelta_m(50, 250, 205)).toBe(50); // c = 0.1: not plausible, left alone
  });
  it('through the route job: a drawn, flat route dragged up 40 m at 1.5 km shows 240 m there (was 200 m)', async () => {
    const vertices = [[-81.7, 41.46], [-81.6, 41.5]]; // one leg of 9.6 km
    const drawn = importRoute(JSON.stringify({ type: 'LineString', coordinates: vertices }), { fileName: 'drawn.geojson', xml: xmldomParser });
    const ctx: JobContext = { xml: xmldomParser, progress() {}, fillElevation: async (route) => ({ route: flatElevation(route), notes: [] }) };
    const flat = await runRouteJob({ kind: 'geo', route: drawn, notes: [], window_m: 200 }, ctx);
    const lifted = await runRouteJob({ kind: 'geo', route: { ...flat.geo!, points: flat.geo!.points.map((p) => ({ ...p, elevation_m: 200 })) }, notes: [], window_m: 200 }, ctx);
    expect(profileAt(lifted.profile, 1500)).toBeCloseTo(200, 6);
    const edit = { left_m: 1000, at_m: 1500, right_m: 2000, delta_m: 40, elevation_m: 240, where: '0.93 mi' };
    const plain = await runRouteJob({ kind: 'drag', route: lifted.geo!, notes: [], window_m: 200, ...edit, elevation_m: undefined }, ctx);
    const landed = await runRouteJob({ kind: 'drag', route: lifted.geo!, notes: [], window_m: 200, ...edit }, ctx);
    // Without the correction the 200 m smoothing rounds a ±500 m hat's peak off by several per cent.
    expect(profileAt(plain.profile, 1500)).toBeLessThan(239.5);
    expect(profileAt(landed.profile, 1500)).toBeCloseTo(240, 1);
    // Beyond the neighbouring handles (and the smoothing's reach) nothing moved.
    expect(profileAt(landed.profile, 800)).toBeCloseTo(200, 6);
    expect(profileAt(landed.profile, 2200)).toBeCloseTo(200, 6);
    expect(landed.notes).toContain('Elevation edited by hand at 0.93 mi.');
  });
});
