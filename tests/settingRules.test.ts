/** Combinations of in-range settings that mean nothing physically are refused with the field to fix (issue 12, item 3). */
import { describe, expect, it } from 'vitest';
import { MODELS } from '../src/sim/models.ts';
import { PRESETS, presetSettings } from '../src/sim/presets.ts';
import { SCENARIOS } from '../src/sim/scenarios.ts';
import { checkSettingRules } from '../src/sim/settingRules.ts';

describe('checkSettingRules', () => {
  it('every thesis scenario and every preset passes (the rules refuse nothing the project itself rides)', () => {
    for (const s of SCENARIOS) {
      for (const m of [MODELS.thesis, MODELS.corrected]) expect(checkSettingRules(m, s.settings), s.id).toEqual([]);
    }
    for (const p of PRESETS) expect(checkSettingRules(MODELS.road, presetSettings(p.id)), p.id).toEqual([]);
  });

  it('a rider of 0 kg is refused on the road model, 0 N on the thesis', () => {
    expect(checkSettingRules(MODELS.road, { rider_mass_kg: 0 }).map((v) => v.field)).toEqual(['rider_mass_kg']);
    expect(checkSettingRules(MODELS.road, { rider_mass_kg: 0 })[0].message).toMatch(/a rider of 0 kg/);
    expect(checkSettingRules(MODELS.thesis, { rider_weight_n: 0 }).map((v) => v.field)).toEqual(['rider_weight_n']);
    // The thesis plant does not read rider_mass_kg: no rule about it there.
    expect(checkSettingRules(MODELS.thesis, { rider_mass_kg: 0 })).toEqual([]);
  });

  it.each([
    [40, 40, 'at or below'],
    [39.5, 40, 'at or below'],
  ])('a start at %s V with the stop at %s V is refused (the ride would end at once)', (start, stop, words) => {
    const v = checkSettingRules(MODELS.thesis, { start_voltage_v: start, stop_below_v: stop, stop_below_on: 1 });
    expect(v).toHaveLength(1);
    expect(v[0].field).toBe('start_voltage_v');
    expect(v[0].message).toContain(words);
  });

  it('the low-voltage rule only binds while it is on; the charging runs stop above', () => {
    expect(checkSettingRules(MODELS.corrected, { start_voltage_v: 38, stop_below_v: 40, stop_below_on: 0 })).toEqual([]);
    const v = checkSettingRules(MODELS.corrected, { start_voltage_v: 50, stop_above_v: 50, stop_above_on: 1, stop_below_on: 0 });
    expect(v.map((x) => x.message)).toEqual([expect.stringMatching(/at or above the charging runs' stop voltage 50 V/)]);
    expect(checkSettingRules(MODELS.corrected, { start_voltage_v: 40.01, stop_below_v: 40, stop_below_on: 1 })).toEqual([]);
  });

  it('an empty battery at the start is refused on the road model', () => {
    expect(checkSettingRules(MODELS.road, { start_soc: 0 }).map((v) => v.field)).toEqual(['start_soc']);
    expect(checkSettingRules(MODELS.road, { start_soc: 0.01 })).toEqual([]);
  });
});
