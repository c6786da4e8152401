/** The Bike section's pure parts: field parsing against the table, unit round trips, the settings a ride gets, and honest differences. */
import { describe, expect, it } from 'vitest';
import { MODELS } from '../src/sim/models.ts';
import { presetSettings, PRESETS } from '../src/sim/presets.ts';
import { parseField, enumChoices, rangeText } from '../src/ui/bike/fieldValue.ts';
import { fieldUnit, shown, shownRangeEnd } from '../src/ui/bike/settingUnits.ts';
import { effectiveValues, plantSettings, presetEdits, withPreset } from '../src/ui/bike/rideSettings.ts';
import { defaultState } from '../src/ui/dashboardState.ts';
import { difference } from '../src/ui/summaryView.ts';

const road = MODELS.road.settings;

describe('Bike section fields', () => {
  it('every road setting accepts both ends of its range as shown, in either unit system, and refuses just beyond, naming itself', () => {
    for (const system of ['imperial', 'si'] as const) {
      for (const row of road) {
        if (row.unit === 'enum' || row.unit === 'bool') continue;
        const u = fieldUnit(row.unit, system, row.max);
        for (const end of [row.min, row.max]) {
          const r = parseField(row, u, shown(u.toView(end)));
          expect(r.ok, `${row.name} ${system} ${end}`).toBe(true);
          if (r.ok) expect(Math.abs(r.value - end)).toBeLessThanOrEqual(1e-5 * Math.max(1, Math.abs(end)));
        }
        const span = row.max - row.min || 1;
        const beyond = parseField(row, u, String(u.toView(row.max + 0.01 * span)));
        expect(beyond.ok).toBe(false);
        if (!beyond.ok) expect(beyond.message).toContain(row.name);
      }
    }
  });

  it('a value outside the range is refused however close on a wide range, never snapped to the end (the walk-out\'s cases)', () => {
    const rowOf = (name: string) => road.find((r) => r.name === name)!;
    // The settings table's rows and what a tester typed; each slipped past a tolerance of 1e-5 of the range.
    const cases: [name: string, typed: string][] = [
      ['battery_capacity_ah', '0'], // 0.01 to 1000 A·h: became 0.01 and the ride ended at once
      ['motor_cth_jpk', '5'], // 10 to 1e6 J/K
      ['battery_rc_tau_s', '0'], // 0.1 to 1e5 s
      ['max_time_s', '-5'], // 0 to 1e9 s
      ['max_step_s', '0'], // 0.001 to 1e5 s
      ['rtol', '0'], // 1e-14 to 0.001
    ];
    for (const system of ['si', 'imperial'] as const) {
      for (const [name, typed] of cases) {
        const row = rowOf(name);
        const r = parseField(row, fieldUnit(row.unit, system, row.max), typed);
        expect(r.ok, `${name} = ${typed}`).toBe(false);
        if (!r.ok) expect(r.message).toMatch(new RegExp(`\\(${name}\\): ${typed} is outside .*; the ride keeps the old value`));
      }
    }
    // Just beyond an end, in the end's own digits: still outside.
    const cap = rowOf('battery_capacity_ah');
    expect(parseField(cap, fieldUnit(cap.unit, 'si', cap.max), '0.00999').ok).toBe(false);
    expect(parseField(cap, fieldUnit(cap.unit, 'si', cap.max), '1000.001').ok).toBe(false);
  });

  it('a range end shown rounded in other units and typed back is that end, exactly; one digit further is refused', () => {
    const speed = road.find((r) => r.name === 'start_speed_mps')!; // -50 to 50 m/s
    const mph = fieldUnit(speed.unit, 'imperial', speed.max);
    // 50 m/s is 111.8468… mph; the range text rounds it up to 111.847, which as mph is above 50 m/s.
    expect(shown(mph.toView(speed.max))).toBe('111.847');
    expect(mph.fromView(111.847)).toBeGreaterThan(speed.max);
    expect(parseField(speed, mph, '111.847')).toEqual({ ok: true, value: 50 });
    expect(parseField(speed, mph, '-111.847')).toEqual({ ok: true, value: -50 });
    expect(parseField(speed, mph, '111.8470')).toEqual({ ok: true, value: 50 });
    expect(parseField(speed, mph, '111.848').ok).toBe(false);
    expect(parseField(speed, mph, '111.85').ok).toBe(false);
    // Inside the range a value is what was typed, not moved to an end.
    const inside = parseField(speed, mph, '111.846');
    expect(inside.ok && inside.value).toBeCloseTo(111.846 * 0.44704, 12);
    // km/h on a metric page: 50 m/s is exactly 180 km/h.
    expect(parseField(speed, fieldUnit(speed.unit, 'si', speed.max), '180')).toEqual({ ok: true, value: 50 });
    expect(parseField(speed, fieldUnit(speed.unit, 'si', speed.max), '180.001').ok).toBe(false);
  });

  it('range hints after a conversion read 4 significant digits (the headwind: -67.11 to 67.11 mph), and each figure typed back is exactly its end', () => {
    const wind = road.find((r) => r.name === 'headwind_mps')!; // -30 to 30 m/s
    const mph = fieldUnit(wind.unit, 'imperial', wind.max);
    expect(30 / 0.44704).toBeCloseTo(67.1081, 4);
    expect(rangeText(wind, mph)).toBe('-67.11 to 67.11 mph');
    expect(rangeText(wind, fieldUnit(wind.unit, 'si', wind.max))).toBe('-108 to 108 km/h');
    // 67.11 mph is just past 30 m/s: the hint's figure is the end, exactly; so is the field's own 67.1081
    expect(parseField(wind, mph, '67.11')).toEqual({ ok: true, value: 30 });
    expect(parseField(wind, mph, '-67.11')).toEqual({ ok: true, value: -30 });
    expect(parseField(wind, mph, '67.1081')).toEqual({ ok: true, value: 30 });
    // past the true end (67.1081 mph) in any other figure: refused, with the hint in the message
    for (const typed of ['67.109', '67.111', '67.12', '-67.12']) {
      const r = parseField(wind, mph, typed);
      expect(r.ok, typed).toBe(false);
      if (!r.ok) expect(r.message).toContain('is outside -67.11 to 67.11 mph');
    }
    const inside = parseField(wind, mph, '67.1');
    expect(inside.ok && inside.value).toBeCloseTo(67.1 * 0.44704, 12);
    // Rounded inward (50 m/s = 111.8468 mph reads 111.8): the figure is still the end, not 111.8 mph
    const speed = road.find((r) => r.name === 'start_speed_mps')!;
    const smph = fieldUnit(speed.unit, 'imperial', speed.max);
    expect(rangeText(speed, smph)).toBe('-111.8 to 111.8 mph');
    expect(parseField(speed, smph, '111.8')).toEqual({ ok: true, value: 50 });
    expect(parseField(speed, smph, '-111.8')).toEqual({ ok: true, value: -50 });
    const below = parseField(speed, smph, '111.79');
    expect(below.ok && below.value).toBeCloseTo(111.79 * 0.44704, 12);
    // A short exact figure is the table's, not rounded to what it is not; 6+ digits of a conversion are
    expect(shownRangeEnd(0.58115)).toBe('0.58115');
    expect(shownRangeEnd(12345)).toBe('12345');
    expect(shownRangeEnd(50 * 3.6)).toBe('180');
    expect(shownRangeEnd(-30 / 0.44704)).toBe('-67.11');
    expect(shownRangeEnd(1e9 / 1609.344)).toBe('621400');
  });

  it('every road setting in either unit system: the range text\'s figures are exactly its ends, and a figure 0.1% past an end is refused', () => {
    for (const system of ['imperial', 'si'] as const) {
      for (const row of road) {
        if (row.unit === 'enum' || row.unit === 'bool') continue;
        const u = fieldUnit(row.unit, system, row.max);
        const m = new RegExp(`^(\\S+) to (\\S+)${u.label ? ` ${u.label.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}` : ''}$`).exec(rangeText(row, u));
        expect(m, `${row.name} ${system}: ${rangeText(row, u)}`).not.toBeNull();
        expect(parseField(row, u, m![1]), `${row.name} ${system} min`).toEqual({ ok: true, value: row.min });
        expect(parseField(row, u, m![2]), `${row.name} ${system} max`).toEqual({ ok: true, value: row.max });
        for (const [end, out] of [[row.min, -1], [row.max, 1]] as const) {
          const v = u.toView(end);
          const past = v === 0 ? out * 1e-3 * Math.max(1, Math.abs(u.toView(row.max) - u.toView(row.min))) : v + out * 1e-3 * Math.abs(v) * Math.sign(u.toView(row.max) - u.toView(row.min));
          expect(parseField(row, u, String(past)).ok, `${row.name} ${system} ${past}`).toBe(false);
        }
      }
    }
  });

  it('imperial fields convert: 75 kg shows as 165.3 lb, 10 m/s as 22.37 mph, and back', () => {
    const kg = fieldUnit('kg', 'imperial', 300);
    expect(kg.label).toBe('lb');
    expect(kg.toView(75)).toBeCloseTo(75 / 0.45359237, 9);
    expect(kg.fromView(kg.toView(75))).toBeCloseTo(75, 12);
    const v = fieldUnit('m/s', 'imperial', 30);
    expect(v.toView(10)).toBeCloseTo(10 * 3600 / 1609.344, 9);
    expect(fieldUnit('m/s', 'si', 30).toView(10)).toBeCloseTo(36, 12);
  });

  it('text that is not a number is refused with the field named; a decimal comma gets a hint', () => {
    const mass = road.find((r) => r.name === 'rider_mass_kg')!;
    const u = fieldUnit('kg', 'si', mass.max);
    const abc = parseField(mass, u, 'abc');
    expect(abc.ok).toBe(false);
    if (!abc.ok) expect(abc.message).toMatch(/rider_mass_kg.*not a number/);
    const comma = parseField(mass, u, '70,5', 'en-US');
    if (!comma.ok) expect(comma.message).toContain('use a point for decimals, e.g. 70.5');
    expect(comma.ok).toBe(false);
    expect(parseField(mass, u, '').ok).toBe(false);
    if (!abc.ok) expect(abc.message).toContain('"abc" is not a number');
  });

  it('decimal commas follow the locale: 70,5 is 70.5 kg in German, refused (never 705) in English', () => {
    const mass = road.find((r) => r.name === 'rider_mass_kg')!;
    const u = fieldUnit('kg', 'si', mass.max);
    expect(parseField(mass, u, '70,5', 'de-DE')).toEqual({ ok: true, value: 70.5 });
    expect(parseField(mass, u, '70.5', 'de-DE')).toEqual({ ok: true, value: 70.5 });
    expect(parseField(mass, u, '70,5', 'en-US').ok).toBe(false);
    // A thousands separator is refused in every locale rather than guessed at.
    expect(parseField(mass, u, '1,070.5', 'en-US').ok).toBe(false);
    expect(parseField(mass, u, '1.070,5', 'de-DE').ok).toBe(false);
    expect(parseField(mass, u, ' 80 ', 'en-US')).toEqual({ ok: true, value: 80 });
  });

  it('enum settings list their choices from the table description', () => {
    const mode = road.find((r) => r.name === 'drive_mode')!;
    expect(enumChoices(mode).map(([v]) => v)).toEqual([0, 1, 2, 3]);
  });
});

