/**
 * npm run bench — speed of the plant, native (gcc) and wasm (Node) in one run.
 * Targets (issue 2): wasm fixed-step ≥ 0.8× native; one adaptive
 * thesis-s1-battery-70 run under 50 µs with its distance within 1e-5 of a
 * tight-tolerance run. Issue 9: one road-model run over reconstructed test drive 1, every
 * element on, the whole ride, ≤ 300 µs wasm (CPU time) at ≤ 1e-6 relative distance error against an
 * rtol 1e-13 run. Prints a table and one JSON line. Not a test: nothing fails.
 */
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { loadEbikeNode } from '../src/sim/node/loadWasm.ts';
import { loadLibraryRoute } from '../src/sim/node/routeFiles.ts';
import { Board, Rig } from '../src/sim/board.ts';
import { Plant } from '../src/sim/plant.ts';
import { roadBenchPlant } from './roadBenchRide.ts';
import { runRide } from '../src/sim/run.ts';
import { SCENARIOS } from '../src/sim/scenarios.ts';

const BENCH_RTOL = Number(process.env.BENCH_RTOL ?? 1e-7);
/** The road model's run (issue 9): tolerance (rtol = atol_scale); the ride goes to its end (the
 * route's end or a stop rule: this one trips the low-voltage cut-off at the last stop sign). */
const ROAD_RTOL = Number(process.env.ROAD_RTOL ?? 3e-5);
/** Two more tolerances whose end-of-ride errors are shown, and the mid-ride check time. */
const ROAD_SWEEP_RTOLS = [1e-4, 1e-5];
const ROAD_MID_S = 2400;
/** Every ROAD_CHECK_S of the ride, a run that ends there against an rtol 1e-13 run that does:
 * the relative distance error at one time depends on where it falls (a stop puts both runs back
 * on the sign; a pull-away shows the lag), so the worst and the mean over the ride are printed. */
const ROAD_CHECK_S = 100;
/** A second tolerance whose checks and time are printed: the loosest measured to keep every check
 * within 1e-6 (docs/model.md, "The closed-form dwell and the landed events"). */
const ROAD_ACCURATE_RTOL = Number(process.env.ROAD_ACCURATE_RTOL ?? 1e-5);
const ROAD_FIXTURE = fileURLToPath(new URL('../tests/fixtures/road/test-drive-1.txt', import.meta.url));
const FIXED_STEPS = 300_000;
/** Rig steps (the board in the loop, one 50 ms pass per step) per measurement. */
const RIG_STEPS = 100_000;
const RUNS = 1000;

const nativeBin = fileURLToPath(new URL('../native/build/bench_plant', import.meta.url));
const native = JSON.parse(
  execFileSync(
    nativeBin,
    [String(BENCH_RTOL), String(FIXED_STEPS), String(RUNS), String(RIG_STEPS), ROAD_FIXTURE, String(ROAD_RTOL)],
    { encoding: 'utf8' },
  ),
);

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
let t0: number;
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

// The board in the loop, as bench_plant.c measures it: power mode on the flat with a battery
// that never runs out, the actuator settled; then shifting gear 3 ↔ 7 every 2 s.
const rigPlant = new Plant(core, { cb_f: 1e9, stop_below_on: 0 });
rigPlant.setGradeTable([0], [0]);
const board = new Board(core);
const rig = new Rig(core);
let rigStepsPerS = 0;
let rigShiftStepsPerS = 0;
let rigDistance = 0;
for (let rep = 0; rep < 5; rep++) {
  rigPlant.reset();
  board.reset({ adc_bits: 8, start_gear: 3 });
  rig.reset();
  rig.pressKey('2');
  rig.advance(rigPlant, board, 0.05, 20);
  if (rep === 0) for (let k = 0; k < 100; k++) rig.advance(rigPlant, board, 0.05, 1000); // warm-up (optimizing tier)
  t0 = performance.now();
  rig.advance(rigPlant, board, 0.05, RIG_STEPS);
  rigStepsPerS = Math.max(rigStepsPerS, RIG_STEPS / ((performance.now() - t0) / 1000));
  rigDistance = rigPlant.read('distance_m');
  t0 = performance.now();
  for (let k = 0; k < RIG_STEPS; k += 40) {
    rig.pressKey('1');
    rig.pressKey((k / 40) % 2 ? '3' : '7');
    rig.advance(rigPlant, board, 0.05, 40);
  }
  rigShiftStepsPerS = Math.max(rigShiftStepsPerS, RIG_STEPS / ((performance.now() - t0) / 1000));
  board.takeTx();
}
rig.dispose();
board.dispose();
rigPlant.destroy();

