/**
 * Plausibility flags (src/sim/plausibility.ts): each bound at its edge, and on real rides: the thesis's own
 * scenario 1 (a ride a person made) has none; the tester's tailwind ride and a 1000-cell pack have the ones
 * the physics says they must, with the numbers the ride reports.
 */
import { describe, expect, it } from 'vitest';
import { MODELS } from '../src/sim/models.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { SETTINGS } from '../src/sim/plantLayout.generated.ts';
import {
  cadenceFlag, durationFlag, lossFlag, MAX_BICYCLE_SPEED_MPS, MAX_CADENCE_RPM, MAX_PACK_V, MAX_RIDE_DURATION_S, MAX_WINDING_C, MIN_PACK_V,
  packVoltageFlag, plausibilityFlags, speedFlag, windingFlag,
} from '../src/sim/plausibility.ts';
import { roadOfRoute } from '../src/sim/rideRoad.ts';
import { runModelRide } from '../src/sim/run.ts';
import { rideSettings } from '../src/sim/sweep/rideSettings.ts';
import type { Settings } from '../src/sim/plant.ts';
import { core, runScenarioById } from './helpers.ts';

const roadRide = (overrides: Settings) => {
  const route = loadLibraryRoute('thesis-s3');
  return runModelRide(core, MODELS.road, rideSettings(MODELS.road, 'prototype', undefined, overrides), roadOfRoute(route)).summary;
};

describe('plausibility bounds', () => {
  it('each flags just beyond its bound and not at it', () => {
    expect(MAX_BICYCLE_SPEED_MPS).toBeCloseTo(27.78, 2); // 100 km/h
    expect(speedFlag(MAX_BICYCLE_SPEED_MPS)).toBeUndefined();
    expect(speedFlag(MAX_BICYCLE_SPEED_MPS + 0.01)).toMatch(/^above 100 km\/h \(62 mph\): faster than a bicycle is ridden/);
    expect(speedFlag(-(MAX_BICYCLE_SPEED_MPS + 0.01))).toBeDefined();
    expect(cadenceFlag(MAX_CADENCE_RPM)).toBeUndefined();
    expect(cadenceFlag(MAX_CADENCE_RPM + 1)).toMatch(/^above 200 rpm: faster than a person can pedal/);
    expect(packVoltageFlag(MAX_PACK_V)).toBeUndefined();
    expect(packVoltageFlag(MIN_PACK_V)).toBeUndefined();
    expect(packVoltageFlag(2143.25)).toMatch(/^above 100 V: no e-bike pack/);
    expect(packVoltageFlag(MIN_PACK_V - 0.01)).toMatch(/^below 18 V/);
    expect(windingFlag(MAX_WINDING_C)).toBeUndefined();
    expect(windingFlag(220)).toMatch(/above 150 °C.*no thermal derating/);
    expect(durationFlag(MAX_RIDE_DURATION_S)).toBeUndefined();
    expect(durationFlag(MAX_RIDE_DURATION_S + 1)).toMatch(/^over 24 h/);
  });

  it('the winding ceiling is the settings table\'s own for a start temperature', () => {
    expect(MAX_WINDING_C).toBe(SETTINGS.find((s) => s.name === 'motor_start_temp_c')!.max);
  });

  it('a loss is flagged only when it shows as negative; drag says the tailwind did the work', () => {
    expect(lossFlag('drag', -0.049)).toBeUndefined(); // shown as 0.0
    expect(lossFlag('drag', 0)).toBeUndefined();
    expect(lossFlag('drag', -78571.9)).toBe('negative: not a loss: a tailwind faster than the bike pushed it, doing 78571.9 Wh of work on it');
    expect(lossFlag('brakes', -2)).toMatch(/^negative: a loss cannot be below 0 \(2\.0 Wh gained\)/);
  });

  it('the thesis\'s scenario 1, a ride a person rode, has no flag', () => {
    const s = runScenarioById('thesis-s1-battery-70').summary;
    expect(s.max_pedal_rpm).toBeLessThan(MAX_CADENCE_RPM);
    expect(plausibilityFlags(s)).toEqual([]);
  });

  it('a 30 m/s tailwind with a 30 m/s cruise: the speed, the time and the negative drag loss are flagged (and the cadence, where beyond a person\'s) with the ride\'s numbers', () => {
    const s = roadRide({ headwind_mps: -29.95, rider_target_speed_mps: 29.95 });
    const flags = plausibilityFlags(s);
    const by = Object.fromEntries(flags.map((f) => [f.field, f]));
    // The cadence is flagged exactly when the ride's own maximum is beyond a person's (the road model's cadence is being reworked elsewhere).
    const cadence = s.max_pedal_rpm > MAX_CADENCE_RPM ? ['max_pedal_rpm'] : [];
    expect(Object.keys(by).sort()).toEqual(['duration_s', 'energy_wh.drag', 'max_speed_mps', ...cadence].sort());
    // What the ride itself reports: faster than the bound, the wind's work on the bike, a ride of days.
    expect(s.max_speed_mps).toBeGreaterThan(MAX_BICYCLE_SPEED_MPS);
    expect(by.max_speed_mps.value).toBe(s.max_speed_mps);
    expect(s.energy_wh.drag!).toBeLessThan(0);
    expect(by['energy_wh.drag'].reason).toContain(`doing ${(-s.energy_wh.drag!).toFixed(1)} Wh of work on it`);
    expect(by.duration_s.value).toBe(s.duration_s);
    expect(s.duration_s).toBeGreaterThan(MAX_RIDE_DURATION_S);
  });

  it('a 1000-cell pack reads a voltage no e-bike pack has, at the end and at its lowest', () => {
    const s = roadRide({ battery_series_cells: 1000, max_time_s: 600 });
    // 1000 cells in series, each 1.75 V or more (lead-acid) up to 4.2 V (Li-ion): far above any e-bike pack whatever the charge.
    expect(s.final_voltage_v).toBeGreaterThan(1000 * 1.5);
    const fields = plausibilityFlags(s).map((f) => f.field);
    expect(fields).toContain('final_voltage_v');
    expect(fields).toContain('road.min_voltage_v');
  });
});
