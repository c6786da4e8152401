/** Model descriptions, presets, surfaces, route-file stops and surfaces, headings and applying a road. */
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { CALIBRATED_PROTOTYPE } from '../src/sim/calibratedPrototype.ts';
import { MODEL_IDS, MODELS, modelById, modelOfVariant } from '../src/sim/models.ts';
import { OUTPUTS, SERIES_COLUMNS, SETTINGS } from '../src/sim/plantLayout.generated.ts';
import { PRESETS, PRESET_SETTING_NAMES, presetSettings, presetSource } from '../src/sim/presets.ts';
import { parseRoute, RouteFormatError } from '../src/sim/routes.ts';
import { applyRoad, headingTable, roadOfRoute, withStops } from '../src/sim/rideRoad.ts';
import { SURFACES } from '../src/sim/surfaces.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { core } from './helpers.ts';

const base = { format: 'ebike-route/1', id: 'x', name: 'x', source: 's', licence: 'l', reconstructed: false };
const flat = { ...base, grade: { distance_unit: 'm', distance: [0], angle_rad: [0] } };

describe('model descriptions', () => {
  it('each model lists exactly the settings whose mask names it, in table order', () => {
    for (const id of MODEL_IDS) {
      const m = MODELS[id];
      const expected = SETTINGS.filter((s) => s.models & (1 << m.variant)).map((s) => s.name);
      expect(m.settings.map((s) => s.name)).toEqual(expected);
      expect(modelById(id)).toBe(m);
      expect(modelOfVariant(m.variant)).toBe(m);
    }
    expect(MODELS.thesis.settings.map((s) => s.name)).toContain('rider_weight_n');
    expect(MODELS.thesis.settings.map((s) => s.name)).not.toContain('cda_m2');
    expect(MODELS.road.settings.map((s) => s.name)).not.toContain('alpha_nm_per_a');
  });

  it('the thesis keeps its nine original series columns; road has them all', () => {
    expect(MODELS.thesis.seriesColumns).toEqual([
      'time_s', 'distance_m', 'speed_mps', 'pedal_rpm', 'voltage_v', 'current_a', 'grade_rad', 'elevation_m', 'drive_mode',
    ]);
    expect(MODELS.road.seriesColumns).toEqual(SERIES_COLUMNS);
    expect(MODELS.road.outputs).toEqual(OUTPUTS);
    expect(MODELS.thesis.outputs).not.toContain('soc');
    expect(MODELS.thesis.outputs).toContain('events');
  });

  it('refuses unknown ids and variants by name', () => {
    expect(() => modelById('fancy')).toThrow(/model: "fancy" is not one of thesis, corrected, road/);
    expect(() => modelOfVariant(7)).toThrow(/model_variant: 7/);
  });

  it('create sets model_variant first, whatever the settings say', () => {
    const p = MODELS.corrected.create(core, { model_variant: 0, rider_weight_n: 800 });
    try {
      expect(p.get('model_variant')).toBe(1);
      expect(p.get('rider_weight_n')).toBe(800);
    } finally {
      p.destroy();
    }
  });
});

describe('presets', () => {
  it('every value is inside its setting range and has a source', () => {
    for (const preset of PRESETS) {
      const s = presetSettings(preset.id);
      expect(Object.keys(s).sort()).toEqual([...PRESET_SETTING_NAMES].sort());
      for (const [name, value] of Object.entries(s)) {
        const info = SETTINGS.find((x) => x.name === name)!;
        expect(value, `${preset.id}.${name}`).toBeGreaterThanOrEqual(info.min);
        expect(value, `${preset.id}.${name}`).toBeLessThanOrEqual(info.max);
        expect(presetSource(preset.id, name as never), `${preset.id}.${name}`).toBeTruthy();
      }
      for (const name of Object.keys(preset.settings)) expect(preset.sources, `${preset.id}.${name}`).toHaveProperty(name);
    }
  });

  it('the prototype is the table, with road test 1 cut-off and the calibrated values over it', () => {
    const s = presetSettings('prototype');
    expect(s.stop_below_v).toBe(43.6);
    expect(s.start_soc).toBe(1);
    for (const name of PRESET_SETTING_NAMES) {
      if (name === 'stop_below_v' || name === 'stop_below_on' || name === 'start_soc') continue;
      const fitted = (CALIBRATED_PROTOTYPE as Record<string, number>)[name];
      expect(s[name], name).toBe(fitted ?? SETTINGS.find((x) => x.name === name)!.default);
      if (fitted !== undefined) expect(presetSource('prototype', name)).toMatch(/fitted to road test 1/);
    }
  });

  it('the commercial packs have the nominal voltages their names say (3.6–3.7 V a NMC cell)', () => {
    const nominal = (id: string) => presetSettings(id).battery_series_cells! * 3.65;
    expect(nominal('geared-250w-36v')).toBeCloseTo(36, -1);
    expect(nominal('dd-500w-48v-regen')).toBeCloseTo(48, -1);
    expect(nominal('hub-750w-52v')).toBeCloseTo(52, -1);
    expect(presetSettings('dd-500w-48v-regen').ctrl_regen_on).toBe(1);
    expect(presetSettings('geared-250w-36v').regen_chain_on).toBe(0);
  });

  it('an unknown preset is refused by name', () => {
    expect(() => presetSettings('moped')).toThrow(/preset: "moped" is not one of prototype/);
  });
});

