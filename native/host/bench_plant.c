/*
 * bench_plant — native speed of the plant, for comparison with the wasm build
 * (bench/bench.ts runs both in one go). Prints one JSON object.
 *   fixed:    thesis-s1-battery-70, dt = 0.05 s, steps per second
 *   adaptive: thesis-s1-battery-70 start to stop at the given rtol, µs per run
 *   rig:      the board in the loop (rig.h), dt = 0.05 s (one board pass per step), steps per
 *             second: in power mode with the actuator at rest, and shifting gear every 2 s
 *   road:     the road model over reconstructed test drive 1 (argv[5], the fixture written by
 *             scripts/export-road-fixture.ts) with every element on (bench_road_setup, which
 *             bench/bench.ts mirrors), adaptive at rtol argv[6] from the start to where the ride
 *             ends (the route's end or a stop rule; argv[7] can cut it short): µs per run; the
 *             distance and time at the end against an rtol 1e-13 run, at this rtol and at 1e-4 and
 *             1e-5 (µs of CPU time); the distance 2400 s in (mid-ride, where a time lag shows as distance); and
 *             where the work went (road_profile: attempts, rejections, events by guard)
 */
#define _POSIX_C_SOURCE 199309L
#include "../plant.h"
#include "../rig.h"
#include "../road.h"
#include "bench_road_setup.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* This process's CPU time (the road model's figure: on a shared, loaded machine the wall clock
 * counts other processes' turns too). */
