import { expect } from 'vitest';
import { loadEbikeNode } from '../src/sim/node/loadWasm.ts';
import { OUTPUTS } from '../src/sim/plantLayout.generated.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import type { Settings } from '../src/sim/plant.ts';
import { runRide, type RunOptions } from '../src/sim/run.ts';
import { findScenario } from '../src/sim/scenarios.ts';

export const core = loadEbikeNode();

export function runScenarioById(id: string, overrides: Settings = {}, options: RunOptions = {}) {
  const scenario = findScenario(id);
  if (!scenario) throw new Error(`no scenario ${id}`);
  return runRide(core, { ...scenario.settings, ...overrides }, loadLibraryRoute(scenario.routeId).grade, options);
}

export const relDiff = (a: number, b: number): number => Math.abs(a - b) / Math.abs(b);

export { seeded } from './seeded.ts';

/** Every plant output bit for bit (Object.is), naming the outputs that differ. */
export function expectSameBits(actual: Float64Array, expected: Float64Array): void {
  const diffs = OUTPUTS.flatMap((name, i) => (Object.is(actual[i], expected[i]) ? [] : [`${name}: ${actual[i]} vs ${expected[i]}`]));
  expect(diffs).toEqual([]);
}
