/**
 * The plant settings of a ride as the CLI's single run and every sweep point build them, in one
 * place so both give the same ride bit for bit:
 *   thesis variants: the scenario's settings, model_variant, then the user's;
 *   road model: the preset's bike, the scenario's drive mode and gear (its road is the route),
 *   then the user's. A strategy's settings go last (strategyPlan.ts).
 * A road ride's rest voltage becomes start_soc on the pack's open-circuit curve.
 */
import { socForRestVoltage } from '../battery.ts';
import { MODELS, type ModelDescription } from '../models.ts';
import type { Settings } from '../plant.ts';
import { presetSettings, type PresetId } from '../presets.ts';
import type { Scenario } from '../scenarios.ts';
import type { EbikeCore } from '../wasm/ebikeCore.ts';

/** With the road model, a thesis scenario gives its road and the rider's mode and gear; the bike is the preset's. */
export const SCENARIO_SETTINGS_FOR_ROAD = ['drive_mode', 'gear_ratio'] as const;

export function rideSettings(model: ModelDescription, preset: PresetId | undefined, scenario: Scenario | undefined, overrides: Settings): Settings {
  if (model.id !== 'road') return { ...(scenario?.settings ?? {}), model_variant: model.variant, ...overrides };
  const fromScenario = Object.fromEntries(
    SCENARIO_SETTINGS_FOR_ROAD.flatMap((k) => (scenario?.settings[k] !== undefined ? [[k, scenario.settings[k]]] : [])),
  );
  return { ...presetOf(preset ?? 'prototype'), ...fromScenario, ...overrides };
}

/** A preset's settings, built once (a sweep asks for them at every point); callers copy them. */
const presets = new Map<PresetId, Readonly<Settings>>();
function presetOf(id: PresetId): Readonly<Settings> {
  let s = presets.get(id);
  if (!s) presets.set(id, (s = Object.freeze(presetSettings(id))));
  return s;
}

/** The state of charge whose open-circuit voltage is this rest voltage, for the pack these settings describe (RangeError outside it). */
export function startSocForRestVoltage(core: EbikeCore, settings: Settings, voltage_v: number): number {
  const plant = MODELS.road.create(core, settings);
  try {
    return socForRestVoltage(plant, voltage_v);
  } finally {
    plant.destroy();
  }
}
