/**
 * The plant settings a ride uses, from the dashboard state: every setting of the
 * chosen model, the user's edit over the preset's (road) or table's value. Pure, so
 * the summary, the compare table and the tests read the same numbers the plant gets.
 */
import { PRESET_SETTING_NAMES } from '../../sim/presets.ts';
import type { SettingName, Settings } from '../../sim/plant.ts';
import type { DashboardState, SettingEdits } from '../dashboardState.ts';
import { baseValue, modelById, type ModelId } from './catalog.ts';

/** Set by the dashboard itself, never a field: the model selector and the route's end. */
export const PAGE_OWNED = new Set<string>(['model_variant', 'max_distance_m']);

export function effectiveValues(state: Pick<DashboardState, 'model' | 'preset' | 'settings'>): Record<string, number> {
  const model = modelById(state.model);
  const edits = state.settings[state.model];
  const out: Record<string, number> = {};
  for (const row of model.settings) out[row.name] = edits[row.name as SettingName] ?? baseValue(state.model, state.preset, row);
  return out;
}

export function plantSettings(state: Pick<DashboardState, 'model' | 'preset' | 'settings'>, routeLength_m: number | undefined): Settings {
  const values = effectiveValues(state);
  return { ...values, model_variant: modelById(state.model).variant, max_distance_m: routeLength_m ?? 1e9 } as Settings;
}

/** The preset's values the user changed (road only): a non-empty list marks it "modified". */
export function presetEdits(state: Pick<DashboardState, 'model' | 'preset' | 'settings'>): SettingName[] {
  if (state.model !== 'road') return [];
  const model = modelById('road');
  const edits = state.settings.road;
  return model.settings
    .filter((row) => PRESET_SETTING_NAMES.includes(row.name as SettingName))
    .filter((row) => {
      const v = edits[row.name as SettingName];
      return v !== undefined && v !== baseValue('road', state.preset, row);
    })
    .map((row) => row.name as SettingName);
}

/** A new preset: its bike replaces the edits of the bike's settings; the rider and weather edits stay. */
export function withPreset(edits: SettingEdits, _model: ModelId): SettingEdits {
  const out: SettingEdits = {};
  for (const [name, v] of Object.entries(edits)) if (!PRESET_SETTING_NAMES.includes(name as SettingName)) out[name as SettingName] = v;
  return out;
}
