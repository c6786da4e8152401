/**
 * Physical sanity of the road model over every built-in route × preset × drive mode: the
 * speed never exceeds what drag allows against the steepest descent and the most power
 * the pack and the rider can give, the bike never goes backwards, and the ledger closes.
 *
 * The bound, with no rolling loss (which only lowers the speed) and the thinnest air the
 * routes reach (ρ ≥ 1.0 kg/m³ below 1000 m at ≤ 30 °C):
 *
 *   ½ ρ CdA v³ = m g sin θ_desc v + P_max,   P_max = I_batt,max · V_ocv(1) + P_rider
 */
import { describe, expect, it } from 'vitest';
import { MODELS } from '../src/sim/models.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { DRIVE_MODES } from '../src/sim/plant.ts';
import { PRESETS, presetSettings } from '../src/sim/presets.ts';
import { roadOfRoute } from '../src/sim/rideRoad.ts';
import { LIBRARY_ROUTES } from '../src/sim/routeLibrary.ts';
import { runModelRide } from '../src/sim/run.ts';
import { settingInfo } from '../src/sim/plant.ts';
import { core } from './helpers.ts';

const RHO_MIN_KGM3 = 1.0;
const G = settingInfo('gravity_mps2').default;
/** Four hours of riding: enough to reach every steady state, short enough for open-ended profiles. */
const MAX_TIME_S = 4 * 3600;
const DENSE_TOL_M = 1e-6;

function roadModelBuilt(): boolean {
  try {
    const p = MODELS.road.create(core);
    try {
      p.setGradeTable([0], [0]);
      p.set('max_time_s', 1);
      return p.advanceFixed(0.05, 40) !== 'numeric-error' && p.read('time_s') > 0;
    } finally {
      p.destroy();
    }
  } catch {
    return false;
  }
}

/** The positive root of a v³ − b v − c = 0 (a, c > 0), by bisection. */
function cubicRoot(a: number, b: number, c: number): number {
  let lo = 0;
  let hi = 1;
  while (a * hi ** 3 - b * hi - c < 0) hi *= 2;
  for (let k = 0; k < 200; k++) {
    const mid = (lo + hi) / 2;
    if (a * mid ** 3 - b * mid - c < 0) lo = mid;
    else hi = mid;
  }
  return hi;
}

const cases = LIBRARY_ROUTES.flatMap((r) => PRESETS.flatMap((p) => DRIVE_MODES.map((m) => [r.id, p.id, m] as const)));

describe.skipIf(!roadModelBuilt())('road model sanity: every route × preset × mode (skipped until the wasm has it)', () => {
  it.each(cases)('%s, %s, %s', (routeId, presetId, mode) => {
    const settings = { ...presetSettings(presetId), drive_mode: DRIVE_MODES.indexOf(mode), max_time_s: MAX_TIME_S };
    const road = roadOfRoute(loadLibraryRoute(routeId));
    const r = runModelRide(core, MODELS.road, settings, road, { record_interval_s: 5 });
    const s = r.summary;
    expect(['distance', 'voltage-low', 'time', 'stalled', 'walk']).toContain(s.stop_reason);

    const plant = MODELS.road.create(core, settings);
    const ocvFull = plant.batteryOcv(1);
    plant.destroy();
    const m = settings.bike_mass_kg! + settingInfo('rider_mass_kg').default + settingInfo('cargo_mass_kg').default;
    const descent = Math.max(0, ...road.grade.angle_rad.map((a) => -a));
    const pMax = settings.ctrl_batt_current_max_a! * ocvFull + settings.rider_power_w!;
    const vMax = cubicRoot(0.5 * RHO_MIN_KGM3 * settings.cda_m2!, m * G * Math.sin(descent), pMax);
    expect(s.max_speed_mps).toBeLessThanOrEqual(vMax);

    const series = r.series!;
    const cols = series.columns.length;
    const x = series.columns.indexOf('distance_m');
    const v = series.columns.indexOf('speed_mps');
    for (let k = 0; k < series.rows; k++) {
      expect(series.data[k * cols + x]).toBeGreaterThanOrEqual(0);
      expect(series.data[k * cols + v]).toBeGreaterThanOrEqual(0);
      // Rows come from the integrator's dense output, good to far better than a micrometre.
      if (k > 0) expect(series.data[k * cols + x]).toBeGreaterThanOrEqual(series.data[(k - 1) * cols + x] - DENSE_TOL_M);
    }
    expect(Math.abs(s.energy_balance_rel_error)).toBeLessThan(1e-9);
    // The route's end is an event, located to within the event tolerance.
    if (road.length_m !== undefined) expect(s.distance_m).toBeLessThanOrEqual(road.length_m + DENSE_TOL_M);
  });
});
