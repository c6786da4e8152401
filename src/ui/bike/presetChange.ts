/**
 * A preset chosen on the page: the dashboard state it leaves and, mid-ride, the one batch of
 * inputs the ride gets. Pure, so a Node test sends the scheduler exactly what the page sends.
 *
 * The batch is every setting the preset owns (PRESET_SETTING_NAMES) at its new effective value,
 * in one setInputs call: the scheduler writes it to the plant as one change (plant_set_many), so
 * no stop rule ever sees half of the old bike with half of the new one.
 */
import { PRESET_SETTING_NAMES } from '../../sim/presets.ts';
import type { Settings } from '../../sim/plant.ts';
import type { DashboardState } from '../dashboardState.ts';
import { presetById } from './catalog.ts';
import { effectiveValues, withPreset } from './rideSettings.ts';

export interface PresetChange {
  state: DashboardState;
  /** The preset's settings at their new values, for RideScheduler.setInputs(inputs, id). */
  inputs: Settings;
}

/** undefined for an unknown preset id (the page ignores it). */
export function presetChange(state: DashboardState, id: string): PresetChange | undefined {
  if (!presetById(id)) return undefined;
  const next: DashboardState = { ...state, preset: id, settings: { ...state.settings, road: withPreset(state.settings.road, 'road') } };
  const values = effectiveValues(next);
  const inputs = Object.fromEntries(PRESET_SETTING_NAMES.filter((n) => n in values).map((n) => [n, values[n]])) as Settings;
  return { state: next, inputs };
}
