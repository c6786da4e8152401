/** The dashboard's remembered and shared state: what goes in comes out, and junk falls back, with a note naming it. */
import { describe, expect, it } from 'vitest';
import { SETTINGS } from '../src/sim/plantLayout.generated.ts';
import {
  checkStateWithNotes,
  decodeShare,
  defaultState,
  DEFAULT_STATE,
  encodeShare,
  loadState,
  loadStateWithNotes,
  MAX_SHARED_POINTS,
  saveState,
  thinPoints,
} from '../src/ui/dashboardState.ts';

class MemoryStorage {
  private m = new Map<string, string>();
  getItem = (k: string) => this.m.get(k) ?? null;
  setItem = (k: string, v: string) => void this.m.set(k, v);
}

const custom = { name: 'Euclid Ave', points: Array.from({ length: 1000 }, (_, k) => [41.5 + k * 1e-4, -81.6, 200 + k * 0.01] as [number, number, number]) };
const row = (name: string) => SETTINGS.find((s) => s.name === name)!;

describe('dashboard state', () => {
  it('starts on the road model with the prototype preset', () => {
    expect(DEFAULT_STATE.model).toBe('road');
    expect(DEFAULT_STATE.preset).toBe('prototype');
  });

  it('a share link round-trips every setting, stop and surface, and thins a long custom route', () => {
    const state = {
      ...defaultState(),
      routeId: 'custom',
      units: 'si' as const,
      custom,
      settings: { road: { cda_m2: 0.4, drive_mode: 1 }, thesis: { gear_ratio: 2.2 }, corrected: {} },
      features: { custom: { stops_m: [100, 2500], surfaces: [{ from_m: 0, surface: 'gravel' }] } },
    };
    const back = decodeShare(encodeShare(state))!;
    expect({ ...back, custom: undefined }).toEqual({ ...state, custom: undefined });
    expect(back.custom!.points.length).toBe(MAX_SHARED_POINTS);
    expect(back.custom!.points[0]).toEqual(custom.points[0]);
    expect(back.custom!.points[MAX_SHARED_POINTS - 1]).toEqual(custom.points[999]);
  });

  it('reload keeps what was saved; a share link wins over it', () => {
    const storage = new MemoryStorage() as unknown as Storage;
    saveState({ ...defaultState(), settings: { road: { gear_ratio: 3 }, thesis: {}, corrected: {} } }, storage);
    expect(loadState('', storage).settings.road.gear_ratio).toBe(3);
    const shared = encodeShare({ ...defaultState(), settings: { road: { gear_ratio: 4 }, thesis: {}, corrected: {} } });
    expect(loadState(shared, storage).settings.road.gear_ratio).toBe(4);
  });

  it('a value outside its setting range falls back, with a note naming the setting and its range', () => {
    const cda = row('cda_m2');
    const { state, notes } = checkStateWithNotes({
      model: 'road',
      settings: { road: { cda_m2: -1, gear_ratio: 2, bogus_setting: 3, alpha_nm_per_a: 5 }, thesis: { rider_weight_n: 'heavy' } },
    });
    expect(state.settings.road).toEqual({ gear_ratio: 2 });
    expect(state.settings.thesis).toEqual({});
    expect(notes.find((n) => n.startsWith('cda_m2'))).toContain(`${cda.min} to ${cda.max}`);
    expect(notes.some((n) => n.startsWith('bogus_setting'))).toBe(true);
    // alpha belongs to the thesis plant, not the road model.
    expect(notes.some((n) => n.startsWith('alpha_nm_per_a'))).toBe(true);
    expect(notes.some((n) => n.startsWith('rider_weight_n'))).toBe(true);
  });

  it('other bad fields fall back to their defaults', () => {
    const { state, notes } = checkStateWithNotes({ units: 'furlongs', model: 'steam', preset: 'penny-farthing', settings: {}, warp: 'fast', routeId: 'custom', custom: { name: 'x', points: [[95, 0, null]] } });
    expect(state.units).toBe(DEFAULT_STATE.units);
    expect(state.model).toBe(DEFAULT_STATE.model);
    expect(state.preset).toBe(DEFAULT_STATE.preset);
    expect(state.warp).toBe(DEFAULT_STATE.warp);
    expect(state.routeId).toBe(DEFAULT_STATE.routeId); // a custom route that does not check out is dropped
    expect(notes).toContain(`the saved custom route is not a list of [lat, lon, elevation] points; the default route ${DEFAULT_STATE.routeId} is used`);
    expect(notes.some((n) => n.startsWith('model'))).toBe(true);
    expect(notes.some((n) => n.startsWith('preset'))).toBe(true);
    expect(decodeShare('#s=e30')).toEqual(checkStateWithNotes({}).state);
    expect(loadStateWithNotes('#s=AAAA', new MemoryStorage() as unknown as Storage).notes.length).toBe(1);
  });

  it('migrates the first dashboard: its thesis ride, the rider mass in kg sent as kg × 9.81 N', () => {
    const storage = new MemoryStorage() as unknown as Storage;
    storage.setItem('ebike-dashboard/v1', JSON.stringify({ units: 'si', routeId: 'thesis-s2', drive_mode: 1, rider_mass_kg: 80, gear_ratio: 2.2, pedal_torque_nm: 0, start_voltage_v: 48, model_variant: 1, warp: 10, xAxis: 'time', grade_window_m: 200 }));
    const s = loadState('', storage);
    expect(s.model).toBe('corrected');
    expect(s.routeId).toBe('thesis-s2');
    expect(s.settings.corrected.drive_mode).toBe(1);
    expect(s.settings.corrected.gear_ratio).toBe(2.2);
    expect(s.settings.corrected.start_voltage_v).toBe(48);
    expect(s.settings.corrected.rider_weight_n).toBeCloseTo(80 * 9.81, 9);
    // The old default (700 N shown as 71.36 kg) stays the table's 700 N, not 700.04 N.
    const old = loadState('', Object.assign(new MemoryStorage(), {}) as unknown as Storage);
    expect(old.model).toBe('road');
    storage.setItem('ebike-dashboard/v1', JSON.stringify({ rider_mass_kg: 71.36, model_variant: 0, drive_mode: 0 }));
    expect(loadState('', storage).settings.thesis.rider_weight_n).toBeUndefined();
  });

  it('stop signs are kept sorted and non-negative', () => {
    const { state, notes } = checkStateWithNotes({ features: { 'thesis-s3': { stops_m: [900, -5, 'x', 100], surfaces: [] } } });
    expect(state.features['thesis-s3'].stops_m).toEqual([100, 900]);
    expect(notes.length).toBe(1);
  });

  it('thinning keeps both ends', () => {
    expect(thinPoints([1, 2, 3, 4, 5, 6, 7], 3)).toEqual([1, 4, 7]);
  });
});
