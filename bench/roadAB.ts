/**
 * The road model's bench ride (bench.ts's: reconstructed test drive 1, every element on, rtol
 * ROAD_RTOL, the whole ride) in Node wasm for two builds in one process, runs alternating, so
 * their ratio is measured under the same load: `tsx bench/roadAB.ts [a.wasm] [b.wasm]` (b
 * defaults to public/wasm/ebike.wasm). CPU time (process.cpuUsage), best of REPS per build.
 */
import { loadEbikeNode, WASM_PATH } from '../src/sim/node/loadWasm.ts';
import { roadBenchPlant } from './roadBenchRide.ts';

const ROAD_RTOL = Number(process.env.ROAD_RTOL ?? 3e-5);
const RUNS = 50;
const REPS = 8;
const paths = [process.argv[2] ?? WASM_PATH, process.argv[3] ?? WASM_PATH];
const ridePlant = (path: string) => roadBenchPlant(loadEbikeNode(path), ROAD_RTOL);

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
