/** Regeneration strategies in rides: names (strategySpec.ts), how each acts (strategyPlan.ts), the ride (strategyRide.ts). docs/strategies.md. */
export { parseStrategy, StrategyError, type StrategyChoice } from './strategySpec.ts';
export { strategyPlan, RULE_PERIOD_S, type StrategyPlan, type SampledRule } from './strategyPlan.ts';
export { runStrategyRide, type SampledStats } from './strategyRide.ts';
export { ruleInputs, NO_STOP_M } from './ruleInputs.ts';
export { FRESH_PLANTS, type PlantSource } from './plantSource.ts';
