/**
 * A preset chosen mid-ride is one change (tester's walkout a11): Test drive 1 at 100×, "750 W hub"
 * and, 2 s of wall time later, "The thesis prototype" ended the ride with a false voltage-low while
 * the voltage read 49.7–50.3 V against the prototype's 43.6 V cut-off. The page's path is built here
 * without a browser: the dashboard state and presetChange (what choosePreset sends), the page's ride
 * spec (plantSettings, simRoadOf) and the scheduler the worker drives (setInputs, advance).
 */
import { describe, expect, it } from 'vitest';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { outputId, Plant, PlantInputError, type SettingName, type Settings } from '../src/sim/plant.ts';
import { presetSettings, PRESET_IDS, PRESET_SETTING_NAMES } from '../src/sim/presets.ts';
import { roadOfRoute, type RideRoad } from '../src/sim/rideRoad.ts';
import { RideScheduler } from '../src/sim/scheduler.ts';
import { MODELS } from '../src/sim/models.ts';
import { defaultState, type DashboardState } from '../src/ui/dashboardState.ts';
import { presetChange } from '../src/ui/bike/presetChange.ts';
import { plantSettings } from '../src/ui/bike/rideSettings.ts';
import { core, expectSameBits } from './helpers.ts';

const V = outputId('voltage_v');
const FRAME_S = 1 / 60;

function pageRide(routeId: string, state: DashboardState): { scheduler: RideScheduler; road: RideRoad } {
  const route = loadLibraryRoute(routeId);
  const road = roadOfRoute(route);
  const settings = plantSettings(state, route.length_m);
  const scheduler = new RideScheduler(core, { ...road, settings, model: state.model, preset: state.preset });
  scheduler.setWarp(state.warp);
  return { scheduler, road };
}

/** Wall-clock seconds of frames at the scheduler's warp. */
function play(s: RideScheduler, wall_s: number): void {
  s.play();
  for (let k = 0; k < Math.round(wall_s / FRAME_S) && s.playing; k++) s.advance(FRAME_S);
}

describe('a preset chosen mid-ride takes effect as one change', () => {
  it.each([
    ['reconstructed-test-drive-1', 'hub-750w-52v', 'prototype'],
    ['thesis-s1-flat', 'hub-750w-52v', 'prototype'],
    ['reconstructed-test-drive-1', 'geared-250w-36v', 'dd-500w-48v-regen'],
  ])('%s: %s, then %s 2 s later: the ride goes on above the cut-off', (routeId, first, second) => {
    let state = { ...defaultState(), routeId };
    const { scheduler: s } = pageRide(routeId, state);
    try {
      play(s, 1);
      for (const id of [first, second]) {
        const change = presetChange(state, id)!;
        state = change.state;
        s.setInputs(change.inputs, id);
        play(s, 2);
        expect(s.status, `after choosing ${id} at t = ${s.time_s.toFixed(1)} s`).toBe('running');
        expect(s.outputs[V]).toBeGreaterThan(s.settings().stop_below_v);
      }
      expect(s.presetId).toBe(second);
      expect(s.rideMarks().filter((m) => m.name === 'preset').map((m) => m.to)).toEqual([first, second]);
      for (const name of PRESET_SETTING_NAMES) expect(s.settings()[name], name).toBe(presetSettings(second)[name]);
    } finally {
      s.destroy();
    }
  });

  it('every pair of presets, switched at once on a charged pack, keeps the ride running', () => {
    for (const a of PRESET_IDS)
      for (const b of PRESET_IDS) {
        if (a === b) continue;
        const { scheduler: s } = pageRide('thesis-s1-flat', { ...defaultState(), preset: a });
        try {
          for (let k = 0; k < 40; k++) s.step();
          s.setInputs(presetSettings(b), b);
          s.step();
          expect(s.status, `${a} → ${b}`).toBe('running');
        } finally {
          s.destroy();
        }
      }
  });
});