describe('surfaces', () => {
  it("carries the thesis's Table 2.1 as car-tyre values, and bicycle tyres below them", () => {
    const byId = Object.fromEntries(SURFACES.map((s) => [s.id, s]));
    expect(byId['car-asphalt'].crr).toBe(0.013);
    expect(byId['car-unpaved'].crr).toBe(0.05);
    expect(byId['car-field'].range).toEqual([0.1, 0.35]);
    expect(byId['road-slick'].crr).toBeLessThan(byId['car-asphalt'].crr);
    for (const s of SURFACES) expect(s.source.length).toBeGreaterThan(0);
  });

  it('docs/route-format.md lists every surface with its coefficient', () => {
    const doc = readFileSync(fileURLToPath(new URL('../docs/route-format.md', import.meta.url)), 'utf8');
    for (const s of SURFACES) expect(doc, s.id).toMatch(new RegExp(`\\| \`${s.id}\` \\| [^|]+ \\| ${s.crr}[ |]`));
  });
});

describe('route files: stops and surface', () => {
  it('reads stops and a surface by name or by coefficient, in any distance unit', () => {
    const r = parseRoute(
      { ...flat, stops: { distance_unit: 'km', distance: [1, 2.5] }, surface: { distance_unit: 'm', distance: [0, 500], surface: ['road-slick', 'gravel'] } },
      'f.json',
    );
    expect(r.stops_m).toEqual([1000, 2500]);
    expect(r.surface).toEqual({ distance_m: [0, 500], crr: [0.004, 0.01], names: ['road-slick', 'gravel'] });
    const c = parseRoute({ ...flat, surface: { distance_unit: 'mi', distance: [1], crr: [0.02] } }, 'f.json');
    expect(c.surface).toEqual({ distance_m: [1609.344], crr: [0.02] });
  });

  it.each([
    ['decreasing stops', { stops: { distance_unit: 'm', distance: [5, 3] } }, /stops.distance must increase/],
    ['a negative stop', { stops: { distance_unit: 'm', distance: [-1] } }, /stops.distance\[0\] is negative/],
    ['a bad unit', { stops: { distance_unit: 'yd', distance: [1] } }, /stops.distance_unit "yd"/],
    ['an unknown surface', { surface: { distance_unit: 'm', distance: [0], surface: ['lava'] } }, /surface.surface\[0\] "lava" is not a known surface/],
    ['both names and crr', { surface: { distance_unit: 'm', distance: [0], surface: ['gravel'], crr: [0.1] } }, /one of "surface"/],
    ['a crr too large', { surface: { distance_unit: 'm', distance: [0], crr: [0.9] } }, /surface.crr\[0\] = 0.9 is outside the allowed range 0 to 0.5/],
    ['counts that differ', { surface: { distance_unit: 'm', distance: [0, 1], crr: [0.1] } }, /2 distances but 1 coefficients/],
  ])('refuses %s, naming the field', (_, extra, message) => {
    expect(() => parseRoute({ ...flat, ...extra }, 'f.json')).toThrow(RouteFormatError);
    expect(() => parseRoute({ ...flat, ...extra }, 'f.json')).toThrow(message);
  });

  it('refuses a stop beyond the end of a route with points', () => {
    const points = [[41.5, -81.6, 200], [41.51, -81.6, 200]];
    expect(() => parseRoute({ ...base, points, stops: { distance_unit: 'km', distance: [5] } }, 'f.json')).toThrow(/beyond the route's end/);
  });
});

describe('headings and applying a road', () => {
  it('a path north then east gives headings 0 and about π/2, as steps', () => {
    const points = [
      { lat_deg: 0, lon_deg: 0, distance_m: 0 },
      { lat_deg: 0.01, lon_deg: 0, distance_m: 1111.95 },
      { lat_deg: 0.01, lon_deg: 0, distance_m: 1111.95 },
      { lat_deg: 0.01, lon_deg: 0.01, distance_m: 2223.9 },
    ];
    const h = headingTable(points)!;
    expect(h.distance_m).toEqual([0, 1111.95, 1111.95, 2223.9]);
    expect(h.heading_rad[0]).toBe(0);
    // At 0.01° N, east is π/2 to within the meridians' convergence (~1.7e-6 rad).
    expect(h.heading_rad[2]).toBeCloseTo(Math.PI / 2, 5);
    expect(h.heading_rad[2]).toBe(h.heading_rad[3]);
  });

  it('a route with points ends the ride at its last point; a profile does not', () => {
    const shaker = roadOfRoute(loadLibraryRoute('reconstructed-shaker-to-downtown'));
    expect(shaker.length_m! / 1609.344).toBeGreaterThan(8.5);
    expect(shaker.heading).toBeDefined();
    const p = MODELS.thesis.create(core);
    try {
      applyRoad(p, shaker);
      expect(p.get('max_distance_m')).toBe(shaker.length_m);
      p.set('max_distance_m', 100);
      applyRoad(p, shaker);
      expect(p.get('max_distance_m')).toBe(100);
    } finally {
      p.destroy();
    }
    expect(roadOfRoute(loadLibraryRoute('thesis-s1-flat')).length_m).toBeUndefined();
    expect(withStops({ grade: shaker.grade, stops_m: [5, 1] }, [3, 5]).stops_m).toEqual([1, 3, 5]);
  });
});
