/**
 * The models and presets the Bike section offers, read from src/sim (models.ts,
 * presets.ts): the one place src/ui learns them, so a model or preset added there
 * needs nothing in the page.
 */
import { DEFAULT_MODEL_ID, MODEL_IDS, MODELS as SIM_MODELS, type ModelDescription, type ModelId, type SettingInfo } from '../../sim/models.ts';
import { DEFAULT_PRESET_ID, PRESETS as SIM_PRESETS, presetSource, type Preset } from '../../sim/presets.ts';
import type { SettingName } from '../../sim/plant.ts';

export type { ModelId };
export type SettingRow = SettingInfo;
export type ModelChoice = ModelDescription;
export type PresetChoice = Preset;

/** Road first: it is the default, the thesis variants one choice away. */
export const MODELS: readonly ModelChoice[] = [...MODEL_IDS].sort((a, b) => Number(b === 'road') - Number(a === 'road')).map((id) => SIM_MODELS[id]);
export const DEFAULT_MODEL: ModelId = DEFAULT_MODEL_ID;
export const modelById = (id: ModelId): ModelChoice => SIM_MODELS[id];
export const modelByVariant = (variant: number): ModelChoice | undefined => MODELS.find((m) => m.variant === variant);

export const PRESETS: readonly PresetChoice[] = SIM_PRESETS;
export const DEFAULT_PRESET: string = DEFAULT_PRESET_ID;
export const presetById = (id: string): PresetChoice | undefined => PRESETS.find((p) => p.id === id);

/** The value a setting has before the user edits it: the preset's (road), else the table's default. */
export function baseValue(model: ModelId, preset: string, row: SettingRow): number {
  const fromPreset = model === 'road' ? presetById(preset)?.settings[row.name as SettingName] : undefined;
  return fromPreset ?? row.default;
}

/** Where a setting's base value comes from: the preset's source (road), else the table's description. */
export function sourceOf(model: ModelId, preset: string, row: SettingRow): string {
  const fromPreset = model === 'road' && presetById(preset) ? presetSource(preset, row.name as SettingName) : undefined;
  return fromPreset ?? row.description;
}
