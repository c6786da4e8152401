/**
 * Every setting of the dashboard, kept across reloads (localStorage) and shareable
 * (the URL hash). Whatever is read back is checked field by field: a bad or stale
 * value falls back to its default instead of breaking the page.
 */
import type { UnitSystem } from './unitSystem.ts';

export interface StoredRoute {
  name: string;
  /** [lat_deg, lon_deg, elevation_m or null]. */
  points: [number, number, number | null][];
}

export interface DashboardState {
  units: UnitSystem;
  routeId: string;
  drive_mode: number;
  rider_mass_kg: number;
  gear_ratio: number;
  pedal_torque_nm: number;
  start_voltage_v: number;
  model_variant: number;
  warp: number;
  xAxis: 'time' | 'distance';
  /** Width of the moving window that smooths a custom route's grade (docs/elevation.md). */
  grade_window_m: number;
  /** A drawn or imported route, when routeId is "custom". */
  custom?: StoredRoute;
}

const GRAVITY_MPS2 = 9.81;

export const DEFAULT_STATE: DashboardState = {
  units: 'imperial',
  routeId: 'thesis-s1-flat',
  drive_mode: 0,
  // The thesis's "70 kg" rider is 700 N.
  rider_mass_kg: Math.round((700 / GRAVITY_MPS2) * 100) / 100,
  gear_ratio: 1.4,
  pedal_torque_nm: 0,
  start_voltage_v: 50,
  model_variant: 0,
  warp: 100,
  xAxis: 'time',
  grade_window_m: 200,
};

const STORAGE_KEY = 'ebike-dashboard/v1';
/** Routes longer than this are thinned before they are stored (localStorage holds a few MB). */
export const MAX_STORED_POINTS = 5000;
/** A share link carries a custom route only up to this many points. */
export const MAX_SHARED_POINTS = 400;

const num = (v: unknown, lo: number, hi: number, d: number): number =>
  typeof v === 'number' && Number.isFinite(v) && v >= lo && v <= hi ? v : d;

function checkRoute(v: unknown): StoredRoute | undefined {
  if (typeof v !== 'object' || v === null) return undefined;
  const r = v as Record<string, unknown>;
  if (typeof r.name !== 'string' || !Array.isArray(r.points) || r.points.length < 2) return undefined;
  const ok = r.points.every(
    (p) =>
      Array.isArray(p) &&
      p.length === 3 &&
      Number.isFinite(p[0]) &&
      Number.isFinite(p[1]) &&
      Math.abs(p[0]) <= 90 &&
      Math.abs(p[1]) <= 180 &&
      (p[2] === null || Number.isFinite(p[2])),
  );
  return ok ? { name: r.name, points: r.points as StoredRoute['points'] } : undefined;
}

export function checkState(raw: unknown): DashboardState {
  const d = DEFAULT_STATE;
  if (typeof raw !== 'object' || raw === null) return { ...d };
  const s = raw as Record<string, unknown>;
  const custom = checkRoute(s.custom);
  const routeId = typeof s.routeId === 'string' && (s.routeId !== 'custom' || custom) ? s.routeId : d.routeId;
  return {
    units: s.units === 'si' || s.units === 'imperial' ? s.units : d.units,
    routeId,
    drive_mode: num(s.drive_mode, 0, 2, d.drive_mode) | 0,
    rider_mass_kg: num(s.rider_mass_kg, 0, 500, d.rider_mass_kg),
    gear_ratio: num(s.gear_ratio, 1.2, 4.6, d.gear_ratio),
    pedal_torque_nm: num(s.pedal_torque_nm, 0, 200, d.pedal_torque_nm),
    start_voltage_v: num(s.start_voltage_v, 0, 200, d.start_voltage_v),
    model_variant: num(s.model_variant, 0, 1, d.model_variant) | 0,
    warp: num(s.warp, 1, 1000, d.warp),
    xAxis: s.xAxis === 'distance' ? 'distance' : 'time',
    grade_window_m: num(s.grade_window_m, 0, 5000, d.grade_window_m),
    custom: routeId === 'custom' ? custom : undefined,
  };
}

/** Every n-th point, keeping the ends, so that at most max remain. */
export function thinPoints<T>(points: T[], max: number): T[] {
  if (points.length <= max) return points;
  const step = (points.length - 1) / (max - 1);
  return Array.from({ length: max }, (_, k) => points[Math.round(k * step)]);
}

export function saveState(state: DashboardState, storage: Storage = localStorage): void {
  const stored = state.custom ? { ...state, custom: { ...state.custom, points: thinPoints(state.custom.points, MAX_STORED_POINTS) } } : state;
  try {
    storage.setItem(STORAGE_KEY, JSON.stringify(stored));
  } catch {
    // Private mode or a full quota: the page works on, only the reload memory is lost.
  }
}

export function loadState(hash: string, storage: Storage = localStorage): DashboardState {
  const shared = decodeShare(hash);
  if (shared) return shared;
  try {
    const text = storage.getItem(STORAGE_KEY);
    return text ? checkState(JSON.parse(text)) : { ...DEFAULT_STATE };
  } catch {
    return { ...DEFAULT_STATE };
  }
}

const toBase64Url = (text: string): string =>
  btoa(String.fromCharCode(...new TextEncoder().encode(text))).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
const fromBase64Url = (b64: string): string =>
  new TextDecoder().decode(Uint8Array.from(atob(b64.replace(/-/g, '+').replace(/_/g, '/')), (c) => c.charCodeAt(0)));

/** The hash part of a share link; a custom route is thinned to MAX_SHARED_POINTS. */
export function encodeShare(state: DashboardState): string {
  const shared = state.custom ? { ...state, custom: { ...state.custom, points: thinPoints(state.custom.points, MAX_SHARED_POINTS) } } : state;
  return `#s=${toBase64Url(JSON.stringify(shared))}`;
}

export function decodeShare(hash: string): DashboardState | undefined {
  const m = /^#s=([A-Za-z0-9_-]+)$/.exec(hash);
  if (!m) return undefined;
  try {
    return checkState(JSON.parse(fromBase64Url(m[1])));
  } catch {
    return undefined;
  }
}
