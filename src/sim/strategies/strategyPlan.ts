/**
 * How a strategy acts on a model. Two mechanisms, chosen per strategy and model:
 *
 * - In the plant (road model, every built-in but keypad): settings of native/road_strategy.h.
 *   The gate is evaluated inside the right-hand side and its switching is a located event, so
 *   the adaptive integrator runs the ride in one call, as fast as a ride without a strategy.
 *     off          regen_when 5, regen_gate_on 0           (no regeneration at all)
 *     always       drive_mode regen, regen_when 0
 *     above-speed  drive_mode regen, regen_when 1, regen_above_speed_mps
 *     descent      drive_mode regen, regen_when 2, regen_descent_grade_pct
 *     stops        drive_mode regen, regen_when 3
 *     speed-limit  drive_mode regen, regen_when 4, rider_speed_limit_mps (the margin is not
 *                  needed: regeneration takes exactly the speed-limit braking)
 * - Sampled by the host (keypad and custom rules on the road model; every strategy but off and
 *   always on the thesis variants, which have no brake to gate): the ride is advanced in
 *   RULE_PERIOD_S slices and at the start of each the rule is evaluated on the plant's outputs;
 *   its answer holds for the slice, as a rider's thumb on the key or a firmware loop would.
 *   Road model: regen_when 5 with regen_gate_on and regen_motor_current_max_a switched;
 *   thesis variants: drive_mode switched between regen and battery.
 *
 * A strategy's settings apply after the scenario's, the preset's and the user's own.
 */
import { parseRule, RuleError, type RuleProgram } from '../rules/index.ts';
import type { ModelDescription } from '../models.ts';
import { DRIVE_MODES, type Settings } from '../plant.ts';
import type { StrategyChoice } from './strategySpec.ts';
import { StrategyError } from './strategySpec.ts';

/** The slice between two evaluations of a sampled rule, s of ride time. */
export const RULE_PERIOD_S = 0.5;

const REGEN = DRIVE_MODES.indexOf('regen');

export interface SampledRule {
  program: RuleProgram;
  /** What the rule switches: the road model's gate, or the thesis variants' drive mode. */
  acts: 'gate' | 'mode';
  period_s: number;
}

export interface StrategyPlan {
  /** The strategy's text, for the summary. */
  text: string;
  settings: Settings;
  sampled?: SampledRule;
}

const IN_PLANT: Record<string, (p: Record<string, unknown>) => Settings> = {
  off: () => ({ regen_when: 5, regen_gate_on: 0 }),
  always: () => ({ drive_mode: REGEN, regen_when: 0 }),
  'above-speed': (p) => ({ drive_mode: REGEN, regen_when: 1, regen_above_speed_mps: p.speed_mps as number }),
  descent: (p) => ({ drive_mode: REGEN, regen_when: 2, regen_descent_grade_pct: (p.grade as number) * 100 }),
  stops: () => ({ drive_mode: REGEN, regen_when: 3 }),
  'speed-limit': (p) => ({ drive_mode: REGEN, regen_when: 4, rider_speed_limit_mps: p.limit_mps as number }),
};

function ruleProgram(choice: Extract<StrategyChoice, { kind: 'rule' }>, rules: Readonly<Record<string, string>>): RuleProgram {
  const source = Object.prototype.hasOwnProperty.call(rules, choice.name) ? rules[choice.name] : undefined;
  if (typeof source !== 'string') throw new StrategyError(`strategy ${choice.text}: no rule named "${choice.name}" was given`);
  try {
    return parseRule(source);
  } catch (e) {
    if (e instanceof RuleError) throw new StrategyError(`strategy ${choice.text}: ${e.message}`);
    throw e;
  }
}

export function strategyPlan(choice: StrategyChoice, model: ModelDescription, rules: Readonly<Record<string, string>> = {}): StrategyPlan {
  const road = model.id === 'road';
  if (choice.kind === 'builtin') {
    const { id, params } = choice.instance;
    if (road && IN_PLANT[id]) return { text: choice.text, settings: { ...IN_PLANT[id](params) } };
    if (!road && id === 'off') return { text: choice.text, settings: { drive_mode: DRIVE_MODES.indexOf('battery') } };
    if (!road && id === 'always') return { text: choice.text, settings: { drive_mode: REGEN } };
    return sampled(choice.text, choice.instance.program, road, choice.instance.settings);
  }
  return sampled(choice.text, ruleProgram(choice, rules), road, {});
}

function sampled(text: string, program: RuleProgram, road: boolean, extra: Readonly<Record<string, number>>): StrategyPlan {
  const settings: Settings = road ? { drive_mode: REGEN, regen_when: 5, ...extra } : { drive_mode: REGEN };
  return { text, settings, sampled: { program, acts: road ? 'gate' : 'mode', period_s: RULE_PERIOD_S } };
}
