/**
 * Every value of a sweep's axes and ranges checked before any point runs, as each point would
 * check it (settingValue.ts for plant settings; the known ids for scenario, model, preset and
 * route; the strategy parser): a typed "abc", "NaN" or "1e308" is named at its field, with its
 * position, instead of failing every point one by one. Rules between settings (settingRules.ts)
 * depend on a whole point and are left to the ride, where that point fails alone.
 *
 * Cost: one check a value, linear in the values typed (at most MAX_AXIS_VALUES an axis).
 */
import { isModelId, MODEL_IDS, MODELS, type ModelDescription, type ModelId } from '../models.ts';
import { isPresetId, PRESET_IDS } from '../presets.ts';
import { findScenario } from '../scenarios.ts';
import { parseStrategy, StrategyError } from '../strategies/index.ts';
import { settingOverride, SweepInputError } from './settingValue.ts';
import type { SweepSpec, SweepValue } from './types.ts';

export interface SweepValueContext {
  /** The models the sweep rides: the base's, or each one a model axis names. */
  models: readonly ModelDescription[];
  /** The routes a route axis may name (the library's). */
  routeIds: readonly string[];
  /** Names of the custom rules a strategy rule:NAME may ride. */
  ruleNames: readonly string[];
}

const isName = (name: string, v: SweepValue): string | undefined => (typeof v === 'string' ? undefined : `${name}: ${v} is not a name`);

/** Why one value cannot be ridden as `name`, or undefined when every model in the context can ride it. */
export function sweepValueProblem(name: string, v: SweepValue, ctx: SweepValueContext): string | undefined {
  switch (name) {
    case 'scenario':
      return isName(name, v) ?? (findScenario(String(v)) ? undefined : `scenario: "${v}" is not a known scenario`);
    case 'model':
      return isName(name, v) ?? (isModelId(String(v)) ? undefined : `model: "${v}" is not one of ${MODEL_IDS.join(', ')}`);
    case 'preset': {
      const not = isName(name, v) ?? (isPresetId(String(v)) ? undefined : `preset: "${v}" is not one of ${PRESET_IDS.join(', ')}`);
      const other = ctx.models.find((m) => m.id !== 'road');
      return not ?? (other ? `preset: presets are bikes for the road model, not ${other.id}` : undefined);
    }
    case 'route':
      return isName(name, v) ?? (ctx.routeIds.includes(String(v)) ? undefined : `route: "${v}" is not a library route`);
    case 'strategy': {
      const not = isName(name, v);
      if (not) return not;
      try {
        const choice = parseStrategy(String(v));
        if (choice.kind === 'rule' && !ctx.ruleNames.includes(choice.name)) return `strategy ${v}: no custom rule named "${choice.name}"`;
        return undefined;
      } catch (e) {
        if (e instanceof StrategyError) return e.message;
        throw e;
      }
    }
    case 'start_rest_voltage_v':
      // The road model turns it into a charge on the ride's own pack; the thesis variants take it as their start voltage.
      if (typeof v !== 'number' || !Number.isFinite(v)) return `start_rest_voltage_v: ${JSON.stringify(v)} is not a number`;
      return settingProblem('start_voltage_v', v, ctx.models.filter((m) => m.id !== 'road'));
    default:
      return settingProblem(name, v, ctx.models);
  }
}

function settingProblem(name: string, v: SweepValue, models: readonly ModelDescription[]): string | undefined {
  for (const model of models) {
    try {
      settingOverride(model, name, v);
    } catch (e) {
      if (e instanceof SweepInputError) return e.message;
      throw e;
    }
  }
  return undefined;
}

/** The first value of a list no point could ride, named with its position ("value 3 of 4 (abc): …"), or undefined. */
export function sweepValuesProblem(name: string, values: readonly SweepValue[], ctx: SweepValueContext): string | undefined {
  for (const [k, v] of values.entries()) {
    const problem = sweepValueProblem(name, v, ctx);
    if (problem) return `value ${k + 1} of ${values.length} (${v}): ${problem}`;
  }
  return undefined;
}

/** A lo:hi range's ends checked the same way (the settings' ranges are intervals, so the ends are what can fall outside). */
export function sweepRangeProblem(name: string, lo: number, hi: number, ctx: SweepValueContext): string | undefined {
  for (const [end, v] of [['lo', lo], ['hi', hi]] as const) {
    const problem = sweepValueProblem(name, v, ctx);
    if (problem) return `${end} (${v}): ${problem}`;
  }
  return undefined;
}

/**
 * A whole spec's values checked before any point runs (the CLI's `sweep`; the Explore form checks
 * its rows one by one for their messages): the models ridden are a model axis's, else the base's,
 * else, as pointRide.ts, thesis with a scenario and road without. The first problem, named by
 * its parameter, or undefined.
 */
export function sweepSpecProblem(spec: SweepSpec, routeIds: readonly string[]): string | undefined {
  const s = spec.sampling;
  const axes = s.kind === 'grid' ? s.axes : (s.fixed ?? []);
  const ranges = s.kind === 'grid' ? [] : s.ranges;
  const modelAxis = axes.find((a) => a.name === 'model');
  const hasScenario = spec.base.scenario !== undefined || axes.some((a) => a.name === 'scenario');
  const ids = modelAxis ? modelAxis.values.map(String) : [spec.base.model ?? (hasScenario ? 'thesis' : 'road')];
  const bad = ids.find((m) => !isModelId(m));
  if (bad !== undefined) return `model: "${bad}" is not one of ${MODEL_IDS.join(', ')}`;
  const ctx: SweepValueContext = { models: ids.map((m) => MODELS[m as ModelId]), routeIds, ruleNames: Object.keys(spec.rules ?? {}) };
  for (const a of axes) {
    const problem = sweepValuesProblem(a.name, a.values, ctx);
    if (problem) return `${a.name}: ${problem}`;
  }
  for (const r of ranges) {
    const problem = sweepRangeProblem(r.name, r.lo, r.hi, ctx);
    if (problem) return `${r.name}: ${problem}`;
  }
  return undefined;
}