// The road model's bench ride (roadBenchRide.ts, as bench_plant.c's bench_road_setup). One run is
// the whole ride, to where it ends (the route's end or a stop rule); its distance and time there
// are compared with an rtol 1e-13 run, and so is the distance ROAD_MID_S into the ride, where a
// time lag shows.
const roadPlant = roadBenchPlant(core, 1e-13);
const setRoadTol = (rtol: number) => {
  roadPlant.set('rtol', rtol);
  roadPlant.set('atol_scale', rtol);
};
setRoadTol(1e-13);
roadPlant.reset();
roadPlant.advanceAdaptive(ROAD_MID_S);
const roadTightMid = roadPlant.read('distance_m');
roadPlant.advanceAdaptive();
const roadTight = roadPlant.read('distance_m');
const roadTightTime = roadPlant.read('time_s');
const roadSweep = ROAD_SWEEP_RTOLS.map((rtol) => {
  setRoadTol(rtol);
  roadPlant.reset();
  roadPlant.advanceAdaptive();
  return {
    rtol,
    distance_rel_error: Math.abs(roadPlant.read('distance_m') - roadTight) / roadTight,
    time_rel_error: Math.abs(roadPlant.read('time_s') - roadTightTime) / roadTightTime,
    rhs_evals: roadPlant.read('rhs_evals'),
  };
});
setRoadTol(ROAD_RTOL);
roadPlant.reset();
roadPlant.advanceAdaptive(ROAD_MID_S);
const roadMidRel = Math.abs(roadPlant.read('distance_m') - roadTightMid) / roadTightMid;
const roadChecks: { t_s: number; rel: number }[] = [];
const roadChecksAccurate: { t_s: number; rel: number }[] = [];
for (let t = ROAD_CHECK_S; t < roadTightTime; t += ROAD_CHECK_S) {
  setRoadTol(1e-13);
  roadPlant.reset();
  roadPlant.advanceAdaptive(t);
  const tight = roadPlant.read('distance_m');
  setRoadTol(ROAD_RTOL);
  roadPlant.reset();
  roadPlant.advanceAdaptive(t);
  roadChecks.push({ t_s: t, rel: Math.abs(roadPlant.read('distance_m') - tight) / tight });
  setRoadTol(ROAD_ACCURATE_RTOL);
  roadPlant.reset();
  roadPlant.advanceAdaptive(t);
  roadChecksAccurate.push({ t_s: t, rel: Math.abs(roadPlant.read('distance_m') - tight) / tight });
}
const worstOf = (c: { t_s: number; rel: number }[]) => c.reduce((a, b) => (b.rel > a.rel ? b : a), { t_s: 0, rel: 0 });
const meanOf = (c: { t_s: number; rel: number }[]) => c.reduce((a, b) => a + b.rel, 0) / Math.max(1, c.length);
// The same ride at the accurate tolerance: CPU time and work (after the main measurement's warm-up below).
const timeRoad = (): number => {
  let best = Infinity;
  for (let rep = 0; rep < 5; rep++) {
    const c0 = process.cpuUsage();
    for (let k = 0; k < 100; k++) {
      roadPlant.reset();
      roadPlant.advanceAdaptive();
    }
    const c = process.cpuUsage(c0);
    best = Math.min(best, (c.user + c.system) / 100);
  }
  return best;
};
setRoadTol(ROAD_RTOL);
const roadCheckWorst = worstOf(roadChecks);
const roadCheckMean = meanOf(roadChecks);
const roadAccWorst = worstOf(roadChecksAccurate);
const roadAccMean = meanOf(roadChecksAccurate);
for (let k = 0; k < 200; k++) {
  roadPlant.reset();
  roadPlant.advanceAdaptive();
}
// CPU time (user + system) of this process, not wall time: on a shared, loaded machine the wall
// clock counts other processes' turns too.
let roadUs = Infinity;
const ROAD_RUNS = 100;
for (let rep = 0; rep < 5; rep++) {
  const c0 = process.cpuUsage();
  for (let k = 0; k < ROAD_RUNS; k++) {
    roadPlant.reset();
    roadPlant.advanceAdaptive();
  }
  const c = process.cpuUsage(c0);
  roadUs = Math.min(roadUs, (c.user + c.system) / ROAD_RUNS);
}
const roadDistance = roadPlant.read('distance_m');
const roadTime = roadPlant.read('time_s');
const roadStatus = roadPlant.status;
const roadRel = Math.abs(roadDistance - roadTight) / roadTight;
const roadTimeRel = Math.abs(roadTime - roadTightTime) / roadTightTime;
const roadSteps = roadPlant.read('steps');
const roadEvals = roadPlant.read('rhs_evals');
const roadEvents = roadPlant.read('events');
setRoadTol(ROAD_ACCURATE_RTOL);
const roadAccUs = timeRoad();
const roadAccEvals = roadPlant.read('rhs_evals');
roadPlant.destroy();
const prof = native.road_profile ?? {};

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
  ['native rig, board in the loop (dt 0.05 s, settled)', `${(native.rig_steps_per_s / 1e6).toFixed(3)} M steps/s`],
  ['wasm rig, board in the loop (dt 0.05 s, settled)', `${(rigStepsPerS / 1e6).toFixed(3)} M steps/s`],
  ['rig distances agree', String(native.rig_distance_m === rigDistance)],
  ['native rig, shifting gear every 2 s', `${(native.rig_shifting_steps_per_s / 1e3).toFixed(1)} k steps/s`],
  ['wasm rig, shifting gear every 2 s', `${(rigShiftStepsPerS / 1e3).toFixed(1)} k steps/s`],
  [`scenario suite (${SCENARIOS.length} scenarios × 2 variants, adaptive, wasm)`, `${suiteMs.toFixed(1)} ms`],
  [`road model, test drive 1, every element on, whole ride, rtol ${ROAD_RTOL}, wasm`, `${roadUs.toFixed(1)} µs CPU/run (target ≤ 300)`],
  [`road model, same run, native`, `${native.road_run_us.toFixed(1)} µs CPU/run`],
  ['road ride end (wasm)', `${(roadDistance / 1000).toFixed(3)} km at ${(roadTime / 60).toFixed(1)} min, ${roadStatus}`],
  ['road end distance vs rtol 1e-13 (target ≤ 1e-6)', roadRel.toExponential(2)],
  ['road end time vs rtol 1e-13', roadTimeRel.toExponential(2)],
  [`road distance ${ROAD_MID_S} s in vs rtol 1e-13 (mid-ride check)`, roadMidRel.toExponential(2)],
  [
    `road distance every ${ROAD_CHECK_S} s (a run ending there) vs rtol 1e-13: worst / mean`,
    `${roadCheckWorst.rel.toExponential(2)} at ${roadCheckWorst.t_s} s / ${roadCheckMean.toExponential(2)}`,
  ],
  [
    `road at rtol ${ROAD_ACCURATE_RTOL}, wasm: CPU/run, right-hand sides, checks worst / mean`,
    `${roadAccUs.toFixed(1)} µs, ${roadAccEvals}, ${roadAccWorst.rel.toExponential(2)} at ${roadAccWorst.t_s} s / ${roadAccMean.toExponential(2)}`,
  ],
  ...roadSweep.map((r): [string, string] => [
    `road at rtol ${r.rtol}: end distance / end time error, evaluations`,
    `${r.distance_rel_error.toExponential(2)} / ${r.time_rel_error.toExponential(2)}, ${r.rhs_evals}`,
  ]),
  ['road steps / right-hand sides / events', `${roadSteps} / ${roadEvals} / ${roadEvents}`],
  [
    'road (native) attempts / rejected / event steps / element evals / probes',
    `${prof.attempts} / ${prof.rejected} / ${prof.event_steps} / ${prof.element_evals} / ${prof.probes}`,
  ],
  ['road (native) events by guard', Object.entries(prof.events ?? {}).map(([k, v]) => `${k} ${v}`).join(', ')],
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
    native_rig_steps_per_s: native.rig_steps_per_s,
    wasm_rig_steps_per_s: rigStepsPerS,
    native_rig_shifting_steps_per_s: native.rig_shifting_steps_per_s,
    wasm_rig_shifting_steps_per_s: rigShiftStepsPerS,
    road_run_us_wasm: roadUs,
    road_run_us_native: native.road_run_us,
    road_distance_rel_error: roadRel,
    road_time_rel_error: roadTimeRel,
    road_mid_distance_rel_error: roadMidRel,
    road_checkpoint_distance_rel_error_worst: roadCheckWorst.rel,
    road_checkpoint_distance_rel_error_worst_t_s: roadCheckWorst.t_s,
    road_checkpoint_distance_rel_error_mean: roadCheckMean,
    road_accurate_rtol: ROAD_ACCURATE_RTOL,
    road_accurate_run_us_wasm: roadAccUs,
    road_accurate_rhs_evals: roadAccEvals,
    road_accurate_checkpoint_worst: roadAccWorst.rel,
    road_accurate_checkpoint_mean: roadAccMean,
    road_sweep: roadSweep,
    road_steps: roadSteps,
    road_rhs_evals: roadEvals,
    road_events: roadEvents,
    road_profile_native: prof,
  }),
);