describe('plant_set_many: several settings as one change', () => {
  const proto = { ...presetSettings('prototype'), model_variant: 2 };
  const flat = roadOfRoute(loadLibraryRoute('thesis-s1-flat'));

  function riding(): Plant {
    const p = MODELS.road.create(core, proto);
    p.setGradeTable(flat.grade.distance_m, flat.grade.angle_rad);
    p.reset();
    p.advanceFixed(0.05, 400);
    expect(p.status).toBe('running');
    return p;
  }

  it('one setting through the batch is bit for bit plant_set', () => {
    const a = riding();
    const b = riding();
    try {
      a.set('rider_mass_kg', 90);
      b.setMany({ rider_mass_kg: 90 });
      a.advanceFixed(0.05, 400);
      b.advanceFixed(0.05, 400);
      expectSameBits(b.outputs.slice(), a.outputs.slice());
    } finally {
      a.destroy();
      b.destroy();
    }
  });

  it('the 750 W hub back to the prototype: one setting at a time trips the cut-off on the half-changed pack, one batch does not', () => {
    const hub = presetSettings('hub-750w-52v');
    const prototype = presetSettings('prototype');
    const oneByOne = riding();
    const batch = riding();
    try {
      for (const p of [oneByOne, batch]) p.setMany(hub);
      expect(batch.status).toBe('running');
      // Table order, as the scheduler wrote them before: the 43.6 V cut-off and VRLA chemistry arrive
      // while the pack still has the hub's 14 cells (about 29 V).
      for (const [name, v] of Object.entries(prototype)) oneByOne.set(name as SettingName, v!);
      expect(oneByOne.status).toBe('voltage-low');
      batch.setMany(prototype);
      expect(batch.status).toBe('running');
      expect(batch.read('voltage_v')).toBeGreaterThan(prototype.stop_below_v!);
    } finally {
      oneByOne.destroy();
      batch.destroy();
    }
  });

  it('all or nothing: a refused value stores none of the batch and names its field', () => {
    const p = riding();
    try {
      const before = p.settingValues[0];
      const mass = p.get('rider_mass_kg');
      expect(() => p.setMany({ rider_mass_kg: 95, battery_series_cells: 2.5 })).toThrow(PlantInputError);
      expect(() => p.setMany({ rider_mass_kg: 95, battery_series_cells: 2.5 })).toThrow(/battery_series_cells: 2.5 is not a whole number/);
      expect(p.get('rider_mass_kg')).toBe(mass);
      expect(p.settingValues[0]).toBe(before);
      expect(p.status).toBe('running');
    } finally {
      p.destroy();
    }
  });

  it('cross-field rules judge the combination as a whole: a band moved past its old edge in one batch is taken', () => {
    const p = riding();
    try {
      expect(() => p.set('rider_cadence_lo_rpm', 95)).toThrow(/must be below rider_cadence_hi_rpm \(90 rpm\)/);
      p.setMany({ rider_cadence_lo_rpm: 95, rider_cadence_hi_rpm: 120 });
      expect(p.get('rider_cadence_lo_rpm')).toBe(95);
      expect(p.get('rider_cadence_hi_rpm')).toBe(120);
      expect(() => p.setMany({ rider_cadence_lo_rpm: 130, rider_cadence_hi_rpm: 125 })).toThrow(/rider_cadence_lo_rpm: 130 rpm must be below/);
      expect(p.get('rider_cadence_lo_rpm')).toBe(95);
    } finally {
      p.destroy();
    }
  });
});

describe('setInputs judges a change against the ride it goes into', () => {
  const flat = roadOfRoute(loadLibraryRoute('thesis-s1-flat'));
  const settings = { ...presetSettings('prototype'), model_variant: 2, rider_cadence_lo_rpm: 70, rider_cadence_hi_rpm: 120 } as Settings;

  it("the ride's own cadence band, not the table's, bounds a new lower edge; a refusal names the field and queues nothing", () => {
    const s = new RideScheduler(core, { ...flat, settings, model: 'road', preset: 'prototype' });
    try {
      s.step();
      s.setInputs({ rider_cadence_lo_rpm: 95 }); // below the ride's 120 rpm (the table's default top is 90)
      expect(s.pendingInputs()).toEqual({ rider_cadence_lo_rpm: 95 });
      expect(() => s.setInputs({ rider_cadence_hi_rpm: 90, rider_mass_kg: 80 })).toThrow(
        expect.objectContaining({ field: 'rider_cadence_lo_rpm', message: expect.stringMatching(/95 rpm must be below rider_cadence_hi_rpm \(90 rpm\)/) }),
      );
      expect(s.pendingInputs()).toEqual({ rider_cadence_lo_rpm: 95 });
      s.step();
      expect(s.settings().rider_cadence_lo_rpm).toBe(95);
      expect(s.status).toBe('running');
    } finally {
      s.destroy();
    }
  });
});

describe('a real cut-off still stops the ride', () => {
  const flat = roadOfRoute(loadLibraryRoute('thesis-s1-flat'));
  const proto = { ...presetSettings('prototype'), model_variant: 2 } as Settings;

  function ridingScheduler(): RideScheduler {
    const s = new RideScheduler(core, { ...flat, settings: proto, model: 'road', preset: 'prototype' });
    for (let k = 0; k < 400; k++) s.step();
    expect(s.status).toBe('running');
    return s;
  }

  it('the cut-off raised above the voltage mid-ride: voltage-low at once, the readout below the new cut-off', () => {
    const s = ridingScheduler();
    try {
      const v = s.outputs[V];
      const t = s.time_s;
      s.setInputs({ stop_below_v: v + 1 });
      s.step();
      expect(s.status).toBe('voltage-low');
      expect(s.time_s).toBe(t);
      expect(s.outputs[V]).toBeLessThan(s.settings().stop_below_v);
    } finally {
      s.destroy();
    }
  });

  it('a smaller battery whose loaded voltage is under the cut-off stops the ride, honestly', () => {
    const s = ridingScheduler();
    try {
      s.setInputs({ battery_series_cells: 20 }); // 20 VRLA cells: at most 42.9 V, under 43.6 V
      s.step();
      expect(s.status).toBe('voltage-low');
      expect(s.outputs[V]).toBeLessThan(43.6);
    } finally {
      s.destroy();
    }
  });

  it('a battery change that stays above the cut-off rides on, and the cut-off then ends it where it is crossed', () => {
    const s = ridingScheduler();
    try {
      s.setInputs({ battery_capacity_ah: 1 });
      s.step();
      expect(s.status).toBe('running');
      s.runToEnd();
      expect(s.status).toBe('voltage-low');
      expect(s.outputs[V]).toBeCloseTo(43.6, 6);
    } finally {
      s.destroy();
    }
  });
});
