/*
 * hybrid.h — Dormand–Prince 5(4) for hybrid systems: located events, dense output, and the
 * fixed-step and adaptive drivers. Header-only, shared by the thesis model (thesis.c) and
 * the road model (road.c).
 *
 * A hybrid system is  ẋ = f_m(x)  with discrete modes m locked in the caller's context
 * during a step, and guards g_j(t, x) that are ≥ 0 while their mode holds. Units are the
 * caller's (t in s throughout the plant).
 *
 * Why a header of static inline functions: each model's translation unit declares its
 * hy_system as a `static const` object, so after inlining the compiler sees nx and the
 * callbacks as constants, calls the right-hand side directly and inlines it into the stage
 * loops (build-wasm.sh: wasm speed depends on it). Pass the system's address, never a copy.
 *
 * ---- API ---------------------------------------------------------------------------------
 * hy_system (constant per model):
 *   nx           states (≤ HY_MAX_STATES); ng guards (≤ HY_MAX_GUARDS);
 *   ncontrolled  the first ncontrolled states are error-controlled; the rest (quadratures,
 *                ledger terms) ride along;
 *   rhs(ctx, x, dx)          f_m(x) with the modes in ctx;
 *   guards(ctx, t, x, g)     g[0..ng), each ≥ 0 while its mode holds;
 *   project(ctx, x1)         NULL, or applied to every step's end state before f(x1) is
 *                            evaluated (thesis: p3 = 0 exactly while at rest);
 *   on_step(ctx, y, x0, t0, h)  NULL, or called after every accepted or event-cut step, with
 *                            y->t, y->x the new state and y->st the step's stages (call
 *                            hy_ensure_k7 before hy_dense); modes are still the step's.
 *                            For recording and statistics; must not change y->x. The
 *                            stages are the step's only here: FSAL then overwrites k[0];
 *   running(ctx)             drivers only: nonzero while the run goes on;
 *   on_events(ctx, y, crossed)  drivers only: after an event-cut step; switch modes (and may
 *                            edit y->x, e.g. zero a momentum); the driver invalidates after.
 *   nread                    0 (all), or how many leading states rhs and guards read: the
 *                            trailing ones (quadratures) get no stage values, only x1;
 *                            rhs must not read them (their stage slots hold garbage).
 * hy_state (per run): t, x; st the last step's stages; k1_valid (0 stale, 1 st.k[0] = f(x),
 *   2 also g_start = g(t, x)); rtol and atol[j] (absolute tolerance of controlled state j, in
 *   its unit) for the adaptive error norm; h_next the adaptive driver's next step (≤ 0: pick
 *   1e-3); steps accepted so far; h_failed the step of a HY_NONFINITE.
 *
 * hy_attempt(s, ctx, y, h, adaptive, &h_taken, &h_suggest, crossed)  advances by at most h:
 *   HY_REJECTED   adaptive only: error norm > 1 (or a non-finite end); y unchanged;
 *                 h_suggest = the controller's next try.
 *   HY_STEP       no live guard crossed: y advanced by h (h_taken = h); FSAL: f(x1) and g(x1)
 *                 become the next step's k[0] and g_start. In adaptive mode h_suggest is set.
 *   HY_EVENT      the minimum of the live guards (those ≥ 0 at the step start) went negative:
 *                 Illinois root-finding on the step length ends the step just past its first
 *                 root (within 4·eps·|t|+1e-12 s); crossed[j] = 1 for every live guard < 0
 *                 there. y advanced by h_taken ≤ h and k1_valid = 0; the caller switches modes.
 *   HY_NONFINITE  fixed mode only: the end state is not finite; y unchanged, h_failed = h.
 * hy_invalidate(y)   modes or state changed outside a step: k[0] and g_start are stale.
 * hy_dense(s, x0, x1, st, h, th, out)  4th-order continuous extension at x0 + th·h, 0 ≤ th ≤ 1
 *   (needs st->k[6]; hy_ensure_k7 provides it).
 * hy_advance_fixed(s, ctx, y, dt, nsub, max_events)  one fixed step of dt from y->t, as nsub
 *   equal sub-steps, each split at up to max_events events; stops when running() is 0.
 *   Returns HY_OK or HY_NONFINITE.
 * hy_advance_adaptive(s, ctx, y, t_end, max_step, budget)  error-controlled to t_end (lands
 *   exactly on it) or until running() is 0. After an event-cut step the next step grows from
 *   the length taken; a step clipped to land on t_end does not shrink h_next; h_next ≤
 *   max_step. Returns HY_OK, HY_BUDGET (more than budget attempts) or HY_UNDERFLOW (the
 *   step fell below 1e-12·max(1, |t|)).
 */
