/**
 * The sweep engine, environment-neutral part: the contract (types.ts), planning (plan.ts), one
 * job (runPoint.ts), a point as a ride (pointRide.ts) and the pool's scheduling (pool.ts). The
 * pools live apart so Node code never reaches the page bundle: browserPool.ts (module Workers)
 * and nodePool.ts (worker_threads) each export startSweep. docs/sweeps.md.
 */
export * from './types.ts';
export { planSweep, sweepSize, SweepSpecError, MAX_SWEEP_POINTS, isSweepInputName } from './plan.ts';
export { runSweepPoint, sweepMetrics } from './runPoint.ts';
export { pointRide, pointInputs, SweepInputError, type PointRide } from './pointRide.ts';
export { sweepRouteIds, sweepRoadOfRoute } from './roads.ts';
export { runPool, DEFAULT_TIMEOUT_MS, type PoolWorker, type WorkerFactory } from './pool.ts';