static double cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv) {
  const double rtol = argc > 1 ? atof(argv[1]) : 1e-7;
  const int fixed_steps = argc > 2 ? atoi(argv[2]) : 300000;
  const int runs = argc > 3 ? atoi(argv[3]) : 2000;
  const int rig_steps = argc > 4 ? atoi(argv[4]) : 100000;
  const char *road_fixture = argc > 5 ? argv[5] : "tests/fixtures/road/test-drive-1.txt";
  const double road_rtol = argc > 6 ? atof(argv[6]) : 3e-5;
  const double road_t_end = argc > 7 ? atof(argv[7]) : 1e300;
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
  /* Read before the rig rides on with the same plant (it used to report the rig's steps). */
  const double adaptive_steps = plant_outputs(p)[PLANT_O_STEPS], adaptive_evals = plant_outputs(p)[PLANT_O_RHS_EVALS];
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
  /* The road model. */
  double *gx, *ga, *st, len;
  int gn, ns;
  double road_s = 1e300, road_x = 0.0, road_t = 0.0, road_tight = 0.0, road_tight_t = 0.0, road_steps = 0.0,
         road_evals = 0.0, road_events = 0.0, road_status = -1.0, mid_err = 0.0;
  static const double sweep_rtol[] = {1e-4, 1e-5};
  double sweep_dx[2] = {0.0, 0.0}, sweep_dt[2] = {0.0, 0.0}, sweep_evals[2] = {0.0, 0.0};
  char profile[1200] = "{}";
  if (read_road_fixture(road_fixture, &gx, &ga, &gn, &st, &ns, &len) == 0) {
    plant *q = plant_create();
    bench_road_setup(q, gx, ga, gn, st, ns, len);
    plant_set(q, PLANT_S_RTOL, 1e-13);
    plant_set(q, PLANT_S_ATOL_SCALE, 1e-13);
    plant_reset(q);
    plant_advance_adaptive(q, 2400.0);
    const double tight_mid = plant_outputs(q)[PLANT_O_DISTANCE];
    plant_advance_adaptive(q, road_t_end);
    road_tight = plant_outputs(q)[PLANT_O_DISTANCE];
    road_tight_t = plant_outputs(q)[PLANT_O_TIME];
    for (int k = 0; k < 2; ++k) {
      plant_set(q, PLANT_S_RTOL, sweep_rtol[k]);
      plant_set(q, PLANT_S_ATOL_SCALE, sweep_rtol[k]);
      plant_reset(q);
      plant_advance_adaptive(q, road_t_end);
      sweep_dx[k] = fabs(plant_outputs(q)[PLANT_O_DISTANCE] - road_tight) / road_tight;
      sweep_dt[k] = fabs(plant_outputs(q)[PLANT_O_TIME] - road_tight_t) / road_tight_t;
      sweep_evals[k] = plant_outputs(q)[PLANT_O_RHS_EVALS];
    }
    plant_set(q, PLANT_S_RTOL, road_rtol);
    plant_set(q, PLANT_S_ATOL_SCALE, road_rtol);
    plant_reset(q);
    plant_advance_adaptive(q, 2400.0);
    mid_err = fabs(plant_outputs(q)[PLANT_O_DISTANCE] - tight_mid) / tight_mid;
    const int road_runs = runs / 4 > 10 ? runs / 4 : 10;
    for (int rep = 0; rep < 5; ++rep) {
      const double t0 = cpu_s();
      for (int k = 0; k < road_runs; ++k) {
        plant_reset(q);
        plant_advance_adaptive(q, road_t_end);
      }
      const double per_run = (cpu_s() - t0) / road_runs;
      if (per_run < road_s) road_s = per_run;
    }
    road_x = plant_outputs(q)[PLANT_O_DISTANCE];
    road_t = plant_outputs(q)[PLANT_O_TIME];
    road_status = plant_status_of(q);
    road_steps = plant_outputs(q)[PLANT_O_STEPS];
    road_evals = plant_outputs(q)[PLANT_O_RHS_EVALS];
    road_events = plant_outputs(q)[PLANT_O_EVENTS];
    /* The same ride on a road object of its own (the plant keeps its road private), for where
     * the work goes: attempts, rejections, events by guard, evaluations of any kind. */
    {
      double set[PLANT_NSETTINGS];
      for (int id = 0; id < PLANT_NSETTINGS; ++id) set[id] = plant_get(q, id);
      road *rd = road_create(set);
      bench_road_tables(rd, gx, ga, gn, st, ns, len);
      road_reset(rd);
      road_advance_adaptive(rd, road_t_end);
      const road_profile *pr = road_get_profile(rd);
      int n = snprintf(profile, sizeof profile,
                       "{\"attempts\": %ld, \"rejected\": %ld, \"event_steps\": %ld, \"element_evals\": %ld, "
                       "\"probes\": %ld, \"same_as_plant\": %s, \"events\": {",
                       pr->attempts, pr->rejected, pr->event_steps, pr->evals_all, pr->probes,
                       road_outputs(rd)[PLANT_O_DISTANCE] == road_x ? "true" : "false");
      const char *sep = "";
      for (int k = 0; k < ROAD_PROFILE_GUARDS && n < (int)sizeof profile - 40; ++k)
        if (pr->events_by_guard[k]) {
          n += snprintf(profile + n, sizeof profile - (size_t)n, "%s\"%s\": %ld", sep, road_guard_name(k),
                        pr->events_by_guard[k]);
          sep = ", ";
        }
      snprintf(profile + n, sizeof profile - (size_t)n, "}}");
      road_destroy(rd);
    }
    plant_destroy(q);
    free(gx);
    free(ga);
    free(st);
  }
  printf("{\"fixed_steps_per_s\": %.6g, \"fixed_distance_m\": %.17g, \"adaptive_run_us\": %.6g, "
         "\"adaptive_distance_m\": %.17g, \"adaptive_steps\": %g, \"adaptive_rhs_evals\": %g, "
         "\"rig_steps_per_s\": %.6g, \"rig_distance_m\": %.17g, \"rig_shifting_steps_per_s\": %.6g, "
         "\"road_run_us\": %.6g, \"road_distance_m\": %.17g, \"road_time_s\": %.17g, \"road_status\": %g, "
         "\"road_tight_distance_m\": %.17g, \"road_tight_time_s\": %.17g, \"road_mid_distance_rel_error\": %.3g, "
         "\"road_steps\": %g, \"road_rhs_evals\": %g, \"road_events\": %g, "
         "\"road_sweep\": [{\"rtol\": %g, \"distance_rel_error\": %.3g, \"time_rel_error\": %.3g, \"rhs_evals\": %g}, "
         "{\"rtol\": %g, \"distance_rel_error\": %.3g, \"time_rel_error\": %.3g, \"rhs_evals\": %g}], "
         "\"road_profile\": %s}\n",
         fixed_steps / fixed_s, fixed_distance, adaptive_s * 1e6, distance, adaptive_steps, adaptive_evals,
         rig_steps / rig_s, rig_distance, rig_steps / shift_s, road_s * 1e6, road_x, road_t, road_status, road_tight,
         road_tight_t, mid_err, road_steps, road_evals, road_events, sweep_rtol[0], sweep_dx[0], sweep_dt[0],
         sweep_evals[0], sweep_rtol[1], sweep_dx[1], sweep_dt[1], sweep_evals[1], profile);
  rig_destroy(r);
  board_destroy(b);
  plant_destroy(p);
  return 0;
}