#ifndef EBIKE_HYBRID_H
#define EBIKE_HYBRID_H

#include "detmath.h"

#include <float.h>
#include <math.h>

#define HY_MAX_STATES 48
#define HY_MAX_GUARDS 32
#define HY_INLINE static inline __attribute__((always_inline))

enum { HY_NONFINITE = -1, HY_REJECTED = 0, HY_STEP = 1, HY_EVENT = 2 };
enum { HY_OK = 0, HY_BUDGET = 1, HY_UNDERFLOW = 2 };

typedef struct {
  double k[7][HY_MAX_STATES]; /* k[0] = f(x0) … k[6] = f(x1); k[6] valid only when has_k7 */
  int has_k7;
} hy_stages;

typedef struct {
  double t, x[HY_MAX_STATES];
  hy_stages st;
  int k1_valid;
  double g_start[HY_MAX_GUARDS];
  double rtol, atol[HY_MAX_STATES];
  double h_next;
  long steps;
  double h_failed;
} hy_state;

typedef struct hy_system {
  int nx, ng, ncontrolled;
  void (*rhs)(void *ctx, const double *x, double *dx);
  void (*guards)(void *ctx, double t, const double *x, double *g);
  void (*project)(void *ctx, double *x1);
  void (*on_step)(void *ctx, hy_state *y, const double *x0, double t0, double h);
  int (*running)(void *ctx);
  void (*on_events)(void *ctx, hy_state *y, const int *crossed);
  /* 0, or the number of leading states the right-hand side reads (nread ≥ ncontrolled):
   * the rest are quadratures whose stage values nobody reads, so the stages skip them. */
  int nread;
} hy_system;

/* A loop, not memcpy: wasm has no inline memcpy for these small fixed sizes, and
 * musl's out-of-line one is slow for them. clang would turn the loop back into a
 * memcpy call; build-wasm.sh passes -fno-builtin-memcpy to keep it a loop. */
HY_INLINE void hy_copy(double *dst, const double *src, int n) {
  for (int j = 0; j < n; ++j) dst[j] = src[j];
}

static inline void hy_invalidate(hy_state *y) { y->k1_valid = 0; }

static inline int hy_all_finite(const double *x, int n) {
  for (int j = 0; j < n; ++j)
    if (!isfinite(x[j])) return 0;
  return 1;
}

/* ---- Dormand–Prince 5(4) ----------------------------------------------------- */

#define HY_A21 (1.0 / 5.0)
#define HY_A31 (3.0 / 40.0)
#define HY_A32 (9.0 / 40.0)
#define HY_A41 (44.0 / 45.0)
#define HY_A42 (-56.0 / 15.0)
#define HY_A43 (32.0 / 9.0)
#define HY_A51 (19372.0 / 6561.0)
#define HY_A52 (-25360.0 / 2187.0)
#define HY_A53 (64448.0 / 6561.0)
#define HY_A54 (-212.0 / 729.0)
#define HY_A61 (9017.0 / 3168.0)
#define HY_A62 (-355.0 / 33.0)
#define HY_A63 (46732.0 / 5247.0)
#define HY_A64 (49.0 / 176.0)
#define HY_A65 (-5103.0 / 18656.0)
#define HY_B1 (35.0 / 384.0)
#define HY_B3 (500.0 / 1113.0)
#define HY_B4 (125.0 / 192.0)
#define HY_B5 (-2187.0 / 6784.0)
#define HY_B6 (11.0 / 84.0)
#define HY_E1 (71.0 / 57600.0)
#define HY_E3 (-71.0 / 16695.0)
#define HY_E4 (71.0 / 1920.0)
#define HY_E5 (-17253.0 / 339200.0)
#define HY_E6 (22.0 / 525.0)
#define HY_E7 (-1.0 / 40.0)

