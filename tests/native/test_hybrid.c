/*
 * C unit tests of native/hybrid.h (the shared Dormand–Prince integrator with events)
 * against closed forms: exponential decay, a harmonic oscillator's energy, event times
 * and dense output.
 */
#include "hybrid.h"

#include <math.h>
#include <string.h>

#include "check.h"

static double rel(double a, double b) { return fabs(a - b) / fmax(fabs(b), 1e-300); }

/* ---- ẋ = −λx, x(0) = 1; a guard x − x_c crosses at t = ln(1/x_c)/λ ---------------- */

typedef struct {
  double lambda, x_cross;
  int stop, events, rhs_calls;
} decay_ctx;

static void decay_rhs(void *c, const double *x, double *dx) {
  decay_ctx *d = (decay_ctx *)c;
  d->rhs_calls++;
  dx[0] = -d->lambda * x[0];
}
static void decay_guards(void *c, double t, const double *x, double *g) {
  (void)t;
  decay_ctx *d = (decay_ctx *)c;
  g[0] = d->stop ? 1.0 : x[0] - d->x_cross;
}
static int decay_running(void *c) { return !((decay_ctx *)c)->stop; }
static void decay_events(void *c, hy_state *y, const int *crossed) {
  (void)y;
  decay_ctx *d = (decay_ctx *)c;
  if (crossed[0]) {
    d->events++;
    d->stop = 1;
  }
}
static const hy_system DECAY = {1, 1, 1, decay_rhs, decay_guards, NULL, NULL, decay_running, decay_events, 0};

static void init(hy_state *y, double x0, double tol) {
  memset(y, 0, sizeof *y);
  y->x[0] = x0;
  y->rtol = tol;
  for (int j = 0; j < HY_MAX_STATES; ++j) y->atol[j] = tol;
}

static void test_decay_adaptive(void) {
  decay_ctx d = {0.7, -1.0, 0, 0, 0}; /* the guard never crosses */
  hy_state y;
  init(&y, 1.0, 1e-12);
  const int r = hy_advance_adaptive(&DECAY, &d, &y, 10.0, 1.0, 100000);
  CHECK(r == HY_OK, "adaptive decay returns HY_OK, got %d", r);
  CHECK(y.t == 10.0, "the adaptive driver lands exactly on t_end, t = %.17g", y.t);
  CHECK(rel(y.x[0], exp(-7.0)) < 1e-9, "x(10) = %.15g vs e^-7 = %.15g", y.x[0], exp(-7.0));
  CHECK(d.events == 0, "no event when the guard stays positive");
}

/* A 5th-order method: halving the fixed step cuts the error by about 2^5. */
static void test_decay_fixed_order(void) {
  double errs[2];
  for (int k = 0; k < 2; ++k) {
    decay_ctx d = {1.0, -1.0, 0, 0, 0};
    hy_state y;
    init(&y, 1.0, 1e-6);
    const double dt = k == 0 ? 0.2 : 0.1;
    const int n = (int)(2.0 / dt + 0.5);
    for (int i = 0; i < n; ++i) hy_advance_fixed(&DECAY, &d, &y, dt, 1, 8);
    errs[k] = fabs(y.x[0] - exp(-2.0));
  }
  const double ratio = errs[0] / errs[1];
  CHECK(ratio > 20.0 && ratio < 50.0, "error ratio on halving the step %.3g (5th order: ≈ 32)", ratio);
}

/* The event: x = x_c at t* = ln(1/x_c)/λ, located to the root-finder's 1e-12 s. */
static void test_decay_event_time(int adaptive) {
  decay_ctx d = {0.7, 0.3, 0, 0, 0};
  hy_state y;
  init(&y, 1.0, 1e-13);
  const double t_star = log(1.0 / 0.3) / 0.7;
  if (adaptive)
    hy_advance_adaptive(&DECAY, &d, &y, 100.0, 0.5, 100000);
  else
    while (!d.stop && y.t < 100.0) hy_advance_fixed(&DECAY, &d, &y, 0.02, 1, 8);
  CHECK(d.events == 1, "%s: one event, got %d", adaptive ? "adaptive" : "fixed", d.events);
  CHECK(fabs(y.t - t_star) < 1e-11, "%s: event at t = %.15g vs closed form %.15g (diff %.3g)",
        adaptive ? "adaptive" : "fixed", y.t, t_star, y.t - t_star);
  CHECK(y.t >= t_star - 1e-12, "%s: the step ends just past the crossing, not before", adaptive ? "adaptive" : "fixed");
  CHECK(y.x[0] < 0.3 && y.x[0] > 0.3 - 1e-11, "%s: x just past the guard: %.17g", adaptive ? "adaptive" : "fixed",
        y.x[0]);
}

/* ---- harmonic oscillator ẍ = −ω²x: energy and phase --------------------------------- */

typedef struct {
  double w;
} osc_ctx;
static void osc_rhs(void *c, const double *x, double *dx) {
  const double w = ((osc_ctx *)c)->w;
  dx[0] = x[1];
  dx[1] = -w * w * x[0];
}
static void osc_guards(void *c, double t, const double *x, double *g) {
  (void)c;
  (void)t;
  (void)x;
  g[0] = 1.0;
}
static int osc_running(void *c) {
  (void)c;
  return 1;
}
static void osc_events(void *c, hy_state *y, const int *crossed) {
  (void)c;
  (void)y;
  (void)crossed;
}
static const hy_system OSC = {2, 1, 2, osc_rhs, osc_guards, NULL, NULL, osc_running, osc_events, 0};

