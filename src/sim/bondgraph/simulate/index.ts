/** Simulation of any bond graph the causality procedure accepts (docs/bondgraph.md, "Simulation"). */
export { simulateBondGraph, type SimulateOptions, type SimulationResult, type SimulationLedger, type SimulationProgress, type LedgerEntry } from './run.ts';
export { compileModel, SimulationError, type SimModel } from './model.ts';
export { SIMULATION_LIMITS } from './limits.ts';
export type { PlantColumns } from './signals.ts';
