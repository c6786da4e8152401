/** The thesis's own numbers (Tables 5.1 and 5.2) and the energy ledger, per scenario. */
import { describe, expect, it } from 'vitest';
import { SCENARIOS } from '../src/sim/scenarios.ts';
import { relDiff, runScenarioById } from './helpers.ts';

const THESIS = { model_variant: 0 };

describe('Table 5.1, scenario 1 battery mode (variant thesis)', () => {
  it.each([
    ['thesis-s1-battery-70', 277, 0.5],
    ['thesis-s1-battery-80', 260, 0.53],
  ])('%s lasts %d min at %d A within 5 %%', (id, minutes, amps) => {
    const s = runScenarioById(id, THESIS).summary;
    expect(s.stop_reason).toBe('voltage-low');
    expect(relDiff(s.duration_min, minutes)).toBeLessThan(0.05);
    expect(relDiff(s.mean_current_a, amps)).toBeLessThan(0.05);
  });
});

describe('Table 5.2, scenario 1 charging by pedal (variant thesis)', () => {
  it('gear 1.2 charges at about −2.8 A in about 52 min (±10 %)', () => {
    const s = runScenarioById('thesis-s1-manual-g1.2', THESIS).summary;
    expect(s.stop_reason).toBe('voltage-high');
    expect(s.final_voltage_v).toBeCloseTo(50, 9);
    expect(relDiff(s.mean_current_a, -2.8)).toBeLessThan(0.1);
    expect(relDiff(s.duration_min, 52)).toBeLessThan(0.1);
  });
  it('gear 1.8 takes about 88 min (±10 %)', () => {
    const s = runScenarioById('thesis-s1-manual-g1.8', THESIS).summary;
    expect(relDiff(s.duration_min, 88)).toBeLessThan(0.1);
  });
});

describe('energy ledger from the bond powers', () => {
  const cases = SCENARIOS.flatMap((s) => [0, 1].map((model) => [s.id, model] as const));
  it.each(cases)('%s (variant %d): battery + pedal = dissipation + ΔKE + ΔPE to 1e-6', (id, model) => {
    const s = runScenarioById(id, { model_variant: model }).summary;
    expect(s.energy_balance_rel_error).toBeLessThan(1e-6);
    const e = s.energy_wh;
    const supplied = e.battery_out - e.battery_in + e.pedal_work;
    const used =
      e.re_loss + e.friction_rear + e.friction_front_hub + e.rolling_loss + e.potential_change + e.kinetic_change;
    expect(Math.abs(supplied - used) / (e.battery_out + e.battery_in + e.pedal_work)).toBeLessThan(1e-6);
    // A full discharge from 50 V to 40 V releases Cb(50² − 40²)/2 = 388 800 J = 108 Wh.
    if (s.stop_reason === 'voltage-low' && e.battery_in === 0) expect(e.battery_out).toBeCloseTo(108, 6);
  });
});

describe('the two variants differ only in transients', () => {
  it('share the flat steady state but not the launch', () => {
    const thesis = runScenarioById('thesis-s1-battery-70', { model_variant: 0, max_time_s: 5000 }).summary;
    const corrected = runScenarioById('thesis-s1-battery-70', { model_variant: 1, max_time_s: 5000 }).summary;
    expect(relDiff(corrected.final_speed_mph, thesis.final_speed_mph)).toBeLessThan(0.01);
    // The thesis's bt is about 10× too large, so its launch takes about 10× longer
    // and spends more charge on it.
    expect(thesis.mean_current_a).toBeGreaterThan(corrected.mean_current_a);
  });
  it('downhill in battery mode the corrected bike runs away much faster', () => {
    const thesis = runScenarioById('thesis-s3-battery', { model_variant: 0 }).summary;
    const corrected = runScenarioById('thesis-s3-battery', { model_variant: 1 }).summary;
    expect(thesis.max_speed_mph).toBeGreaterThan(20);
    expect(corrected.max_speed_mph).toBeGreaterThan(2 * thesis.max_speed_mph);
  });
});

describe('no chatter at clamps, grade steps and standstill', () => {
  // Each mode switch is one located event; chatter would show as thousands.
  it.each(['thesis-s2-regen', 'thesis-s3-battery', 'thesis-s3-regen'])('%s at a fixed 0.05 s step', (id) => {
    const fixed = runScenarioById(id, {}, { integrator: 'fixed', dt_s: 0.05 }).summary;
    const adaptive = runScenarioById(id).summary;
    expect(fixed.events).toBeLessThan(20);
    expect(fixed.events).toBe(adaptive.events);
  });
  it('a standing start on a hold-able slope in manual mode ends stalled at once', () => {
    const s = runScenarioById('thesis-s1-manual-g1.2', { pedal_torque_nm: 0 }).summary;
    expect(s.stop_reason).toBe('stalled');
    expect(s.duration_s).toBe(0);
  });
});