/* Dense output is read in on_step, while the stages are the step's (FSAL reuses k[0] after). */
typedef struct {
  osc_ctx osc;
  double worst;
  int steps;
} dense_ctx;
static void dense_rhs(void *c, const double *x, double *dx) { osc_rhs(&((dense_ctx *)c)->osc, x, dx); }
static void dense_on_step(void *c, hy_state *y, const double *x0, double t0, double h);
static const hy_system DENSE = {2, 1, 2, dense_rhs, osc_guards, NULL, dense_on_step, osc_running, osc_events, 0};
static void dense_on_step(void *c, hy_state *y, const double *x0, double t0, double h) {
  dense_ctx *d = (dense_ctx *)c;
  hy_ensure_k7(&DENSE, c, y);
  for (int k = 1; k < 10; ++k) {
    double out[HY_MAX_STATES];
    const double th = k / 10.0;
    hy_dense(&DENSE, x0, y->x, &y->st, h, th, out);
    d->worst = fmax(d->worst, fabs(out[0] - cos(d->osc.w * (t0 + th * h))));
  }
  d->steps++;
}

static void test_oscillator(void) {
  osc_ctx c = {2.0};
  hy_state y;
  init(&y, 1.0, 1e-12);
  const double t_end = 50.0;
  hy_advance_adaptive(&OSC, &c, &y, t_end, 0.5, 1000000);
  const double energy = 0.5 * y.x[1] * y.x[1] + 0.5 * c.w * c.w * y.x[0] * y.x[0];
  CHECK(rel(energy, 2.0) < 1e-9, "oscillator energy %.15g vs 2 after %g s", energy, t_end);
  CHECK(fabs(y.x[0] - cos(c.w * t_end)) < 1e-8, "x(50) = %.12g vs cos(100) = %.12g", y.x[0], cos(c.w * t_end));
}

/* Dense output inside the steps agrees with the closed form to the method's accuracy. */
static void test_dense(void) {
  dense_ctx c = {{1.0}, 0.0, 0};
  hy_state y;
  init(&y, 1.0, 1e-6);
  double taken, sug;
  int crossed[HY_MAX_GUARDS];
  const int r = hy_attempt(&DENSE, &c, &y, 0.1, 0, &taken, &sug, crossed);
  CHECK(r == HY_STEP && taken == 0.1, "a step with no guard crossing is taken whole");
  CHECK(y.k1_valid == 2, "FSAL: f(x1) and the guards at x1 are kept for the next step");
  for (int k = 0; k < 99; ++k) hy_advance_fixed(&DENSE, &c, &y, 0.1, 1, 8);
  CHECK(c.steps == 100, "on_step runs once a step: %d", c.steps);
  CHECK(c.worst < 1e-7, "dense output (4th order, plus the 5th-order global error) off cos(t) by %.3g inside 0.1 s steps over 10 s", c.worst);
}

/* A rejected adaptive step leaves the state alone and suggests a shorter one. */
static void test_reject(void) {
  decay_ctx d = {50.0, -1.0, 0, 0, 0};
  hy_state y;
  init(&y, 1.0, 1e-12);
  double taken = -1, sug = 0;
  int crossed[HY_MAX_GUARDS];
  const int r = hy_attempt(&DECAY, &d, &y, 1.0, 1, &taken, &sug, crossed);
  CHECK(r == HY_REJECTED, "a 1 s step of a 50/s decay at 1e-12 is rejected");
  CHECK(y.t == 0.0 && y.x[0] == 1.0, "a rejected step leaves the state unchanged");
  CHECK(sug > 0.0 && sug <= 0.2 + 1e-15, "the suggestion shrinks the step at most fivefold: %g", sug);
}

/* The adaptive driver's limits: a step budget, and the ceiling on the step. */
static void test_driver_limits(void) {
  decay_ctx d = {0.7, -1.0, 0, 0, 0};
  hy_state y;
  init(&y, 1.0, 1e-12);
  CHECK(hy_advance_adaptive(&DECAY, &d, &y, 1000.0, 1.0, 50) == HY_BUDGET, "50 attempts cannot reach 1000 s");
  CHECK(y.t > 0.0 && y.t < 1000.0, "the budget stops the ride part way, t = %g", y.t);
  init(&y, 1.0, 1e-3);
  hy_advance_adaptive(&DECAY, &d, &y, 100.0, 0.25, 100000);
  CHECK(y.steps >= 400, "max_step 0.25 s: at least 400 steps over 100 s, got %ld", y.steps);
  CHECK(y.h_next <= 0.25, "the next step respects the ceiling: %g", y.h_next);
}

int main(void) {
  test_decay_adaptive();
  test_decay_fixed_order();
  test_decay_event_time(1);
  test_decay_event_time(0);
  test_oscillator();
  test_dense();
  test_reject();
  test_driver_limits();
  return check_summary("test_hybrid");
}