/* One step of length h from y->x with st->k[0] = f(y->x). Writes x1; with want_k7 or
 * err, also st->k[6] = f(x1) (the next step's first stage); with err, the RMS of the
 * controlled states' errors scaled by atol[j] + rtol·max(|x0|, |x1|). */
HY_INLINE void hy_dp_step(const hy_system *s, void *ctx, const hy_state *y, hy_stages *st, double h, double *x1,
                          int want_k7, double *err) {
  double t[HY_MAX_STATES];
  double(*k)[HY_MAX_STATES] = st->k;
  const double *x0 = y->x;
  const int n = s->nread > 0 ? s->nread : s->nx, nx = s->nx;
  int j;
  for (j = n; j < nx; ++j) t[j] = 0.0;
  for (j = 0; j < n; ++j) t[j] = x0[j] + h * HY_A21 * k[0][j];
  s->rhs(ctx, t, k[1]);
  for (j = 0; j < n; ++j) t[j] = x0[j] + h * (HY_A31 * k[0][j] + HY_A32 * k[1][j]);
  s->rhs(ctx, t, k[2]);
  for (j = 0; j < n; ++j) t[j] = x0[j] + h * (HY_A41 * k[0][j] + HY_A42 * k[1][j] + HY_A43 * k[2][j]);
  s->rhs(ctx, t, k[3]);
  for (j = 0; j < n; ++j)
    t[j] = x0[j] + h * (HY_A51 * k[0][j] + HY_A52 * k[1][j] + HY_A53 * k[2][j] + HY_A54 * k[3][j]);
  s->rhs(ctx, t, k[4]);
  for (j = 0; j < n; ++j)
    t[j] = x0[j] + h * (HY_A61 * k[0][j] + HY_A62 * k[1][j] + HY_A63 * k[2][j] + HY_A64 * k[3][j] +
                        HY_A65 * k[4][j]);
  s->rhs(ctx, t, k[5]);
  for (j = 0; j < nx; ++j)
    x1[j] = x0[j] + h * (HY_B1 * k[0][j] + HY_B3 * k[2][j] + HY_B4 * k[3][j] + HY_B5 * k[4][j] + HY_B6 * k[5][j]);
  if (s->project) s->project(ctx, x1);
  st->has_k7 = 0;
  if (!want_k7 && !err) return;
  s->rhs(ctx, x1, k[6]);
  st->has_k7 = 1;
  if (!err) return;
  double sum = 0.0;
  const int nc = s->ncontrolled;
  for (j = 0; j < nc; ++j) {
    const double e = h * (HY_E1 * k[0][j] + HY_E3 * k[2][j] + HY_E4 * k[3][j] + HY_E5 * k[4][j] +
                          HY_E6 * k[5][j] + HY_E7 * k[6][j]);
    const double sc = y->atol[j] + y->rtol * fmax(fabs(x0[j]), fabs(x1[j]));
    const double q = e / sc;
    sum += q * q;
  }
  *err = sqrt(sum / nc);
}

/* Dormand–Prince's 4th-order continuous extension (Hairer & Wanner's dopri5). */
static inline void hy_dense_n(const double *x0, const double *x1, const hy_stages *st, double h, double th,
                              double *out, int n) {
  static const double D1 = -12715105075.0 / 11282082432.0, D3 = 87487479700.0 / 32700410799.0,
                      D4 = -10690763975.0 / 1880347072.0, D5 = 701980252875.0 / 199316789632.0,
                      D6 = -1453857185.0 / 822651844.0, D7 = 69997945.0 / 29380423.0;
  const double(*k)[HY_MAX_STATES] = st->k;
  const double th1 = 1.0 - th;
  for (int j = 0; j < n; ++j) {
    const double ydiff = x1[j] - x0[j];
    const double bspl = h * k[0][j] - ydiff;
    const double c4 = ydiff - h * k[6][j] - bspl;
    const double c5 = h * (D1 * k[0][j] + D3 * k[2][j] + D4 * k[3][j] + D5 * k[4][j] + D6 * k[5][j] + D7 * k[6][j]);
    out[j] = x0[j] + th * (ydiff + th1 * (bspl + th * (c4 + th1 * c5)));
  }
}

