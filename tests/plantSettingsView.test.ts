/**
 * Plant.settingValues reads the C plant's settings array in place (plant_settings's pointer):
 * every value must be plant_get's, bit for bit, after sets, after a refused set, after the
 * model switches, and after wasm memory grows (which detaches the old view).
 */
import { describe, expect, it } from 'vitest';
import { SETTINGS } from '../src/sim/plantLayout.generated.ts';
import { Plant, PlantInputError } from '../src/sim/plant.ts';
import { modelSettings } from '../src/sim/run.ts';
import { MODELS } from '../src/sim/models.ts';
import { core } from './helpers.ts';

const viaGet = (p: Plant) => SETTINGS.map((_, id) => core.exports.plant_get(p.ptr, id));
const expectSameAsGet = (p: Plant) => {
  const values = Array.from(p.settingValues);
  const got = viaGet(p);
  expect(values.length).toBe(SETTINGS.length);
  for (let id = 0; id < SETTINGS.length; id++) expect(Object.is(values[id], got[id]), SETTINGS[id].name).toBe(true);
};

describe('Plant.settingValues', () => {
  it('equals plant_get for every setting through sets, a refusal, a model switch and memory growth', () => {
    const p = new Plant(core, { model_variant: 2, rider_mass_kg: 77.5, gear_ratio: 3.1 });
    try {
      expectSameAsGet(p);
      expect(p.get('rider_mass_kg')).toBe(77.5);
      // In place: a view over the plant's own array.
      expect(p.settingValues).toBeInstanceOf(Float64Array);
      p.set('gear_ratio', 2.25);
      expect(() => p.set('gear_ratio', 1e9)).toThrow(PlantInputError);
      expect(p.get('gear_ratio')).toBe(2.25);
      expectSameAsGet(p);
      p.set('model_variant', 0);
      expectSameAsGet(p);
      const before = core.memory;
      const blocks: number[] = [];
      while (core.memory === before) blocks.push(core.exports.malloc(1 << 20));
      p.set('gear_ratio', 4);
      expect(p.get('gear_ratio')).toBe(4);
      expect(p.settingValues.length).toBe(SETTINGS.length);
      expectSameAsGet(p);
      for (const b of blocks) core.exports.free(b);
    } finally {
      p.destroy();
    }
  });

  it('modelSettings lists what the model reads, as the plant holds it', () => {
    const p = MODELS.road.create(core, { rider_mass_kg: 91, cda_m2: 0.41 });
    try {
      const s = modelSettings(p);
      expect(Object.keys(s)).toEqual(MODELS.road.settings.map((x) => x.name));
      for (const info of MODELS.road.settings) expect(s[info.name]).toBe(core.exports.plant_get(p.ptr, SETTINGS.indexOf(info)));
      expect(s.rider_mass_kg).toBe(91);
      expect(s.cda_m2).toBe(0.41);
    } finally {
      p.destroy();
    }
  });
});
