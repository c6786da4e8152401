/**
 * The road model's bench ride (bench.ts's: reconstructed test drive 1, every element on, rtol
 * ROAD_RTOL, the whole ride) in Node wasm for two builds in one process, runs alternating, so
 * their ratio is measured under the same load: `tsx bench/roadAB.ts [a.wasm] [b.wasm]` (b
 * defaults to public/wasm/ebike.wasm). CPU time (process.cpuUsage), best of REPS per build.
 */
import { loadEbikeNode, WASM_PATH } from '../src/sim/node/loadWasm.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { Plant } from '../src/sim/plant.ts';

const ROAD_RTOL = Number(process.env.ROAD_RTOL ?? 3e-5);
const RUNS = 50;
const REPS = 8;
const paths = [process.argv[2] ?? WASM_PATH, process.argv[3] ?? WASM_PATH];
const road = loadLibraryRoute('reconstructed-test-drive-1');
const length = road.length_m ?? 19479.867290654223;

function ridePlant(path: string): Plant {
  const p = new Plant(loadEbikeNode(path), {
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
    max_distance_m: length,
  });
  const hx = Array.from({ length: 32 }, (_, k) => (length * k) / 31);
  p.setGradeTable(road.grade.distance_m, road.grade.angle_rad);
  p.setStops(road.stops_m ?? []);
  p.setHeadingTable(hx, hx.map((_, k) => 0.37 * k));
  p.setSurfaceTable([3000, 9000, 12000], [0.009, 0.005, 0.012]);
  p.set('rtol', ROAD_RTOL);
  p.set('atol_scale', ROAD_RTOL);
  return p;
}

const plants = paths.map(ridePlant);
for (const p of plants)
  for (let k = 0; k < 200; k++) {
    p.reset();
    p.advanceAdaptive();
  }
const best = [Infinity, Infinity];
for (let rep = 0; rep < REPS; rep++)
  plants.forEach((p, i) => {
    const c0 = process.cpuUsage();
    for (let k = 0; k < RUNS; k++) {
      p.reset();
      p.advanceAdaptive();
    }
    const c = process.cpuUsage(c0);
    best[i] = Math.min(best[i], (c.user + c.system) / RUNS);
  });
plants.forEach((p, i) =>
  console.log(
    `${paths[i]}: ${best[i].toFixed(1)} µs CPU/run, ${p.read('distance_m').toFixed(6)} m, steps ${p.read('steps')}, ` +
      `rhs ${p.read('rhs_evals')}, events ${p.read('events')}`,
  ),
);
console.log(`ratio b/a: ${(best[1] / best[0]).toFixed(3)}`);
