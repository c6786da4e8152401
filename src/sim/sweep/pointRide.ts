/**
 * One sweep point as a ride: the base and the point's inputs resolved exactly as the CLI's single
 * run resolves its options (rideSettings.ts), so a point and `sim --json` with the same inputs
 * give the same summary bit for bit (tests/sweepEngine.test.ts checks it through the CLI).
 *
 * Resolution, a point's inputs over the base's:
 *   scenario   a thesis scenario: its road, and its settings (road model: mode and gear only)
 *   route      a library route id: the road instead of the scenario's
 *   model      thesis | corrected | road; default thesis with a scenario, else road (as the CLI)
 *   preset     the road model's bike (default prototype); refused for the thesis variants
 *   strategy   strategyPlan.ts; its settings apply last
 *   drive_mode a mode's name or number
 *   start_rest_voltage_v  road: a rest voltage turned into start_soc; thesis: start_voltage_v
 *   any other name: a plant setting the model reads (rider_mass_kg on the thesis variants is
 *   turned into rider_weight_n = m·g, as the CLI's --rider-mass-kg does)
 * Every refusal is a SweepInputError naming the input, so the point fails and the sweep goes on.
 */
import { checkSettingRules } from '../settingRules.ts';
import { isModelId, MODEL_IDS, MODELS, type ModelDescription } from '../models.ts';
import type { Settings } from '../plant.ts';
import { isPresetId, PRESET_IDS, type PresetId } from '../presets.ts';
import type { RideRoad } from '../rideRoad.ts';
import type { RunContext } from '../run.ts';
import { findScenario, type Scenario } from '../scenarios.ts';
import { parseStrategy, strategyPlan, StrategyError, type StrategyPlan } from '../strategies/index.ts';
import type { EbikeCore } from '../wasm/ebikeCore.ts';
import { numberOf, settingOverride, SweepInputError } from './settingValue.ts';
import { rideSettings, startSocForRestVoltage } from './rideSettings.ts';
import { SPECIAL_AXES, type SweepPoint, type SweepRoads, type SweepSpec, type SweepValue } from './types.ts';

export { SweepInputError };

export interface PointRide {
  model: ModelDescription;
  settings: Settings;
  road: RideRoad;
  context: RunContext;
  plan?: StrategyPlan;
  scenario?: Scenario;
}

const SPECIAL = new Set<string>(SPECIAL_AXES.filter((a) => a !== 'drive_mode'));

function text(name: string, v: SweepValue | undefined): string | undefined {
  if (v === undefined) return undefined;
  if (typeof v !== 'string') throw new SweepInputError(name, `${name}: ${JSON.stringify(v)} is not a name`);
  return v;
}

/** The base and the point's inputs, the point's winning, base settings first. */
export function pointInputs(spec: SweepSpec, point: SweepPoint): { special: Record<string, SweepValue>; settings: [string, SweepValue][] } {
  const special: Record<string, SweepValue> = {};
  const settings: [string, SweepValue][] = Object.entries(spec.base.settings ?? {});
  for (const k of ['scenario', 'model', 'preset', 'route', 'strategy'] as const) {
    if (spec.base[k] !== undefined) special[k] = spec.base[k]!;
  }
  for (const [name, v] of Object.entries(point.inputs)) {
    if (SPECIAL.has(name)) special[name] = v;
    else settings.push([name, v]);
  }
  return { special, settings };
}

/**
 * A sweep has a handful of strategies and thousands of points: each strategy's plan (its parsed
 * rule, its settings) is made once per spec and model, not once per point. Plans are only read.
 */
const plans = new WeakMap<SweepSpec, Map<string, StrategyPlan | SweepInputError>>();

function planOf(spec: SweepSpec, model: ModelDescription, strategy: string): StrategyPlan {
  let byKey = plans.get(spec);
  if (!byKey) plans.set(spec, (byKey = new Map()));
  const key = `${model.id}\u0000${strategy}`;
  let plan = byKey.get(key);
  if (plan === undefined) {
    try {
      plan = strategyPlan(parseStrategy(strategy), model, spec.rules ?? {});
    } catch (e) {
      if (!(e instanceof StrategyError)) throw e;
      plan = new SweepInputError('strategy', e.message);
    }
    byKey.set(key, plan);
  }
  if (plan instanceof SweepInputError) throw new SweepInputError(plan.field, plan.message);
  return plan;
}

export function pointRide(core: EbikeCore, spec: SweepSpec, point: SweepPoint, roads: SweepRoads): PointRide {
  const { special, settings: given } = pointInputs(spec, point);
  const scenarioId = text('scenario', special.scenario);
  const scenario = scenarioId === undefined ? undefined : findScenario(scenarioId);
  if (scenarioId !== undefined && !scenario) throw new SweepInputError('scenario', `scenario: "${scenarioId}" is not a known scenario`);
  const modelId = text('model', special.model) ?? (scenario ? 'thesis' : 'road');
  if (!isModelId(modelId)) throw new SweepInputError('model', `model: "${modelId}" is not one of ${MODEL_IDS.join(', ')}`);
  const model = MODELS[modelId];
  const presetText = text('preset', special.preset);
  if (presetText !== undefined && model.id !== 'road') throw new SweepInputError('preset', `preset: presets are bikes for the road model, not ${model.id}`);
  if (presetText !== undefined && !isPresetId(presetText)) throw new SweepInputError('preset', `preset: "${presetText}" is not one of ${PRESET_IDS.join(', ')}`);
  const preset: PresetId | undefined = model.id === 'road' ? ((presetText as PresetId | undefined) ?? 'prototype') : undefined;

  const routeId = text('route', special.route) ?? scenario?.routeId;
  if (routeId === undefined) throw new SweepInputError('route', 'route: give a scenario or a route');
  const road = roads[routeId];
  if (!road) throw new SweepInputError('route', `route: "${routeId}" is not a library route (public/routes)`);

  const overrides: Settings = {};
  for (const [name, v] of given) {
    const [target, value] = settingOverride(model, name, v);
    overrides[target] = value;
  }
  // As the CLI: a voltage limit given is a limit wanted.
  if (overrides.stop_below_v !== undefined && overrides.stop_below_on === undefined) overrides.stop_below_on = 1;
  if (overrides.stop_above_v !== undefined && overrides.stop_above_on === undefined) overrides.stop_above_on = 1;
  const rest = special.start_rest_voltage_v;
  if (rest !== undefined && model.id !== 'road') overrides.start_voltage_v = numberOf('start_voltage_v', rest);
  const settings = rideSettings(model, preset, scenario, overrides);
  if (rest !== undefined && model.id === 'road') {
    try {
      settings.start_soc = startSocForRestVoltage(core, settings, numberOf('start_rest_voltage_v', rest));
    } catch (e) {
      throw new SweepInputError('start_rest_voltage_v', `start_rest_voltage_v: ${(e as Error).message}`);
    }
  }
  // The same cross-field refusals as the CLI's single run (settingRules.ts): a point the CLI refuses fails here too.
  const [bad] = checkSettingRules(model, settings);
  if (bad) throw new SweepInputError(bad.field, `${bad.field}: ${bad.message}`);
  const strategy = text('strategy', special.strategy);
  const plan = strategy === undefined ? undefined : planOf(spec, model, strategy);
  return {
    model,
    settings,
    road: road.road,
    context: { ...(preset ? { preset } : {}), route: road.route },
    ...(plan ? { plan } : {}),
    ...(scenario ? { scenario } : {}),
  };
}
