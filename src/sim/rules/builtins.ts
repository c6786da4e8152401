/**
 * The built-in regeneration strategies (issue 10, item 3), each a rule source generated from its
 * parameters plus, where the strategy needs the rider to act, the plant settings that go with it.
 * A strategy's rule answers "regenerate now?"; what regeneration does is the model's: in the
 * thesis variants drive_mode 1 connects the generator (current of either sign), in the road model
 * drive_mode 1 makes the brakes regenerative first (docs/rules.md).
 *
 *   off          never                                        (no rule: `no regen`)
 *   always       always                                       `regen`
 *   keypad       the thesis's keypad switching: the mode toggles at each listed distance, starting
 *                in battery mode (regeneration on between the 1st and 2nd, 3rd and 4th, …)
 *   above-speed  speed > v_min
 *   descent      grade < −g_min (steeper descents than g_min)
 *   stops        while braking for a stop sign
 *   speed-limit  hold a speed limit downhill: rider_speed_limit_mps = v_lim, and regeneration on a
 *                descent once within margin of it, so the limit braking is regenerative
 */
import { parseRule, type RuleProgram } from './ruleProgram.ts';

export const BUILTIN_STRATEGY_IDS = ['off', 'always', 'keypad', 'above-speed', 'descent', 'stops', 'speed-limit'] as const;
export type BuiltinStrategyId = (typeof BUILTIN_STRATEGY_IDS)[number];

export interface StrategyParam {
  readonly name: string;
  readonly unit: string;
  /** A number, or for a list parameter the list. */
  readonly default: number | readonly number[];
  readonly min: number;
  readonly max: number;
  readonly description: string;
}

export interface BuiltinStrategy {
  readonly id: BuiltinStrategyId;
  readonly title: string;
  readonly params: readonly StrategyParam[];
}

export type StrategyParams = Readonly<Record<string, number | readonly number[]>>;

export interface StrategyInstance {
  readonly id: BuiltinStrategyId;
  /** The parameters used, defaults filled in. */
  readonly params: StrategyParams;
  readonly source: string;
  readonly program: RuleProgram;
  /** Plant settings the strategy needs besides the rule (by name, SI). */
  readonly settings: Readonly<Record<string, number>>;
}

const MPH = 0.44704;

export const BUILTIN_STRATEGIES: readonly BuiltinStrategy[] = [
  { id: 'off', title: 'No regeneration', params: [] },
  { id: 'always', title: 'Always on', params: [] },
  {
    id: 'keypad',
    title: "Thesis keypad switching at chosen places",
    params: [
      {
        name: 'switch_at_m',
        unit: 'm',
        default: [1609.344, 3218.688],
        min: 0,
        max: 1e7,
        description: 'distances where the rider presses the mode key, increasing; the ride starts in battery mode',
      },
    ],
  },
  {
    id: 'above-speed',
    title: 'Above a speed',
    params: [{ name: 'speed_mps', unit: 'm/s', default: 6 * MPH, min: 0, max: 30, description: 'regenerate above this speed (the thesis: gears matter above 6 mph)' }],
  },
  {
    id: 'descent',
    title: 'On descents steeper than a grade',
    params: [{ name: 'grade', unit: '1', default: 0.015, min: 0, max: 1, description: 'regenerate where the road falls more steeply than this (rise over run; 0.015 = 1.5 %)' }],
  },
  { id: 'stops', title: 'At stop signs only', params: [] },
  {
    id: 'speed-limit',
    title: 'Hold a speed limit downhill',
    params: [
      { name: 'limit_mps', unit: 'm/s', default: 15 * MPH, min: 0.5, max: 40, description: 'the speed the rider brakes to on descents' },
      { name: 'margin_mps', unit: 'm/s', default: 1 * MPH, min: 0, max: 10, description: 'regeneration switches on this far below the limit' },
    ],
  },
];

