/**
 * The sweep engine, environment-neutral part: the contract (types.ts), planning (plan.ts) and
 * one job (runPoint.ts). The pools live apart so Node code never reaches the page bundle:
 * browserPool.ts (module Workers) and nodePool.ts (worker_threads), both exporting startSweep.
 */
export * from './types.ts';
export { planSweep, sweepSize, SweepSpecError, MAX_SWEEP_POINTS, isSweepInputName, mulberry32 } from './plan.ts';