/* The extension of every state (hy_dense_n: of the first n only, e.g. the states guards read). */
static inline void hy_dense(const hy_system *s, const double *x0, const double *x1, const hy_stages *st, double h,
                            double th, double *out) {
  hy_dense_n(x0, x1, st, h, th, out, s->nx);
}

/* f at the step's end state, for hy_dense after a step that did not need it. */
static inline void hy_ensure_k7(const hy_system *s, void *ctx, hy_state *y) {
  if (!y->st.has_k7) {
    s->rhs(ctx, y->x, y->st.k[6]);
    y->st.has_k7 = 1;
  }
}

/* ---- one step with event location ---------------------------------------------- */

/* One Illinois bracket update after probing p (its guard minimum gm): the side that keeps
 * its end twice in a row has its value halved, so the secant cannot stall on one end.
 * Shared by hy_attempt and the road model's search on the dense output. */
HY_INLINE void hy_illinois_update(double p, double gm, double *lo, double *hi, double *glo, double *ghi,
                                  int *side) {
  if (gm < 0.0) {
    *hi = p;
    *ghi = gm;
    if (*side == -1) *glo *= 0.5;
    *side = -1;
  } else {
    *lo = p;
    *glo = gm;
    if (*side == 1) *ghi *= 0.5;
    *side = 1;
  }
}

HY_INLINE int hy_attempt(const hy_system *s, void *ctx, hy_state *y, double h, int adaptive, double *h_taken,
                         double *h_suggest, int *crossed) {
  double x1[HY_MAX_STATES], g0[HY_MAX_GUARDS], g1[HY_MAX_GUARDS], err = 0.0;
  hy_stages *st = &y->st;
  const int nx = s->nx, ng = s->ng;
  if (!y->k1_valid) {
    s->rhs(ctx, y->x, st->k[0]);
    y->k1_valid = 1;
  }
  hy_dp_step(s, ctx, y, st, h, x1, 1, adaptive ? &err : 0);
  if (adaptive) {
    double fac;
    if (!isfinite(err)) err = 1e10;
    fac = (err <= 1e-30) ? 5.0 : 0.9 * det_pow_m1_5(err);
    if (fac > 5.0) fac = 5.0;
    if (fac < 0.2) fac = 0.2;
    *h_suggest = h * fac;
    if (err > 1.0 || !hy_all_finite(x1, nx)) return HY_REJECTED;
  }
  if (!hy_all_finite(x1, nx)) {
    y->h_failed = h;
    *h_taken = 0.0;
    return HY_NONFINITE;
  }
  if (y->k1_valid == 2)
    hy_copy(g0, y->g_start, ng);
  else
    s->guards(ctx, y->t, y->x, g0);
  s->guards(ctx, y->t + h, x1, g1);
  /* The guards that hold at the start are the live ones; the step crosses an event
   * when their minimum goes negative. */
  int live[HY_MAX_GUARDS], any = 0;
  double g0min = 1e300, g1min = 1e300;
  for (int j = 0; j < ng; ++j) {
    live[j] = g0[j] >= 0.0;
    if (!live[j]) continue;
    if (g0[j] < g0min) g0min = g0[j];
    if (g1[j] < g1min) g1min = g1[j];
    if (g1[j] < 0.0) any = 1;
  }
  double x0[HY_MAX_STATES];
  const double t0 = y->t;
  hy_copy(x0, y->x, nx);
  if (!any) {
    hy_copy(y->x, x1, nx);
    y->t += h;
    *h_taken = h;
    y->steps++;
    if (s->on_step) s->on_step(ctx, y, x0, t0, h);
    /* First same as last: f(x1) and the guards at x1 start the next step. */
    if (st->has_k7) {
      hy_copy(st->k[0], st->k[6], nx);
      hy_copy(y->g_start, g1, ng);
      y->k1_valid = 2;
    } else {
      y->k1_valid = 0;
    }
    return HY_STEP;
  }
  /* Illinois on the step length for F(h) = min of the live guards, which is continuous,
   * ≥ 0 at 0 and < 0 at h: its first root is the earliest event, whichever guard it is. */
  double xs[HY_MAX_STATES], gs[HY_MAX_GUARDS];
  double lo = 0.0, hi = h, glo = g0min, ghi = g1min;
  int side = 0;
  const double tol = 4.0 * DBL_EPSILON * fabs(y->t + h) + 1e-12;
  for (int it = 0; it < 200 && hi - lo > tol; ++it) {
    double hm = hi - ghi * (hi - lo) / (ghi - glo);
    if (!(hm > lo && hm < hi)) hm = 0.5 * (lo + hi);
    /* Keep a tolerance's distance from the ends: once the estimate has converged,
     * the next probe lands across the root and closes the bracket. */
    if (hm - lo < 0.5 * tol) hm = lo + 0.5 * tol;
    if (hi - hm < 0.5 * tol) hm = hi - 0.5 * tol;
    hy_dp_step(s, ctx, y, st, hm, xs, 0, 0);
    s->guards(ctx, y->t + hm, xs, gs);
    double gm = 1e300;
    for (int j = 0; j < ng; ++j)
      if (live[j] && gs[j] < gm) gm = gs[j];
    hy_illinois_update(hm, gm, &lo, &hi, &glo, &ghi, &side);
  }
  hy_dp_step(s, ctx, y, st, hi, xs, 0, 0);
  s->guards(ctx, y->t + hi, xs, gs);
  for (int j = 0; j < ng; ++j) crossed[j] = live[j] && gs[j] < 0.0;
  hy_copy(y->x, xs, nx);
  y->t += hi;
  *h_taken = hi;
  y->steps++;
  if (s->on_step) s->on_step(ctx, y, x0, t0, hi);
  y->k1_valid = 0;
  return HY_EVENT;
}

