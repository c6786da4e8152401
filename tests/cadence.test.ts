/**
 * The road model's cadence is the rider's (native/road_rider.h, docs/model.md "Cadence and the
 * freewheel"): ω/g while the rider pushes the cranks, 0 while coasting on the freewheel. The tester
 * saw 197 rpm on the default Test drive 1 ride, 334.9 rpm on a hilly GPX and 275 rpm on the page,
 * against the rider's 130 rpm zero-torque cadence. The thesis variants keep their own ω/g.
 */
import { readdirSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { MODELS } from '../src/sim/models.ts';
import { loadLibraryRoute, ROUTES_DIR } from '../src/sim/node/routeFiles.ts';
import { presetSettings, PRESET_IDS } from '../src/sim/presets.ts';
import { roadOfRoute, type RideRoad } from '../src/sim/rideRoad.ts';
import { runModelRide } from '../src/sim/run.ts';
import { findScenario } from '../src/sim/scenarios.ts';
import { core } from './helpers.ts';

const ROUTE_IDS = readdirSync(ROUTES_DIR).filter((f) => f.endsWith('.json')).map((f) => f.replace(/\.json$/, ''));
const TWO_PI = 2 * Math.PI;

function column(series: { columns: readonly string[]; data: Float64Array }, name: string, row: number): number {
  return series.data[row * series.columns.length + series.columns.indexOf(name)];
}

describe('cadence with a freewheel (road model)', () => {
  it.each(ROUTE_IDS)('%s: no preset, pedalling or not, shows a cadence at or above the zero-torque cadence', (id) => {
    const road = roadOfRoute(loadLibraryRoute(id));
    for (const preset of PRESET_IDS) {
      for (const rider_power_w of [0, 150]) {
        const settings = { ...presetSettings(preset), rider_power_w, model_variant: 2 };
        const { summary, series } = runModelRide(core, MODELS.road, settings, road, { record_interval_s: 5 });
        const n0 = settings.rider_cadence_max_rpm!;
        expect(summary.max_pedal_rpm, `${preset}, ${rider_power_w} W`).toBeLessThan(n0);
        if (rider_power_w === 0) expect(summary.max_pedal_rpm, `${preset}: no effort, no cadence`).toBe(0);
        for (let k = 0; k < series!.rows; k++) {
          const rpm = column(series!, 'pedal_rpm', k);
          if (rpm === 0) continue;
          // Pedalling: the cranks at ω/g, the rider riding and putting power in.
          const wheel = column(series!, 'speed_mps', k) / settings.wheel_radius_m! / column(series!, 'gear_ratio', k) * (60 / TWO_PI);
          expect(rpm / wheel).toBeCloseTo(1, 12);
          expect(column(series!, 'rider_state', k)).toBe(0);
          expect(column(series!, 'rider_power_w', k)).toBeGreaterThan(0);
        }
      }
    }
  });

  it('a steep descent: the wheel would turn the cranks past the zero-torque cadence, and the rider coasts', () => {
    const road: RideRoad = { grade: { distance_m: [0, 3000], angle_rad: [-0.08, -0.08] }, length_m: 3000 };
    // No target speed (the prototype's 4.4 m/s would have the rider ease off, and coast, long before 130 rpm).
    const settings = { ...presetSettings('prototype'), rider_power_w: 150, rider_target_speed_mps: 0, drive_mode: 3, model_variant: 2 };
    const { series } = runModelRide(core, MODELS.road, settings, road, { record_interval_s: 1 });
    let coasting = 0;
    for (let k = 0; k < series!.rows; k++) {
      const wheel = column(series!, 'speed_mps', k) / settings.wheel_radius_m! / column(series!, 'gear_ratio', k) * (60 / TWO_PI);
      if (wheel >= settings.rider_cadence_max_rpm!) {
        coasting++;
        expect(column(series!, 'pedal_rpm', k)).toBe(0);
        expect(column(series!, 'rider_power_w', k)).toBe(0);
      } else expect(column(series!, 'pedal_rpm', k)).toBeCloseTo(wheel, 9);
    }
    expect(coasting).toBeGreaterThan(series!.rows / 2);
  });

  it('a climb on the legs alone: the cadence is ω/g', () => {
    const road: RideRoad = { grade: { distance_m: [0, 2000], angle_rad: [0.03, 0.03] }, length_m: 2000 };
    const settings = { ...presetSettings('prototype'), rider_power_w: 150, throttle: 0, model_variant: 2 };
    const { summary, series } = runModelRide(core, MODELS.road, settings, road, { record_interval_s: 1 });
    expect(summary.stop_reason).toBe('distance');
    const last = series!.rows - 2;
    const wheel = column(series!, 'speed_mps', last) / settings.wheel_radius_m! / column(series!, 'gear_ratio', last) * (60 / TWO_PI);
    expect(wheel).toBeGreaterThan(20);
    expect(column(series!, 'pedal_rpm', last)).toBeCloseTo(wheel, 12);
  });

  it('the thesis variants keep ω/g (their bond graph has no freewheel): the battery run\'s cranks turn unpushed', () => {
    for (const model of [MODELS.thesis, MODELS.corrected]) {
      const scenario = findScenario('thesis-s1-battery-70')!;
      const settings = { ...scenario.settings, model_variant: model.variant };
      const { summary, series } = runModelRide(core, model, settings, { grade: loadLibraryRoute(scenario.routeId).grade }, { record_interval_s: 60 });
      expect(settings.pedal_torque_nm ?? 0).toBe(0);
      expect(summary.max_pedal_rpm).toBeGreaterThan(0);
      const k = series!.rows - 1;
      const radius = settings.wheel_radius_m ?? 0.3345;
      const wheel = column(series!, 'speed_mps', k) / radius / (settings.gear_ratio ?? 1.4) * (60 / TWO_PI);
      expect(column(series!, 'pedal_rpm', k)).toBeCloseTo(wheel, 9);
    }
  });
});
