/**
 * Every setting of the dashboard, kept across reloads (localStorage) and shareable
 * (the URL hash). Plant settings are keyed by the plant's own names (native/plant.h),
 * per model, as edits over the model's base (its preset, or the table default), so a
 * new setting in the C table needs nothing here.
 *
 * Whatever is read back is checked field by field against the settings table's
 * ranges: a bad or stale value falls back to its base and is reported in `notes`,
 * never dropped silently. State saved by the first dashboard (flat keys, rider mass in
 * kg, a thesis model_variant) is migrated.
 *
 * A saved custom route is only checked for shape here (O(points)); the page then
 * rebuilds it in the route Worker with the importer's limits and RESTORE_BUDGET_MS
 * (routeImportClient.ts), and if that fails the page starts on the default route
 * and says what it dropped (main.ts selectRoute).
 */
import { SETTINGS } from '../sim/plantLayout.generated.ts';
import type { SettingName } from '../sim/plant.ts';
import { DEFAULT_MODEL, DEFAULT_PRESET, MODELS, modelByVariant, presetById, type ModelId } from './bike/catalog.ts';
import type { UnitSystem } from './unitSystem.ts';

export interface StoredRoute {
  name: string;
  /** [lat_deg, lon_deg, elevation_m or null]. */
  points: [number, number, number | null][];
}

/** What the user placed along a route: stop signs and surfaces (each from a distance to the next one). */
export interface RouteFeatures {
  stops_m: number[];
  surfaces: { from_m: number; surface: string }[];
}

export type SettingEdits = Partial<Record<SettingName, number>>;

export interface DashboardState {
  units: UnitSystem;
  routeId: string;
  model: ModelId;
  /** The road model's preset; its values are the base the road edits apply to. */
  preset: string;
  /** The user's edits, per model, by setting name. */
  settings: Record<ModelId, SettingEdits>;
  warp: number;
  xAxis: 'time' | 'distance';
  /** Width of the moving window that smooths a custom route's grade (docs/elevation.md). */
  grade_window_m: number;
  /** A drawn or imported route, when routeId is "custom". */
  custom?: StoredRoute;
  /** Stops and surfaces per route id ("custom" for the drawn or imported one). */
  features: Record<string, RouteFeatures>;
}

export interface LoadedState {
  state: DashboardState;
  /** One line per value that was refused and replaced, naming it. */
  notes: string[];
}

const emptyEdits = (): Record<ModelId, SettingEdits> => ({ road: {}, thesis: {}, corrected: {} });

export const DEFAULT_STATE: DashboardState = {
  units: 'imperial',
  routeId: 'thesis-s1-flat',
  model: DEFAULT_MODEL,
  preset: DEFAULT_PRESET,
  settings: emptyEdits(),
  warp: 100,
  xAxis: 'time',
  grade_window_m: 200,
  features: {},
};

export const defaultState = (): DashboardState => ({ ...DEFAULT_STATE, settings: emptyEdits(), features: {} });

const STORAGE_KEY = 'ebike-dashboard/v2';
const OLD_STORAGE_KEY = 'ebike-dashboard/v1';
/** Routes longer than this are thinned before they are stored (localStorage holds a few MB). */
export const MAX_STORED_POINTS = 5000;
/** A share link carries a custom route only up to this many points. */
export const MAX_SHARED_POINTS = 400;
/** Stop signs per route: a ride with more is not one a page can show. */
export const MAX_STOPS = 200;

const ROW = new Map<string, (typeof SETTINGS)[number]>(SETTINGS.map((s) => [s.name, s]));
const isModel = (v: unknown): v is ModelId => MODELS.some((m) => m.id === v);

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

/** One model's edits: each must name a setting of that model and lie in its range. */
function checkEdits(model: ModelId, raw: unknown, notes: string[]): SettingEdits {
  const out: SettingEdits = {};
  if (typeof raw !== 'object' || raw === null) return out;
  const names = new Set(MODELS.find((m) => m.id === model)!.settings.map((s) => s.name));
  for (const [name, value] of Object.entries(raw as Record<string, unknown>)) {
    const row = ROW.get(name);
    if (!row || !names.has(row.name)) {
      notes.push(`${name}: not a setting of the ${model} model; ignored`);
    } else if (typeof value !== 'number' || !Number.isFinite(value) || value < row.min || value > row.max) {
      notes.push(`${name}: ${JSON.stringify(value)} is outside ${row.min} to ${row.max} ${row.unit}; the default is used`);
    } else {
      out[row.name] = value;
    }
  }
  return out;
}

function checkFeatures(raw: unknown, notes: string[]): Record<string, RouteFeatures> {
  const out: Record<string, RouteFeatures> = {};
  if (typeof raw !== 'object' || raw === null) return out;
  for (const [id, f] of Object.entries(raw as Record<string, unknown>)) {
    const r = (typeof f === 'object' && f !== null ? f : {}) as Record<string, unknown>;
    const stops = Array.isArray(r.stops_m) ? r.stops_m : [];
    const stops_m = stops.filter((x): x is number => typeof x === 'number' && Number.isFinite(x) && x >= 0).sort((a, b) => a - b).slice(0, MAX_STOPS);
    if (stops_m.length !== stops.length) notes.push(`stop signs on ${id}: ${stops.length - stops_m.length} not at a distance ≥ 0; dropped`);
    const surfaces = (Array.isArray(r.surfaces) ? r.surfaces : []).filter(
      (s): s is RouteFeatures['surfaces'][number] =>
        typeof s === 'object' && s !== null && typeof s.from_m === 'number' && Number.isFinite(s.from_m) && s.from_m >= 0 && typeof s.surface === 'string',
    );
    surfaces.sort((a, b) => a.from_m - b.from_m);
    out[id] = { stops_m, surfaces: surfaces.map((s) => ({ from_m: s.from_m, surface: s.surface })) };
  }
  return out;
}

