/*
 * road_checks — the bench's road-model accuracy figures, natively (results are bit for bit
 * the wasm build's): the ride of bench_plant.c's bench_road_setup at rtol argv[2] (default
 * 3e-5), its steps, attempts, right-hand sides and events, and the relative distance error
 * against an rtol 1e-13 run at the end and at every 100 s (a run that ends there against a
 * tight run that does, as bench/bench.ts measures it): the worst and the mean. argv[1] is the
 * fixture (tests/fixtures/road/test-drive-1.txt). argv[3] = 1 prints each check; 2 rides once at
 * rtol and prints its counts only (for callgrind: `make -s -C native road-callgrind`). Used to judge
 * integrator changes in docs/model.md; `make -s -C native road-checks`.
 */
#include "../plant.h"
#include "../road.h"
#include "bench_road_setup.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static void set_tol(plant *p, double rtol) {
  plant_set(p, PLANT_S_RTOL, rtol);
  plant_set(p, PLANT_S_ATOL_SCALE, rtol);
}

int main(int argc, char **argv) {
  const char *fixture = argc > 1 ? argv[1] : "tests/fixtures/road/test-drive-1.txt";
  const double rtol = argc > 2 ? atof(argv[2]) : 3e-5;
  const int verbose = argc > 3 ? atoi(argv[3]) : 0;
  double *gx, *ga, *st, len;
  int gn, ns;
  if (read_road_fixture(fixture, &gx, &ga, &gn, &st, &ns, &len) != 0) {
    fprintf(stderr, "road_checks: cannot read %s\n", fixture);
    return 1;
  }
  plant *p = plant_create();
  bench_road_setup(p, gx, ga, gn, st, ns, len);
  if (verbose == 2) {
    set_tol(p, rtol);
    plant_reset(p);
    plant_advance_adaptive(p, 1e300);
    const double *o = plant_outputs(p);
    printf("rtol %g: end %.6f m, steps %g, rhs %g, events %g\n", rtol, o[PLANT_O_DISTANCE], o[PLANT_O_STEPS],
           o[PLANT_O_RHS_EVALS], o[PLANT_O_EVENTS]);
    plant_destroy(p);
    return 0;
  }
  set_tol(p, 1e-13);
  plant_reset(p);
  plant_advance_adaptive(p, 1e300);
  const double tight_x = plant_outputs(p)[PLANT_O_DISTANCE], tight_t = plant_outputs(p)[PLANT_O_TIME];
  set_tol(p, rtol);
  plant_reset(p);
  plant_advance_adaptive(p, 1e300);
  const double *o = plant_outputs(p);
  printf("rtol %g: end %.3f m at %.1f s, status %d, steps %g, rhs %g, events %g, end dx %.2e, end dt %.2e\n", rtol,
         o[PLANT_O_DISTANCE], o[PLANT_O_TIME], plant_status_of(p), o[PLANT_O_STEPS], o[PLANT_O_RHS_EVALS],
         o[PLANT_O_EVENTS], fabs(o[PLANT_O_DISTANCE] - tight_x) / tight_x, fabs(o[PLANT_O_TIME] - tight_t) / tight_t);
  double worst = 0.0, worst_t = 0.0, sum = 0.0;
  int n = 0;
  for (double t = 100.0; t < tight_t; t += 100.0) {
    set_tol(p, 1e-13);
    plant_reset(p);
    plant_advance_adaptive(p, t);
    const double tight = plant_outputs(p)[PLANT_O_DISTANCE];
    set_tol(p, rtol);
    plant_reset(p);
    plant_advance_adaptive(p, t);
    const double rel = fabs(plant_outputs(p)[PLANT_O_DISTANCE] - tight) / tight;
    if (verbose) printf("  t %5.0f s: %.2e\n", t, rel);
    if (rel > worst) worst = rel, worst_t = t;
    sum += rel;
    n++;
  }
  printf("checks every 100 s: worst %.2e at %.0f s, mean %.2e (%d checks)\n", worst, worst_t, sum / n, n);
  /* Where the work went, on a road object of its own. */
  {
    double set[PLANT_NSETTINGS];
    for (int id = 0; id < PLANT_NSETTINGS; ++id) set[id] = plant_get(p, id);
    road *rd = road_create(set);
    bench_road_tables(rd, gx, ga, gn, st, ns, len);
    road_reset(rd);
    road_advance_adaptive(rd, 1e300);
    const road_profile *pr = road_get_profile(rd);
    printf("attempts %ld, rejected %ld, event steps %ld, element evals %ld, probes %ld, closed-form dwells %ld, level "
           "quadratures %ld\nevents:",
           pr->attempts, pr->rejected, pr->event_steps, pr->evals_all, pr->probes, pr->stand_jumps, pr->level_quads);
    for (int k = 0; k < ROAD_PROFILE_GUARDS; ++k)
      if (pr->events_by_guard[k]) printf(" %s %ld", road_guard_name(k), pr->events_by_guard[k]);
    printf("\n");
    road_destroy(rd);
  }
  plant_destroy(p);
  free(gx);
  free(ga);
  free(st);
  return 0;
}