export class StrategyParamError extends Error {
  constructor(
    readonly param: string,
    message: string,
  ) {
    super(message);
    this.name = 'StrategyParamError';
  }
}

function numberParam(def: StrategyParam, given: unknown): number {
  const v = given === undefined ? def.default : given;
  if (typeof v !== 'number' || !Number.isFinite(v) || v < def.min || v > def.max) {
    throw new StrategyParamError(def.name, `${def.name}: ${JSON.stringify(v)} is not a number from ${def.min} to ${def.max} ${def.unit}`);
  }
  return v;
}

function listParam(def: StrategyParam, given: unknown): readonly number[] {
  const v = given === undefined ? def.default : given;
  if (!Array.isArray(v)) throw new StrategyParamError(def.name, `${def.name} must be a list of distances in m`);
  v.forEach((x, k) => {
    if (typeof x !== 'number' || !Number.isFinite(x) || x < def.min || x > def.max || (k > 0 && !(x > v[k - 1]))) {
      throw new StrategyParamError(def.name, `${def.name}[${k}]: ${JSON.stringify(x)} is not an increasing distance from ${def.min} to ${def.max} m`);
    }
  });
  if (v.length > 98) throw new StrategyParamError(def.name, `${def.name}: at most 98 key presses`);
  return v.slice();
}

/** Shortest text that reads back as exactly x (numbers in generated sources round-trip). */
const num = (x: number) => String(x);

/** A built-in strategy with its parameters (defaults for those not given). */
export function builtinStrategy(id: BuiltinStrategyId, given: StrategyParams = {}): StrategyInstance {
  const def = BUILTIN_STRATEGIES.find((s) => s.id === id);
  if (!def) throw new StrategyParamError('strategy', `unknown strategy "${String(id)}" (built in: ${BUILTIN_STRATEGY_IDS.join(', ')})`);
  for (const key of Object.keys(given)) {
    if (!def.params.some((p) => p.name === key)) {
      const names = def.params.map((p) => p.name).join(', ') || 'none';
      throw new StrategyParamError(key, `strategy ${id} has no parameter "${key}" (parameters: ${names})`);
    }
  }
  const params: Record<string, number | readonly number[]> = {};
  let source: string;
  let settings: Record<string, number> = {};
  switch (id) {
    case 'off':
      source = 'no regen';
      break;
    case 'always':
      source = 'regen';
      break;
    case 'keypad': {
      const at = listParam(def.params[0], given.switch_at_m);
      params.switch_at_m = at;
      const lines = ['# thesis keypad: the mode key toggles battery ↔ regeneration at each distance'];
      for (let k = 0; k < at.length; k += 2) {
        lines.push(k + 1 < at.length ? `${num(at[k])} m <= distance < ${num(at[k + 1])} m -> regen` : `distance >= ${num(at[k])} m -> regen`);
      }
      lines.push('else -> no regen');
      source = lines.join('\n');
      break;
    }
    case 'above-speed': {
      const v = numberParam(def.params[0], given.speed_mps);
      params.speed_mps = v;
      source = `speed > ${num(v)} m/s -> regen\nelse -> no regen`;
      break;
    }
    case 'descent': {
      const g = numberParam(def.params[0], given.grade);
      params.grade = g;
      source = `grade < ${num(-g)} -> regen\nelse -> no regen`;
      break;
    }
    case 'stops':
      source = 'stopping -> regen\nelse -> no regen';
      break;
    case 'speed-limit': {
      const lim = numberParam(def.params[0], given.limit_mps);
      const margin = numberParam(def.params[1], given.margin_mps);
      params.limit_mps = lim;
      params.margin_mps = margin;
      source = `grade < 0 and speed >= ${num(lim)} m/s - ${num(margin)} m/s -> regen\nelse -> no regen`;
      settings = { rider_speed_limit_mps: lim };
      break;
    }
  }
  return { id, params, source, program: parseRule(source), settings };
}