/** The first dashboard's flat keys: a thesis ride with the rider's mass in kg (sent as kg × 9.81 N). */
function migrateV1(s: Record<string, unknown>, notes: string[]): Pick<DashboardState, 'model' | 'settings'> {
  const model = modelByVariant(num(s.model_variant, 0, 1, 0))?.id ?? 'thesis';
  const edits: Record<string, unknown> = {};
  for (const key of ['drive_mode', 'gear_ratio', 'pedal_torque_nm', 'start_voltage_v']) if (key in s) edits[key] = s[key];
  if (typeof s.rider_mass_kg === 'number') {
    const weight_n = s.rider_mass_kg * 9.81;
    // The old default, 700 N shown as 71.36 kg, is the table's 700 N.
    if (Math.abs(weight_n - 700) > 0.1) edits.rider_weight_n = weight_n;
  }
  const settings = emptyEdits();
  settings[model] = checkEdits(model, edits, notes);
  return { model, settings };
}

export function checkStateWithNotes(raw: unknown): LoadedState {
  const d = defaultState();
  const notes: string[] = [];
  if (typeof raw !== 'object' || raw === null) return { state: d, notes };
  const s = raw as Record<string, unknown>;
  const custom = checkRoute(s.custom);
  if (s.routeId === 'custom' && !custom) {
    notes.push(`the saved custom route is ${s.custom === undefined ? 'missing' : 'not a list of [lat, lon, elevation] points'}; the default route ${d.routeId} is used`);
  }
  const routeId = typeof s.routeId === 'string' && (s.routeId !== 'custom' || custom) ? s.routeId : d.routeId;
  let model: ModelId;
  let settings: Record<ModelId, SettingEdits>;
  if (typeof s.settings === 'object' && s.settings !== null) {
    if (s.model !== undefined && !isModel(s.model)) notes.push(`model: ${JSON.stringify(s.model)} is not one of ${MODELS.map((m) => m.id).join(', ')}; ${d.model} is used`);
    model = isModel(s.model) ? s.model : d.model;
    const raw = s.settings as Record<string, unknown>;
    settings = emptyEdits();
    for (const m of MODELS) settings[m.id] = checkEdits(m.id, raw[m.id], notes);
  } else {
    ({ model, settings } = 'model_variant' in s || 'drive_mode' in s ? migrateV1(s, notes) : { model: d.model, settings: d.settings });
  }
  let preset = typeof s.preset === 'string' ? s.preset : d.preset;
  if (!presetById(preset)) {
    notes.push(`preset: "${preset}" is not a known preset; ${d.preset} is used`);
    preset = d.preset;
  }
  return {
    state: {
      units: s.units === 'si' || s.units === 'imperial' ? s.units : d.units,
      routeId,
      model,
      preset,
      settings,
      warp: num(s.warp, 1, 1000, d.warp),
      xAxis: s.xAxis === 'distance' ? 'distance' : 'time',
      grade_window_m: num(s.grade_window_m, 0, 5000, d.grade_window_m),
      custom: routeId === 'custom' ? custom : undefined,
      features: checkFeatures(s.features, notes),
    },
    notes,
  };
}

export const checkState = (raw: unknown): DashboardState => checkStateWithNotes(raw).state;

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

export function loadStateWithNotes(hash: string, storage: Storage = localStorage): LoadedState {
  const shared = decodeShareWithNotes(hash);
  if (shared) return shared;
  try {
    const text = storage.getItem(STORAGE_KEY) ?? storage.getItem(OLD_STORAGE_KEY);
    return text ? checkStateWithNotes(JSON.parse(text)) : { state: defaultState(), notes: [] };
  } catch {
    return { state: defaultState(), notes: ['the saved settings could not be read; the defaults are used'] };
  }
}

export const loadState = (hash: string, storage: Storage = localStorage): DashboardState => loadStateWithNotes(hash, storage).state;

const toBase64Url = (text: string): string =>
  btoa(String.fromCharCode(...new TextEncoder().encode(text))).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
const fromBase64Url = (b64: string): string =>
  new TextDecoder().decode(Uint8Array.from(atob(b64.replace(/-/g, '+').replace(/_/g, '/')), (c) => c.charCodeAt(0)));

/** The hash part of a share link; a custom route is thinned to MAX_SHARED_POINTS. */
export function encodeShare(state: DashboardState): string {
  const shared = state.custom ? { ...state, custom: { ...state.custom, points: thinPoints(state.custom.points, MAX_SHARED_POINTS) } } : state;
  return `#s=${toBase64Url(JSON.stringify(shared))}`;
}

export function decodeShareWithNotes(hash: string): LoadedState | undefined {
  const m = /^#s=([A-Za-z0-9_-]+)$/.exec(hash);
  if (!m) return undefined;
  try {
    return checkStateWithNotes(JSON.parse(fromBase64Url(m[1])));
  } catch {
    return { state: defaultState(), notes: ['the share link could not be read; the defaults are used'] };
  }
}

export const decodeShare = (hash: string): DashboardState | undefined => decodeShareWithNotes(hash)?.state;
