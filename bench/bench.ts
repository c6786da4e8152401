/**
 * npm run bench — speed of the plant, native (gcc) and wasm (Node) in one run.
 * Targets (issue 2): wasm fixed-step ≥ 0.8× native; one adaptive
 * thesis-s1-battery-70 run under 50 µs with its distance within 1e-5 of a
 * tight-tolerance run. Prints a table and one JSON line. Not a test: nothing fails.
 */
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { loadEbikeNode } from '../src/sim/node/loadWasm.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { Plant } from '../src/sim/plant.ts';
import { runRide } from '../src/sim/run.ts';
import { SCENARIOS } from '../src/sim/scenarios.ts';

const BENCH_RTOL = Number(process.env.BENCH_RTOL ?? 1e-7);
const FIXED_STEPS = 300_000;
const RUNS = 1000;

const nativeBin = fileURLToPath(new URL('../native/build/bench_plant', import.meta.url));
const native = JSON.parse(execFileSync(nativeBin, [String(BENCH_RTOL), String(FIXED_STEPS), String(RUNS)], { encoding: 'utf8' }));

const core = loadEbikeNode();
const plant = new Plant(core);
plant.setGradeTable([0], [0]);

// Best of five repetitions: these machines are noisy, and the minimum is the least
// disturbed measurement.
// V8 runs wasm in its baseline tier first and swaps in optimized code only on a
// later call, so the warm-up is many short calls, not one long one.
for (let k = 0; k < 300; k++) plant.advanceFixed(0.05, 1000);
for (let k = 0; k < 300; k++) {
  plant.reset();
  plant.advanceAdaptive();
}
plant.set('rtol', 1e-13);
plant.reset();
plant.advanceAdaptive();
const tightDistance = plant.read('distance_m');

let wasmFixedStepsPerS = 0;
let wasmFixedDistance = 0;
let adaptiveUs = Infinity;
let t0 = 0;
for (let rep = 0; rep < 5; rep++) {
  plant.set('rtol', 1e-10);
  plant.reset();
  t0 = performance.now();
  plant.advanceFixed(0.05, FIXED_STEPS);
  wasmFixedStepsPerS = Math.max(wasmFixedStepsPerS, FIXED_STEPS / ((performance.now() - t0) / 1000));
  wasmFixedDistance = plant.read('distance_m');

  plant.set('rtol', BENCH_RTOL);
  t0 = performance.now();
  for (let k = 0; k < RUNS; k++) {
    plant.reset();
    plant.advanceAdaptive();
  }
  adaptiveUs = Math.min(adaptiveUs, ((performance.now() - t0) / RUNS) * 1000);
}
const adaptiveDistance = plant.read('distance_m');
const adaptiveRel = Math.abs(adaptiveDistance - tightDistance) / tightDistance;
plant.destroy();

// The whole suite: every scenario, both variants, from route file to summary.
t0 = performance.now();
for (const s of SCENARIOS) {
  const grade = loadLibraryRoute(s.routeId).grade;
  for (const model of [0, 1]) runRide(core, { ...s.settings, model_variant: model }, grade);
}
const suiteMs = performance.now() - t0;

const rows: [string, string][] = [
  ['native fixed-step (dt 0.05 s)', `${(native.fixed_steps_per_s / 1e6).toFixed(3)} M steps/s`],
  ['wasm fixed-step (dt 0.05 s)', `${(wasmFixedStepsPerS / 1e6).toFixed(3)} M steps/s`],
  ['wasm / native ratio (target ≥ 0.8), best of 5 each', (wasmFixedStepsPerS / native.fixed_steps_per_s).toFixed(3)],
  ['fixed-step distances agree', String(native.fixed_distance_m === wasmFixedDistance)],
  [`adaptive thesis-s1-battery-70, rtol ${BENCH_RTOL}, wasm`, `${adaptiveUs.toFixed(1)} µs/run (target < 50)`],
  [`adaptive thesis-s1-battery-70, rtol ${BENCH_RTOL}, native`, `${native.adaptive_run_us.toFixed(1)} µs/run`],
  ['adaptive distance vs rtol 1e-13 (target < 1e-5)', adaptiveRel.toExponential(2)],
  ['adaptive steps / right-hand sides', `${native.adaptive_steps} / ${native.adaptive_rhs_evals}`],
  [`scenario suite (${SCENARIOS.length} scenarios × 2 variants, adaptive, wasm)`, `${suiteMs.toFixed(1)} ms`],
];
const width = Math.max(...rows.map(([k]) => k.length));
for (const [k, v] of rows) console.log(`${k.padEnd(width)}  ${v}`);
console.log(
  JSON.stringify({
    native_fixed_steps_per_s: native.fixed_steps_per_s,
    wasm_fixed_steps_per_s: wasmFixedStepsPerS,
    wasm_native_ratio: wasmFixedStepsPerS / native.fixed_steps_per_s,
    adaptive_run_us_wasm: adaptiveUs,
    adaptive_run_us_native: native.adaptive_run_us,
    adaptive_distance_rel_error: adaptiveRel,
    suite_ms: suiteMs,
  }),
);
