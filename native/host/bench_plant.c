/*
 * bench_plant — native speed of the plant, for comparison with the wasm build
 * (bench/bench.ts runs both in one go). Prints one JSON object.
 *   fixed:    thesis-s1-battery-70, dt = 0.05 s, steps per second
 *   adaptive: thesis-s1-battery-70 start to stop at the given rtol, µs per run
 *   rig:      the board in the loop (rig.h), dt = 0.05 s (one board pass per step), steps per
 *             second: in power mode with the actuator at rest, and shifting gear every 2 s
 */
#define _POSIX_C_SOURCE 199309L
#include "../plant.h"
#include "../rig.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv) {
  const double rtol = argc > 1 ? atof(argv[1]) : 1e-7;
  const int fixed_steps = argc > 2 ? atoi(argv[2]) : 300000;
  const int runs = argc > 3 ? atoi(argv[3]) : 2000;
  const int rig_steps = argc > 4 ? atoi(argv[4]) : 100000;
  plant *p = plant_create();
  const double x[] = {0.0}, a[] = {0.0};
  plant_set_grade_table(p, x, a, 1);

  /* Best of five repetitions: these machines are noisy and the minimum is the
   * least disturbed measurement. Fixed steps never reach the stop here:
   * 300 000 × 0.05 s < 277 min. */
  double fixed_s = 1e300, adaptive_s = 1e300, fixed_distance = 0.0, distance = 0.0;
  for (int rep = 0; rep < 5; ++rep) {
    plant_set(p, PLANT_S_RTOL, 1e-10);
    plant_reset(p);
    double t0 = now_s();
    plant_advance_fixed(p, 0.05, fixed_steps);
    const double dt = now_s() - t0;
    if (dt < fixed_s) fixed_s = dt;
    fixed_distance = plant_outputs(p)[PLANT_O_DISTANCE];

    plant_set(p, PLANT_S_RTOL, rtol);
    t0 = now_s();
    for (int k = 0; k < runs; ++k) {
      plant_reset(p);
      plant_advance_adaptive(p, 1e300);
    }
    const double per_run = (now_s() - t0) / runs;
    if (per_run < adaptive_s) adaptive_s = per_run;
    distance = plant_outputs(p)[PLANT_O_DISTANCE];
  }
  /* The rig: a big battery so the ride never ends, best of five like the rest. */
  double rig_s = 1e300, shift_s = 1e300, rig_distance = 0.0;
  board *b = board_create();
  rig *r = rig_create();
  plant_set(p, PLANT_S_CB, 1e9);
  plant_set(p, PLANT_S_STOP_LOW_ON, 0);
  for (int rep = 0; rep < 5; ++rep) {
    plant_reset(p);
    board_reset(b, 8, 3);
    rig_reset(r);
    rig_press_key(r, '2');
    rig_advance(r, p, b, 0.05, 20); /* power on, settled */
    double t0 = now_s();
    rig_advance(r, p, b, 0.05, rig_steps);
    const double dt = now_s() - t0;
    if (dt < rig_s) rig_s = dt;
    rig_distance = plant_outputs(p)[PLANT_O_DISTANCE];
    /* Gear 3 ↔ 7 every 2 s: the actuator moves about half the time. */
    t0 = now_s();
    for (int k = 0; k < rig_steps; k += 40) {
      rig_press_key(r, '1');
      rig_press_key(r, (k / 40) % 2 ? '3' : '7');
      rig_advance(r, p, b, 0.05, 40);
    }
    const double ds = now_s() - t0;
    if (ds < shift_s) shift_s = ds;
    uint8_t sink[BOARD_TX_CAP];
    while (board_tx_take(b, sink, (int)sizeof sink) > 0) {
    }
  }
  printf("{\"fixed_steps_per_s\": %.6g, \"fixed_distance_m\": %.17g, \"adaptive_run_us\": %.6g, "
         "\"adaptive_distance_m\": %.17g, \"adaptive_steps\": %g, \"adaptive_rhs_evals\": %g, "
         "\"rig_steps_per_s\": %.6g, \"rig_distance_m\": %.17g, \"rig_shifting_steps_per_s\": %.6g}\n",
         fixed_steps / fixed_s, fixed_distance, adaptive_s * 1e6, distance, plant_outputs(p)[PLANT_O_STEPS],
         plant_outputs(p)[PLANT_O_RHS_EVALS], rig_steps / rig_s, rig_distance, rig_steps / shift_s);
  rig_destroy(r);
  board_destroy(b);
  plant_destroy(p);
  return 0;
}
