/**
 * Regeneration strategies as safe rules, and the expression core they share with issue 13's
 * nonlinear bond-graph laws. Language reference: docs/rules.md.
 *
 * Public API (stable):
 *
 *   class RuleError extends Error { line; column; kind; problem }
 *       The only error parsing or evaluating throws. message = "<problem> at <line>:<column>"
 *       (1-based; 0:0 and no suffix when the problem has no place, e.g. a missing input).
 *
 *   parseRule(source): RuleProgram   { rules, inputs, warnings, source }
 *       Tokenizer → recursive-descent parser → typed syntax tree. No eval, no Function. Unknown
 *       names, property access (a.b), indexing (a[0]), strings and unit mismatches are refused here.
 *       warnings: likely mistakes that parse, e.g. `grade < -1.5` (that is −150 %).
 *   evaluateRule(program, inputs, { stepBudget? }): RuleAction | null
 *       First rule that holds decides; null when none does. inputs: SI numbers by name (own
 *       properties of an object, or a Map); only program.inputs are read and must be finite.
 *   interface RuleAction { regen: boolean; regen_current_a?: number; rule: number; line: number }
 *   ruleInputNames: readonly string[]   (RULE_INPUTS gives units and meaning)
 *   ruleThresholds(program): { input, value }[]   comparison thresholds in SI, for event location
 *
 *   parseExpression(source, allowedNames, { type? }): Expression
 *   evaluateExpression(expr, env, budget?): number      (evaluateCondition for type 'boolean')
 *       One expression over the caller's names (a list, or { name, dim } with a Dimension for unit
 *       checks); functions min, max, abs, sign, sqrt, exp, log, tanh, clamp, sat, if.
 *
 *   builtinStrategy(id, params?): StrategyInstance   the six built-in strategies (+ 'off'), as
 *       rule sources with their parameters and any settings they need (builtins.ts).
 *
 * Limits (limits.ts): MAX_SOURCE_CHARS 10 000, MAX_TOKENS 2 000, MAX_RULES 100,
 * MAX_NESTING_DEPTH 32, MAX_CALL_ARGS 8, DEFAULT_STEP_BUDGET 10 000 nodes an evaluation.
 */
export { RuleError, type RuleErrorKind, type SourcePos } from './errors.ts';
export { parseRule, evaluateRule, ruleInputNames, ruleThresholds, RULE_INPUTS, type RuleAction, type RuleProgram, type Rule, type RuleWarning } from './ruleProgram.ts';
export { parseExpression, type Expression, type ExprNode, type AllowedNames, type VariableDef, type ValueType } from './expression.ts';
export { evaluateExpression, evaluateCondition, type Environment } from './evaluate.ts';
export { FUNCTIONS } from './functions.ts';
export { UNITS, type Dimension } from './units.ts';
export * from './limits.ts';
export {
  builtinStrategy,
  BUILTIN_STRATEGIES,
  BUILTIN_STRATEGY_IDS,
  StrategyParamError,
  type BuiltinStrategyId,
  type BuiltinStrategy,
  type StrategyInstance,
  type StrategyParams,
  type StrategyParam,
} from './builtins.ts';
