/**
 * Physical sanity of the road model over every built-in route × preset × drive mode: the speed never exceeds
 * what drag and the grade allow, and the bike never moves backwards (so distance never goes negative).
 *
 * The bound is computed here, independently of the model: above the motor's Ke-limited top speed
 * (v = r·V_full/Ke: the back EMF reaches the full pack's open-circuit voltage) the motor can add no power,
 * so the bike can go faster only where gravity on the steepest descent plus the rider's full power beat
 * drag: ½·ρ·CdA·v³ = m·g·sin|θ|·v + P_rider, rolling resistance left out and ρ taken low (1.0 kg/m³, i.e.
 * at least 1500 m up or above 50 °C), both of which make the bound looser, never tighter.
 */
import { describe, expect, it } from 'vitest';
import { MODELS } from '../src/sim/models.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { DRIVE_MODES, type Settings } from '../src/sim/plant.ts';
import { PRESETS, presetSettings } from '../src/sim/presets.ts';
import { applyRoad, roadOfRoute } from '../src/sim/rideRoad.ts';
import { LIBRARY_ROUTES } from '../src/sim/routeLibrary.ts';
import { SETTINGS } from '../src/sim/plantLayout.generated.ts';
import { core } from './helpers.ts';

const RHO_LOW_KGM3 = 1.0;
const def = (name: string) => SETTINGS.find((s) => s.name === name)!.default;
const get = (s: Settings, name: string): number => (s as Record<string, number>)[name] ?? def(name);

/** Peak of a torque falling linearly with cadence: T_max·ω_max/4, at half the top cadence. */
const riderPeak_w = (s: Settings) => (get(s, 'rider_torque_max_nm') * ((get(s, 'rider_cadence_max_rpm') * Math.PI) / 30)) / 4;

/** Largest root of a·v³ − b·v − c = 0 (a, c > 0), by bisection. */
function terminal_mps(a: number, b: number, c: number): number {
  let lo = 0;
  let hi = 1;
  while (a * hi ** 3 - b * hi - c < 0) hi *= 2;
  for (let k = 0; k < 100; k++) {
    const mid = (lo + hi) / 2;
    if (a * mid ** 3 - b * mid - c < 0) lo = mid;
    else hi = mid;
  }
  return hi;
}

const MAX_TIME_S = 4 * 3600; // a modest runtime: four hours of riding at most

describe.each(PRESETS.map((p) => p.id))('preset %s', (presetId) => {
  it.each(LIBRARY_ROUTES.map((r) => r.id))('on %s, in every drive mode: speed within the drag/grade bound, never backwards', (routeId) => {
    const route = loadLibraryRoute(routeId);
    const road = roadOfRoute(route);
    const steepest = Math.max(0, ...road.grade.angle_rad.map((a) => -a));
    for (let mode = 0; mode < DRIVE_MODES.length; mode++) {
      const settings: Settings = { ...presetSettings(presetId), drive_mode: mode, max_time_s: MAX_TIME_S };
      const plant = MODELS.road.create(core, settings);
      try {
        applyRoad(plant, road);
        plant.reset();
        const vFull = plant.batteryOcv(1);
        const mass = get(settings, 'bike_mass_kg') + get(settings, 'rider_mass_kg') + get(settings, 'cargo_mass_kg');
        const pRider = Math.max(riderPeak_w(settings), get(settings, 'rider_power_w'));
        const vMotor = (get(settings, 'wheel_radius_m') * vFull) / get(settings, 'motor_ke_vs_per_rad');
        const vGravity = terminal_mps(0.5 * RHO_LOW_KGM3 * get(settings, 'cda_m2'), mass * get(settings, 'gravity_mps2') * Math.sin(steepest), pRider);
        const bound = Math.max(vMotor, vGravity);
        plant.record(10);
        plant.advanceAdaptive();
        const where = `${presetId} on ${routeId}, ${DRIVE_MODES[mode]}`;
        expect(plant.status, `${where}: ${plant.error()}`).not.toBe('numeric-error');
        const o = { max: plant.read('max_speed_mps'), min: plant.read('min_speed_mps'), x: plant.read('distance_m') };
        expect(Number.isFinite(o.max) && Number.isFinite(o.x), where).toBe(true);
        expect(o.max, `${where}: max speed against the bound ${bound.toFixed(2)} m/s`).toBeLessThanOrEqual(bound * 1.001);
        expect(o.min, where).toBeGreaterThanOrEqual(0);
        const s = plant.series();
        const c = s.columns.indexOf('distance_m');
        for (let k = 0; k < s.rows; k++) {
          const x = s.data[k * s.columns.length + c];
          expect(x, where).toBeGreaterThanOrEqual(0);
          // rows come from the dense output, the last from the final state: they agree to the integrator's
          // tolerance (a 1e-8 m step back was seen at a stall), not to the bit
          if (k > 0) expect(x, where).toBeGreaterThanOrEqual(s.data[(k - 1) * s.columns.length + c] - 1e-6);
        }
        if (route.length_m !== undefined) expect(o.x, where).toBeLessThanOrEqual(route.length_m * (1 + 1e-9));
      } finally {
        plant.destroy();
      }
    }
  });
});