/* ---- drivers ------------------------------------------------------------------------ */

HY_INLINE int hy_advance_fixed(const hy_system *s, void *ctx, hy_state *y, double dt, int nsub, int max_events) {
  int crossed[HY_MAX_GUARDS];
  const double t_start = y->t;
  for (int k = 1; k <= nsub && s->running(ctx); ++k) {
    const double t_end = k == nsub ? t_start + dt : t_start + dt * ((double)k / nsub);
    for (int n = 0; n < max_events && s->running(ctx); ++n) {
      double h = t_end - y->t, taken = 0.0, sug = 0.0;
      if (h <= 4.0 * DBL_EPSILON * fabs(t_end)) break;
      const int r = hy_attempt(s, ctx, y, h, 0, &taken, &sug, crossed);
      if (r == HY_NONFINITE) return HY_NONFINITE;
      if (r == HY_EVENT) {
        s->on_events(ctx, y, crossed);
        hy_invalidate(y);
      }
      if (taken == h) break;
    }
  }
  return HY_OK;
}

HY_INLINE int hy_advance_adaptive(const hy_system *s, void *ctx, hy_state *y, double t_end, double max_step,
                                  long budget) {
  int crossed[HY_MAX_GUARDS];
  if (y->h_next <= 0.0) y->h_next = 1e-3;
  while (s->running(ctx) && y->t < t_end) {
    if (--budget < 0) return HY_BUDGET;
    const double rest = t_end - y->t;
    const int clipped = y->h_next >= rest;
    double h = clipped ? rest : y->h_next;
    double taken = 0.0, sug = h;
    const int r = hy_attempt(s, ctx, y, h, 1, &taken, &sug, crossed);
    if (r == HY_REJECTED) {
      y->h_next = sug;
      if (y->h_next < 1e-12 * fmax(1.0, fabs(y->t))) return HY_UNDERFLOW;
      continue;
    }
    if (r == HY_NONFINITE) return HY_NONFINITE;
    if (r == HY_EVENT) {
      s->on_events(ctx, y, crossed);
      hy_invalidate(y);
    }
    /* A step clipped to land on t_end says nothing about the next step's size; one
     * cut short by an event grows from the length it really had. */
    if (taken < h) sug = fmin(sug, 5.0 * taken);
    if (!clipped || sug > y->h_next) y->h_next = sug;
    /* A nearly polynomial solution estimates almost no error, so without a ceiling
     * the step would grow without bound and events would be hunted across eons. */
    if (y->h_next > max_step) y->h_next = max_step;
    if (clipped && taken == h) y->t = t_end;
  }
  return HY_OK;
}

#endif
