/** Halving the tolerance or the step moves no scenario's final distance by 1e-6. */
import { describe, expect, it } from 'vitest';
import { SCENARIOS } from '../src/sim/scenarios.ts';
import { relDiff, runScenarioById } from './helpers.ts';

const cases = SCENARIOS.flatMap((s) => [0, 1].map((model) => [s.id, model] as const));

describe('adaptive: rtol 1e-10 → 5e-11', () => {
  it.each(cases)('%s (variant %d)', (id, model) => {
    const a = runScenarioById(id, { model_variant: model, rtol: 1e-10 }).summary;
    const b = runScenarioById(id, { model_variant: model, rtol: 5e-11 }).summary;
    expect(relDiff(a.distance_m, b.distance_m)).toBeLessThan(1e-6);
    expect(a.stop_reason).toBe(b.stop_reason);
  });
});

describe('fixed step: dt 0.1 s → 0.05 s, and against adaptive', () => {
  it.each(cases)('%s (variant %d)', (id, model) => {
    const coarse = runScenarioById(id, { model_variant: model }, { integrator: 'fixed', dt_s: 0.1 }).summary;
    const fine = runScenarioById(id, { model_variant: model }, { integrator: 'fixed', dt_s: 0.05 }).summary;
    const adaptive = runScenarioById(id, { model_variant: model }).summary;
    expect(relDiff(coarse.distance_m, fine.distance_m)).toBeLessThan(1e-6);
    expect(relDiff(fine.distance_m, adaptive.distance_m)).toBeLessThan(1e-6);
  });
});
