/**
 * The road model's bench ride, shared by bench.ts and roadAB.ts (and mirrored natively by
 * native/host/bench_road_setup.h): reconstructed test drive 1 with every element on —
 * regeneration through the chain at the 20 stop signs and on descents (speed limit 8 m/s), a
 * 100 W rider with pedal assist, CVT shifting and a target speed, wind against a heading that
 * turns through the compass, two surfaces.
 */
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { Plant } from '../src/sim/plant.ts';
import type { EbikeCore } from '../src/sim/wasm/ebikeCore.ts';

const road = loadLibraryRoute('reconstructed-test-drive-1');
export const ROAD_LENGTH_M = road.length_m ?? 19479.867290654223;

/** A plant on the bench ride at tolerance rtol (rtol = atol_scale), reset and ready to advance. */
export function roadBenchPlant(core: EbikeCore, rtol: number): Plant {
  const p = new Plant(core, {
    model_variant: 2,
    drive_mode: 1,
    headwind_mps: 1,
    wind_speed_mps: 3,
    wind_from_deg: 250,
    rider_power_w: 100,
    pas_level: 1,
    rider_shifts_cvt: 1,
    rider_speed_limit_mps: 8,
    rider_target_speed_mps: 8.5,
    max_distance_m: ROAD_LENGTH_M,
  });
  const hx = Array.from({ length: 32 }, (_, k) => (ROAD_LENGTH_M * k) / 31);
  p.setGradeTable(road.grade.distance_m, road.grade.angle_rad);
  p.setStops(road.stops_m ?? []);
  p.setHeadingTable(hx, hx.map((_, k) => 0.37 * k));
  p.setSurfaceTable([3000, 9000, 12000], [0.009, 0.005, 0.012]);
  p.set('rtol', rtol);
  p.set('atol_scale', rtol);
  return p;
}