describe('the settings a ride gets', () => {
  it('road + a preset: the preset values over the table defaults; an edit wins and marks the preset modified', () => {
    for (const p of PRESETS) {
      const state = { ...defaultState(), preset: p.id };
      const values = effectiveValues(state);
      for (const [name, v] of Object.entries(presetSettings(p.id))) if (name in values) expect(values[name], `${p.id} ${name}`).toBe(v);
      expect(presetEdits(state)).toEqual([]);
    }
    const edited = { ...defaultState(), settings: { road: { cda_m2: 0.3, rider_mass_kg: 90 }, thesis: {}, corrected: {} } };
    expect(effectiveValues(edited).cda_m2).toBe(0.3);
    // The rider's mass is not the bike: the preset stays unmodified by it.
    expect(presetEdits(edited)).toEqual(['cda_m2']);
    expect(withPreset(edited.settings.road, 'road')).toEqual({ rider_mass_kg: 90 });
  });

  it('a thesis variant gets only its own settings, at the table defaults, and the route end', () => {
    const s = plantSettings({ ...defaultState(), model: 'thesis' }, 1234);
    expect(s.model_variant).toBe(0);
    expect(s.max_distance_m).toBe(1234);
    expect(s.rider_weight_n).toBe(700);
    expect('cda_m2' in s).toBe(false);
    expect(Object.keys(s).length).toBe(MODELS.thesis.settings.length);
  });
});

describe('differences in the compare table', () => {
  it('a percentage only against a baseline well above the last digit shown', () => {
    expect(difference(20.1, 6.1, 2)).toBe('-14.00 (-69.7 %)');
    expect(difference(0.02, 1.19, 2)).toBe('1.17');
    expect(difference(0, 3, 1)).toBe('3.0');
  });
});
