/** The dashboard's remembered and shared state: what goes in comes out, and junk falls back to defaults. */
import { describe, expect, it } from 'vitest';
import { checkState, decodeShare, DEFAULT_STATE, encodeShare, loadState, MAX_SHARED_POINTS, saveState, thinPoints } from '../src/ui/dashboardState.ts';

class MemoryStorage {
  private m = new Map<string, string>();
  getItem = (k: string) => this.m.get(k) ?? null;
  setItem = (k: string, v: string) => void this.m.set(k, v);
}

const custom = { name: 'Euclid Ave', points: Array.from({ length: 1000 }, (_, k) => [41.5 + k * 1e-4, -81.6, 200 + k * 0.01] as [number, number, number]) };

describe('dashboard state', () => {
  it('a share link round-trips every setting and thins a long custom route', () => {
    const state = { ...DEFAULT_STATE, routeId: 'custom', drive_mode: 1, gear_ratio: 2.2, rider_mass_kg: 80, units: 'si' as const, custom };
    const back = decodeShare(encodeShare(state))!;
    expect({ ...back, custom: undefined }).toEqual({ ...state, custom: undefined });
    expect(back.custom!.points.length).toBe(MAX_SHARED_POINTS);
    expect(back.custom!.points[0]).toEqual(custom.points[0]);
    expect(back.custom!.points[MAX_SHARED_POINTS - 1]).toEqual(custom.points[999]);
  });

  it('reload keeps what was saved; a share link wins over it', () => {
    const storage = new MemoryStorage() as unknown as Storage;
    saveState({ ...DEFAULT_STATE, gear_ratio: 3 }, storage);
    expect(loadState('', storage).gear_ratio).toBe(3);
    expect(loadState(encodeShare({ ...DEFAULT_STATE, gear_ratio: 4 }), storage).gear_ratio).toBe(4);
  });

  it('bad or stale values fall back to their defaults, field by field', () => {
    const s = checkState({ units: 'furlongs', gear_ratio: 9, rider_mass_kg: -3, drive_mode: 1, warp: 'fast', routeId: 'custom', custom: { name: 'x', points: [[95, 0, null]] } });
    expect(s.units).toBe(DEFAULT_STATE.units);
    expect(s.gear_ratio).toBe(DEFAULT_STATE.gear_ratio);
    expect(s.rider_mass_kg).toBe(DEFAULT_STATE.rider_mass_kg);
    expect(s.warp).toBe(DEFAULT_STATE.warp);
    expect(s.drive_mode).toBe(1);
    expect(s.routeId).toBe(DEFAULT_STATE.routeId); // a custom route that does not check out is dropped
    expect(decodeShare('#s=not-base64!')).toBeUndefined();
    expect(decodeShare('#s=e30')).toEqual(checkState({}));
  });

  it('thinning keeps both ends', () => {
    expect(thinPoints([1, 2, 3, 4, 5, 6, 7], 3)).toEqual([1, 4, 7]);
  });
});
