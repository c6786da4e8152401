/**
 * Regeneration measured fairly (issue 9): the prototype's passive chain charges only above the boost
 * converter's minimum input, and on thesis scenario 3 and test drive 1 regeneration lengthens the range
 * by no more than the energy it returns can pay for.
 */
import { describe, expect, it } from 'vitest';
import { regenerationStudy } from '../src/sim/calibration/calibrate.ts';
import { calibratedPrototype, dwellOfTest1 } from '../src/sim/calibration/rides.ts';
import { MODELS } from '../src/sim/models.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { MPS_PER_MPH } from '../src/sim/units.ts';
import { core } from './helpers.ts';

describe('the passive chain (chapter VI): no charge below the converter\'s minimum input', () => {
  /**
   * Coasting (throttle 0) down a steady −5 % grade, braking to hold `v_mps`, regeneration first; the pack at
   * 70 % so that it can take charge (a full pack takes none). Read after 200 s, well inside the descent.
   */
  function descent(v_mps: number) {
    const plant = MODELS.road.create(core, {
      ...calibratedPrototype(),
      drive_mode: 1,
      throttle: 0,
      rider_power_w: 0,
      rider_target_speed_mps: 0,
      rider_speed_limit_mps: v_mps,
      start_speed_mps: v_mps,
      start_soc: 0.7,
    });
    const theta = -Math.atan(0.05);
    plant.setGradeTable([0, 4000, 4000], [theta, theta, 0]);
    plant.reset();
    plant.advanceAdaptive(200);
    const out = {
      v: plant.read('speed_mps'),
      rect: plant.read('rectifier_v'),
      charge: plant.read('regen_current_a'),
      braking: plant.read('brake_force_n'),
      // Eq. 6.1: the bridge's ideal no-load output 3√3/π·V_peak is the back EMF Ke·ω; two diodes conduct.
      v_th: (plant.get('wheel_radius_m') * (plant.get('boost_vin_min_v') + 2 * plant.get('rectifier_diode_drop_v'))) / plant.get('motor_ke_vs_per_rad'),
      vin_min: plant.get('boost_vin_min_v'),
    };
    plant.destroy();
    return out;
  }
  const v_th = descent(1).v_th;

  it('the threshold speed from eq. 6.1 is where the thesis puts it: 10 V of generator output at 6–7 mph (§6.5, ch. VIII)', () => {
    expect(v_th / MPS_PER_MPH).toBeGreaterThan(6);
    expect(v_th / MPS_PER_MPH).toBeLessThan(7);
  });
  const below: [string, number][] = [['3 mph', 3 * MPS_PER_MPH], ['5 mph', 5 * MPS_PER_MPH], ['6 mph', 6 * MPS_PER_MPH], ['0.97 × the threshold', 0.97 * v_th]];
  const above: [string, number][] = [['1.03 × the threshold', 1.03 * v_th], ['8 mph', 8 * MPS_PER_MPH], ['12 mph', 12 * MPS_PER_MPH]];
  it.each(below)('braking at %s charges nothing', (_name, v) => {
    const r = descent(v);
    expect(r.braking).toBeGreaterThan(0); // the rider is braking, by friction alone
    expect(r.rect).toBeLessThan(r.vin_min + 1e-9);
    expect(r.charge).toBe(0);
  });
  it.each(above)('braking at %s charges the pack', (_name, v) => {
    const r = descent(v);
    expect(r.rect).toBeGreaterThanOrEqual(r.vin_min - 1e-9);
    expect(r.charge).toBeGreaterThan(0);
  });
});

describe('range with and without regeneration, the same rider and braking', () => {
  const stops = loadLibraryRoute('reconstructed-test-drive-1').stops_m!.length;
  const rows = regenerationStudy(core, calibratedPrototype(), dwellOfTest1(stops));
  it.each(rows.map((r) => [`${r.route}: ${r.behaviour}`, r] as const))('%s', (_name, r) => {
    // both rides cover the whole route
    expect(r.battery_stop_reason).toBe('distance');
    expect(r.regen_stop_reason).toBe('distance');
    // (where nothing is regenerated the two rides differ only by the integrator's tolerance)
    expect(r.change_pct).toBeGreaterThanOrEqual(-1e-6);
    // Energy bound: the battery saves at most what the chain put back (1 % for the pack's losses on the way).
    expect(r.battery_mode_wh - r.regen_mode_wh).toBeLessThanOrEqual(r.regen_wh * 1.01 + 1e-6);
    if (r.regen_wh === 0) expect(Math.abs(r.change_pct)).toBeLessThan(1e-6);
  });
});
