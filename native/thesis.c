/*
 * thesis.c — Kalolia (2012) e-bike bond graph (figs. 4.15/4.16) as a hybrid ODE: model_variant 0
 * (thesis) and 1 (corrected). plant.c owns the settings and dispatches here (thesis.h).
 *
 * Continuous states x[] (SI units):
 *   P3   rear-wheel momentum (N·m·s)    ṗ3 = T_net / bt
 *   Q16  battery charge (C)             q̇16 = −i
 *   X    distance (m)                   ẋ = r·ω
 *   H    elevation gained (m)           ḣ = r·ω·sinθ
 *   ledger quadratures (J): battery out/in (∫V·i, split by sign), pedal work
 *   ∫e1·f1, Re loss ∫Re·i², friction ∫Tfr|ω| and ∫Tff|ω|, rolling ∫r·M·crr·cosθ·|ω|,
 *   potential ∫M·sinθ·v.
 *
 * with ω = p3/Jr, V = q16/Cb, i = (V − α·ω)/Re (clamped by mode; 0 in the open-circuit mode),
 *   T_net = e1/g + α·i − r·M·sinθ − s·(Tfr + Tff + r·M·crr·cosθ),  s = sign of motion,
 *   bt = 1 + Mi·r²/Jr + Jf/Jr (Mi = M in N for "thesis", M/g0 in kg for "corrected").
 *
 * Discrete modes are locked during a step and switched only at located events
 * (hybrid-system integration): the grade segment, the current clamp, the sign of
 * the battery current, the direction of motion (forward/stuck/backward) and the
 * sign of the acceleration (for exact speed extrema). Every guard function below
 * is ≥ 0 while its mode holds; a step that drives one negative is cut back, by
 * Illinois root-finding on the step length, to end just past the crossing.
 *
 * One Runge–Kutta tableau (Dormand–Prince 5(4), hybrid.h) serves both the fixed-step mode
 * (error estimate ignored) and the adaptive mode (error-controlled); the grade table is
 * grade.h's. Both are shared with the road model.
 */
#include "thesis.h"
#include "detmath.h"
#include "grade.h"
#include "hybrid.h"
#include "plant.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { XP3, XQ, XX, XH, LBOUT, LBIN, LPED, LRE, LFR, LFF, LROLL, LPE, NX };
enum { NX_CONTROLLED = XH + 1 };
enum { G_VLOW, G_VHIGH, G_XMAX, G_TMAX, G_SEG, G_CLAMP, G_ISIGN, G_MOTION, G_ACCEL, NG };

#define MAX_EVENTS_PER_STEP 64
#define MAX_STEPS_PER_CALL 2000000L
#define MAX_SUBSTEPS 10000
#define TWO_PI 6.283185307179586

typedef struct {
  int seg;    /* grade segment: −1 before the table, k in [0, n−2] between x_k and x_k+1, n−1 after */
  int clamp;  /* 1 while the mode's current limit holds i at 0 */
  int isign;  /* +1 while i ≥ 0, −1 while i ≤ 0 (which ledger side battery power goes to) */
  int motion; /* +1 forward, 0 at rest (static friction holds), −1 backward */
  int asign;  /* sign of the acceleration, for exact speed extrema */
} modes;

typedef struct {
  double weight_n, inertia_mass, j_total, bt;
  double tau_mech_s; /* J·Re/α²: how fast the motor's back-EMF damps the wheel */
  /* Products and reciprocals the right-hand side would otherwise redo each call. */
  double inv_jr, inv_cb, inv_re, inv_bt, t_pedal, r_weight, r_weight_crr, t_fric_fixed;
  double re, tfr, tff, weight_crr;
} derived;

struct thesis {
  const double *set; /* plant.c's settings array */
  derived dv;
  hy_state y;        /* t, x and the integrator's stages */
  double x0[NX];     /* the state at reset */
  modes m;
  grade_line segc; /* the line of the grade segment m.seg */
  int status;
  int launched;
  double min_speed, min_speed_all, max_speed, max_rpm;
  double ke0; /* kinetic energy the ledger counts from */
  double *series; /* recorded rows of PLANT_NSERIES columns */
  int srows, scap, sclosed;
  double sinterval, snext, snext_k;
  long rhs_evals, events;
  dist_table grade;
  double out[PLANT_NOUTPUTS];
  char *err; /* plant.c's message buffer */
  size_t errlen;
};

/* ---- derived quantities ---------------------------------------------------- */

static void derive(thesis *p) {
  const double *s = p->set;
  derived *d = &p->dv;
  d->weight_n = s[PLANT_S_BIKE_MASS] * s[PLANT_S_GRAVITY] + s[PLANT_S_RIDER_WEIGHT];
  /* Appendix B.2 puts the weight in N where 4.15 needs a mass: that is the "thesis" variant. */
  d->inertia_mass = (s[PLANT_S_MODEL] == PLANT_MODEL_THESIS) ? d->weight_n : d->weight_n / s[PLANT_S_GRAVITY];
  const double r = s[PLANT_S_RADIUS], jr = s[PLANT_S_JR];
  d->bt = 1.0 + d->inertia_mass * r * r / jr + s[PLANT_S_JF] / jr;
  d->j_total = jr * d->bt;
  d->tau_mech_s = d->j_total * s[PLANT_S_RE] / (s[PLANT_S_ALPHA] * s[PLANT_S_ALPHA]);
  d->inv_jr = 1.0 / jr;
  d->inv_cb = 1.0 / s[PLANT_S_CB];
  d->inv_re = 1.0 / s[PLANT_S_RE];
  d->inv_bt = 1.0 / d->bt;
  d->t_pedal = s[PLANT_S_PEDAL_TORQUE] / s[PLANT_S_GEAR];
  d->r_weight = r * d->weight_n;
  d->r_weight_crr = r * d->weight_n * s[PLANT_S_CRR];
  d->t_fric_fixed = s[PLANT_S_TFR] + s[PLANT_S_TFF];
  d->re = s[PLANT_S_RE];
  d->tfr = s[PLANT_S_TFR];
  d->tff = s[PLANT_S_TFF];
  d->weight_crr = d->weight_n * s[PLANT_S_CRR];
  /* Nominal sizes make the absolute tolerance meaningful for each state's unit. */
  const double nominal[NX_CONTROLLED] = {s[PLANT_S_JR] * 30.0, s[PLANT_S_CB] * 50.0, 1e4, 100.0};
  for (int j = 0; j < NX_CONTROLLED; ++j) p->y.atol[j] = s[PLANT_S_ATOL_SCALE] * nominal[j];
  p->y.rtol = s[PLANT_S_RTOL];
}

/* ---- grade table ----------------------------------------------------------- */

static void lock_segment(thesis *p, int dir) {
  p->m.seg = dist_table_segment(&p->grade, p->y.x[XX], dir);
  grade_line_of(&p->grade, p->m.seg, &p->segc);
}

int thesis_set_grade_table(thesis *p, const double *x_m, const double *angle_rad, int n) {
  if (dist_table_set(&p->grade, x_m, angle_rad, n, &GRADE_SPEC, p->err, p->errlen) != 0) return -1;
  lock_segment(p, p->m.motion >= 0 ? 1 : -1);
  p->y.k1_valid = 0;
  return 0;
}

/* ---- the model ------------------------------------------------------------- */

typedef struct {
  double omega, v, V, i_raw, i, theta, sin_t, cos_t;
  double t_pedal, t_motor, t_grade, t_fric, t_other, t_net;
  double p3dot;
} forces;

static inline __attribute__((always_inline)) void eval_forces(const thesis *p, const modes *m, const double *x,
                                                             forces *f) {
  const double *s = p->set;
  const derived *d = &p->dv;
  const grade_line *c = &p->segc;
  f->omega = (m->motion == 0) ? 0.0 : x[XP3] * d->inv_jr;
  f->v = s[PLANT_S_RADIUS] * f->omega;
  f->V = x[XQ] * d->inv_cb;
  f->i_raw = (f->V - s[PLANT_S_ALPHA] * f->omega) * d->inv_re;
  f->i = m->clamp ? 0.0 : f->i_raw;
  if (c->flat) {
    f->theta = c->a0;
    f->sin_t = c->sin_a;
    f->cos_t = c->cos_a;
  } else {
    f->theta = c->a0 + c->slope * (x[XX] - c->x0);
    f->sin_t = det_sin(f->theta);
    f->cos_t = det_cos(f->theta);
  }
  f->t_pedal = d->t_pedal;
  f->t_motor = s[PLANT_S_ALPHA] * f->i;
  f->t_grade = -d->r_weight * f->sin_t;
  f->t_fric = d->t_fric_fixed + d->r_weight_crr * f->cos_t;
  f->t_other = f->t_pedal + f->t_motor + f->t_grade;
  f->t_net = (m->motion == 0) ? 0.0 : f->t_other - (double)m->motion * f->t_fric;
  f->p3dot = f->t_net * d->inv_bt;
}

/* Always inlined (into dp_step above all): it reads only x[XP3], x[XQ] and x[XX], so
 * inlined, the compiler can skip the other stage states that no stage reads. */
static inline __attribute__((always_inline)) void rhs(thesis *p, const modes *m, const double *x,
                                                      double *restrict dx) {
  forces f;
  eval_forces(p, m, x, &f);
  const derived *d = &p->dv;
  const double speed_abs = fabs(f.v), omega_abs = fabs(f.omega);
  const double p_batt = f.V * f.i;
  const int out = m->isign > 0;
  dx[XP3] = f.p3dot;
  dx[XQ] = -f.i;
  dx[XX] = f.v;
  dx[XH] = f.v * f.sin_t;
  dx[LBOUT] = out ? p_batt : 0.0;
  dx[LBIN] = out ? 0.0 : -p_batt;
  dx[LPED] = f.t_pedal * f.omega;
  dx[LRE] = d->re * f.i * f.i;
  dx[LFR] = d->tfr * omega_abs;
  dx[LFF] = d->tff * omega_abs;
  dx[LROLL] = d->weight_crr * f.cos_t * speed_abs;
  dx[LPE] = d->weight_n * f.sin_t * f.v;
  p->rhs_evals++;
}

/* Regeneration never clamps and the open circuit always does (i = 0 whatever the
 * back-EMF), so neither has a clamp event. */
static double mode_guard_clamp(const thesis *p, const modes *m, const forces *f) {
  const int mode = (int)p->set[PLANT_S_MODE];
  if (mode == PLANT_MODE_BATTERY) return m->clamp ? -f->i_raw : f->i_raw;
  if (mode == PLANT_MODE_MANUAL) return m->clamp ? f->i_raw : -f->i_raw;
  return 1.0;
}

static void eval_guards(const thesis *p, const modes *m, double t, const double *x, double *g) {
  forces f;
  eval_forces(p, m, x, &f);
  const double *s = p->set;
  g[G_VLOW] = s[PLANT_S_STOP_LOW_ON] != 0.0 ? f.V - s[PLANT_S_STOP_LOW] : 1.0;
  g[G_VHIGH] = s[PLANT_S_STOP_HIGH_ON] != 0.0 ? s[PLANT_S_STOP_HIGH] - f.V : 1.0;
  g[G_XMAX] = s[PLANT_S_MAX_DISTANCE] - x[XX];
  g[G_TMAX] = s[PLANT_S_MAX_TIME] - t;
  g[G_SEG] = 1.0;
  if (p->grade.n > 0 && m->motion > 0 && m->seg < p->grade.n - 1) g[G_SEG] = p->grade.x[m->seg + 1] - x[XX];
  if (p->grade.n > 0 && m->motion < 0 && m->seg >= 0) g[G_SEG] = x[XX] - p->grade.x[m->seg];
  g[G_CLAMP] = mode_guard_clamp(p, m, &f);
  g[G_ISIGN] = m->clamp ? 1.0 : (double)m->isign * f.i;
  if (m->motion == 0)
    g[G_MOTION] = f.t_fric - fabs(f.t_other); /* static friction holds while ≥ 0 */
  else
    g[G_MOTION] = (double)m->motion * x[XP3];
  g[G_ACCEL] = (m->motion == 0) ? 1.0 : (double)m->asign * f.p3dot;
}

/* Choose every discrete mode from the continuous state, so that all guards are ≥ 0. */
static void classify(thesis *p, int dir_hint) {
  modes *m = &p->m;
  forces f;
  const int mode = (int)p->set[PLANT_S_MODE];
  const int dir = p->y.x[XP3] > 0.0 ? 1 : p->y.x[XP3] < 0.0 ? -1 : dir_hint;
  lock_segment(p, dir);
  if (p->y.x[XP3] > 0.0)
    m->motion = 1;
  else if (p->y.x[XP3] < 0.0)
    m->motion = -1;
  else {
    /* At rest the motor current is (V/Re) limited by the mode's clamp. */
    m->motion = 0;
    m->clamp = 0;
    eval_forces(p, m, p->y.x, &f);
    m->clamp = (mode == PLANT_MODE_BATTERY && f.i_raw < 0.0) || (mode == PLANT_MODE_MANUAL && f.i_raw > 0.0) ||
               mode == PLANT_MODE_OPEN;
    eval_forces(p, m, p->y.x, &f);
    if (fabs(f.t_other) > f.t_fric) m->motion = f.t_other > 0.0 ? 1 : -1;
  }
  if (m->motion != 0 && m->motion != dir) {
    lock_segment(p, m->motion);
  }
  m->clamp = 0;
  m->isign = 1;
  eval_forces(p, m, p->y.x, &f);
  if (mode == PLANT_MODE_BATTERY) m->clamp = f.i_raw < 0.0;
  if (mode == PLANT_MODE_MANUAL) m->clamp = f.i_raw > 0.0;
  if (mode == PLANT_MODE_OPEN) m->clamp = 1;
  eval_forces(p, m, p->y.x, &f);
  m->isign = (mode == PLANT_MODE_MANUAL || (mode == PLANT_MODE_REGEN && f.i < 0.0)) ? -1 : 1;
  m->asign = f.p3dot < 0.0 ? -1 : 1;
  p->y.k1_valid = 0;
}

/* ---- the hybrid system (hybrid.h) ------------------------------------------- */

/* Always inlined, like rhs: hy_dp_step reaches them through SYS's constant pointers. */
HY_INLINE void sys_rhs(void *ctx, const double *x, double *dx) {
  thesis *p = (thesis *)ctx;
  rhs(p, &p->m, x, dx);
}
static void sys_guards(void *ctx, double t, const double *x, double *g) {
  thesis *p = (thesis *)ctx;
  eval_guards(p, &p->m, t, x, g);
}
/* At rest the momentum is exactly zero. */
HY_INLINE void sys_project(void *ctx, double *x1) {
  const thesis *p = (const thesis *)ctx;
  if (p->m.motion == 0) x1[XP3] = 0.0;
}
static void sys_on_step(void *ctx, hy_state *y, const double *x0, double t0, double h);
static int sys_running(void *ctx) { return ((const thesis *)ctx)->status == PLANT_RUNNING; }
static void sys_on_events(void *ctx, hy_state *y, const int *crossed);

/* The error is controlled on the physical states; the ledger quadratures are smooth
 * functions of them and ride along (the energy-balance check confirms). */
static const hy_system SYS = {NX, NG, NX_CONTROLLED, sys_rhs, sys_guards, sys_project, sys_on_step, sys_running,
                              sys_on_events, 0};

static double current_omega(const thesis *p) {
  return (p->m.motion == 0) ? 0.0 : p->y.x[XP3] / p->set[PLANT_S_JR];
}

/* ---- the recorded time series -------------------------------------------------- */

static int series_append(thesis *p, double t, const double *x) {
  if (p->srows == p->scap) {
    const int cap = p->scap ? p->scap * 2 : 1024;
    double *buf = (double *)realloc(p->series, sizeof(double) * (size_t)cap * PLANT_NSERIES);
    if (!buf) return -1;
    p->series = buf;
    p->scap = cap;
  }
  forces f;
  eval_forces(p, &p->m, x, &f);
  double *row = p->series + (size_t)p->srows * PLANT_NSERIES;
  row[PLANT_C_TIME] = t;
  row[PLANT_C_DISTANCE] = x[XX];
  row[PLANT_C_SPEED] = f.v;
  row[PLANT_C_PEDAL_RPM] = f.omega / p->set[PLANT_S_GEAR] * 60.0 / TWO_PI;
  row[PLANT_C_VOLTAGE] = f.V;
  row[PLANT_C_CURRENT] = f.i;
  row[PLANT_C_GRADE] = f.theta;
  row[PLANT_C_ELEVATION] = x[XH];
  row[PLANT_C_MODE] = p->set[PLANT_S_MODE];
  row[PLANT_C_GEAR] = p->set[PLANT_S_GEAR];
  for (int c = PLANT_C_SOC; c < PLANT_NSERIES; ++c) row[c] = 0.0; /* road-model columns */
  p->srows++;
  return 0;
}

/* Rows at every multiple of the interval inside the step just taken, from the
 * dense output, so recording never changes the integration itself. */
static void series_record_step(thesis *p, const double *x0, double t0, double h) {
  if (!(p->sinterval > 0.0)) return;
  const double t1 = t0 + h;
  while (p->snext <= t1) {
    double y[NX];
    const double th = (p->snext - t0) / h;
    if (th <= 0.0) {
      memcpy(y, x0, sizeof y);
    } else {
      hy_ensure_k7(&SYS, p, &p->y);
      hy_dense(&SYS, x0, p->y.x, &p->y.st, h, th, y);
    }
    if (series_append(p, p->snext, y) != 0) {
      p->sinterval = 0.0;
      snprintf(p->err, p->errlen, "series: out of memory after %d rows; recording stopped", p->srows);
      return;
    }
    p->snext_k += 1.0;
    p->snext = p->snext_k * p->sinterval;
  }
}

int thesis_record(thesis *p, double interval_s) {
  if (!(interval_s >= 0.0) || !isfinite(interval_s)) {
    snprintf(p->err, p->errlen, "record interval: %g s is not a finite number ≥ 0", interval_s);
    return -1;
  }
  p->srows = 0;
  p->sinterval = interval_s;
  p->snext_k = 0.0;
  p->snext = 0.0;
  if (interval_s > 0.0) {
    /* Rows fall on whole multiples of the interval from t = 0. */
    p->snext_k = ceil(p->y.t / interval_s);
    p->snext = p->snext_k * interval_s;
    if (p->snext == p->y.t) {
      series_append(p, p->y.t, p->y.x);
      p->snext_k += 1.0;
      p->snext = p->snext_k * interval_s;
    }
  }
  return 0;
}

/* The final state of a run ends the series, whatever the interval. */
static void series_close(thesis *p) {
  if (p->sinterval > 0.0 && p->status != PLANT_RUNNING && !p->sclosed) {
    const double *last = p->srows ? p->series + (size_t)(p->srows - 1) * PLANT_NSERIES : NULL;
    if (!last || last[PLANT_C_TIME] != p->y.t) series_append(p, p->y.t, p->y.x);
    p->sclosed = 1;
  }
}

const double *thesis_series(const thesis *p) { return p->series; }
int thesis_series_rows(const thesis *p) { return p->srows; }

/* ---- outputs and statistics ----------------------------------------------------- */

static void refresh_outputs(thesis *p) {
  forces f;
  eval_forces(p, &p->m, p->y.x, &f);
  const double *s = p->set;
  const double r = s[PLANT_S_RADIUS], g = s[PLANT_S_GEAR], M = p->dv.weight_n;
  double *o = p->out;
  o[PLANT_O_TIME] = p->y.t;
  o[PLANT_O_DISTANCE] = p->y.x[XX];
  o[PLANT_O_SPEED] = f.v;
  o[PLANT_O_WHEEL_OMEGA] = f.omega;
  o[PLANT_O_PEDAL_RPM] = f.omega / g * 60.0 / TWO_PI;
  o[PLANT_O_VOLTAGE] = f.V;
  o[PLANT_O_CURRENT] = f.i;
  o[PLANT_O_GRADE] = f.theta;
  o[PLANT_O_ELEVATION] = p->y.x[XH];
  o[PLANT_O_MODE] = s[PLANT_S_MODE];
  o[PLANT_O_GEAR] = g;
  o[PLANT_O_ACCEL] = f.p3dot * r / s[PLANT_S_JR];
  o[PLANT_O_STATUS] = p->status;
  o[PLANT_O_MOTION] = p->m.motion;
  o[PLANT_O_CLAMPED] = p->m.clamp;

  /* Bonds of figure 4.15, efforts and flows per the junction equations of §4.4. */
  const double sgn = (double)p->m.motion;
  const double e7 = p->dv.inertia_mass * o[PLANT_O_ACCEL];
  const double e11 = s[PLANT_S_JF] * f.p3dot / s[PLANT_S_JR];
  const double e3 = f.p3dot;
  const double e4 = -sgn * s[PLANT_S_TFR];
  const double e8 = -(M * f.sin_t + sgn * M * s[PLANT_S_CRR] * f.cos_t);
  const double e12 = -sgn * s[PLANT_S_TFF];
  const double e13 = f.t_motor;
  const double e10 = e11 - e12 - e13; /* 1-junction: e11 = e10 + e12 + e13 */
  const double e9 = e10 / r;
  const double e6 = e7 + e9 - e8; /* 1-junction: e6 + e8 = e7 + e9 */
  const double e2 = f.t_pedal;
  o[PLANT_O_E1] = s[PLANT_S_PEDAL_TORQUE];
  o[PLANT_O_E2] = e2;
  o[PLANT_O_E3] = e3;
  o[PLANT_O_E4] = e4;
  o[PLANT_O_E5] = r * e6;
  o[PLANT_O_E6] = e6;
  o[PLANT_O_E7] = e7;
  o[PLANT_O_E8] = e8;
  o[PLANT_O_E9] = e9;
  o[PLANT_O_E10] = e10;
  o[PLANT_O_E11] = e11;
  o[PLANT_O_E12] = e12;
  o[PLANT_O_E13] = e13;
  o[PLANT_O_E14] = s[PLANT_S_ALPHA] * f.omega;
  o[PLANT_O_E15] = s[PLANT_S_RE] * f.i;
  o[PLANT_O_E16] = f.V;
  o[PLANT_O_F1] = f.omega / g;
  o[PLANT_O_F2] = f.omega;
  o[PLANT_O_F3] = f.omega;
  o[PLANT_O_F4] = f.omega;
  o[PLANT_O_F5] = f.omega;
  o[PLANT_O_F6] = f.v;
  o[PLANT_O_F7] = f.v;
  o[PLANT_O_F8] = f.v;
  o[PLANT_O_F9] = f.v;
  o[PLANT_O_F10] = f.omega;
  o[PLANT_O_F11] = f.omega;
  o[PLANT_O_F12] = f.omega;
  o[PLANT_O_F13] = f.omega;
  o[PLANT_O_F14] = f.i;
  o[PLANT_O_F15] = f.i;
  o[PLANT_O_F16] = f.i;

  o[PLANT_O_BATT_OUT] = p->y.x[LBOUT];
  o[PLANT_O_BATT_IN] = p->y.x[LBIN];
  o[PLANT_O_PEDAL_WORK] = p->y.x[LPED];
  o[PLANT_O_RE_LOSS] = p->y.x[LRE];
  o[PLANT_O_FRIC_REAR] = p->y.x[LFR];
  o[PLANT_O_FRIC_FRONT] = p->y.x[LFF];
  o[PLANT_O_ROLLING] = p->y.x[LROLL];
  o[PLANT_O_DPE] = p->y.x[LPE];
  /* ΔKE from the states, not from a quadrature, so the balance below checks the integration. */
  const double dke = 0.5 * p->dv.j_total * f.omega * f.omega - p->ke0;
  o[PLANT_O_DKE] = dke;
  const double supplied = p->y.x[LBOUT] - p->y.x[LBIN] + p->y.x[LPED];
  const double used = p->y.x[LRE] + p->y.x[LFR] + p->y.x[LFF] + p->y.x[LROLL] + p->y.x[LPE] + dke;
  const double scale = p->y.x[LBOUT] + p->y.x[LBIN] + p->y.x[LPED];
  o[PLANT_O_BALANCE] = scale > 0.0 ? fabs(supplied - used) / scale : 0.0;
  o[PLANT_O_CHARGE_OUT] = p->x0[XQ] - p->y.x[XQ];
  o[PLANT_O_MIN_SPEED] = p->launched ? p->min_speed : p->min_speed_all;
  o[PLANT_O_MAX_SPEED] = p->max_speed;
  o[PLANT_O_MAX_PEDAL_RPM] = p->max_rpm;
  o[PLANT_O_MEAN_CURRENT] = p->y.t > 0.0 ? (p->x0[XQ] - p->y.x[XQ]) / p->y.t : f.i;
  o[PLANT_O_STEPS] = (double)p->y.steps;
  o[PLANT_O_RHS_EVALS] = (double)p->rhs_evals;
  o[PLANT_O_EVENTS] = (double)p->events;
}

/* Speed extrema are exact: they are sampled at every step end and at every
 * acceleration-sign event. The launch from rest is left out of the minimum. */
static void update_stats(thesis *p) {
  const double omega = current_omega(p);
  const double v = p->set[PLANT_S_RADIUS] * omega;
  const double rpm = fabs(omega) / p->set[PLANT_S_GEAR] * 60.0 / TWO_PI;
  if (fabs(v) > p->max_speed) p->max_speed = fabs(v);
  if (rpm > p->max_rpm) p->max_rpm = rpm;
  if (fabs(v) < p->min_speed_all) p->min_speed_all = fabs(v);
  if (p->launched && fabs(v) < p->min_speed) p->min_speed = fabs(v);
}

/* A stop rule already broken (a limit moved past the present state, or a start
 * beyond it) ends the run now: its guard can no longer cross. At rest with no
 * current nothing can change until an input does. */
static void check_status(thesis *p) {
  if (p->status != PLANT_RUNNING) return;
  double g[NG];
  eval_guards(p, &p->m, p->y.t, p->y.x, g);
  if (g[G_VLOW] < 0.0) p->status = PLANT_STOP_VOLTAGE_LOW;
  else if (g[G_VHIGH] < 0.0) p->status = PLANT_STOP_VOLTAGE_HIGH;
  else if (g[G_XMAX] < 0.0) p->status = PLANT_STOP_DISTANCE;
  else if (g[G_TMAX] < 0.0) p->status = PLANT_STOP_TIME;
  if (p->status != PLANT_RUNNING || p->m.motion != 0) return;
  forces f;
  eval_forces(p, &p->m, p->y.x, &f);
  if (f.i == 0.0) p->status = PLANT_STALLED;
}

/* ---- lifecycle and settings --------------------------------------------------- */

thesis *thesis_create(const double *set, char *err, size_t errlen) {
  thesis *p = (thesis *)calloc(1, sizeof(thesis));
  if (!p) return NULL;
  p->set = set;
  p->err = err;
  p->errlen = errlen;
  thesis_reset(p);
  return p;
}

void thesis_destroy(thesis *p) {
  if (!p) return;
  dist_table_free(&p->grade);
  free(p->series);
  free(p);
}

void thesis_reset(thesis *p) {
  derive(p);
  memset(p->y.x, 0, sizeof p->y.x);
  p->y.t = 0.0;
  p->y.x[XQ] = p->set[PLANT_S_START_VOLTAGE] * p->set[PLANT_S_CB];
  p->y.x[XP3] = p->set[PLANT_S_START_SPEED] / p->set[PLANT_S_RADIUS] * p->set[PLANT_S_JR];
  memcpy(p->x0, p->y.x, sizeof p->x0);
  p->status = PLANT_RUNNING;
  p->y.steps = p->rhs_evals = p->events = 0;
  p->y.h_next = 0.0;
  p->srows = 0;
  p->sclosed = 0;
  p->sinterval = 0.0;
  classify(p, 1);
  p->ke0 = 0.5 * p->dv.j_total * current_omega(p) * current_omega(p);
  p->launched = p->set[PLANT_S_START_SPEED] != 0.0;
  p->min_speed = p->min_speed_all = INFINITY;
  p->max_speed = 0.0;
  p->max_rpm = 0.0;
  update_stats(p);
  check_status(p);
  refresh_outputs(p);
}

/* After plant.c stored one or several settings together (jr_before: Jr before them). A mass
 * change mid-ride keeps the wheel speed (how the rider's momentum changes is outside this
 * model); the kinetic-energy baseline takes the jump, so the ledger stays a balance of bond
 * powers. The stop rules see the new settings only as a whole. */
void thesis_settings_changed(thesis *p, double jr_before) {
  const double old_j = p->dv.j_total;
  const double jr = jr_before;
  const double omega = (p->m.motion == 0) ? 0.0 : p->y.x[XP3] / jr;
  derive(p);
  p->ke0 += 0.5 * (p->dv.j_total - old_j) * omega * omega;
  if (p->status == PLANT_STALLED) p->status = PLANT_RUNNING;
  classify(p, p->m.motion != 0 ? p->m.motion : 1);
  check_status(p);
  refresh_outputs(p);
}

int thesis_status(const thesis *p) { return p->status; }
const double *thesis_outputs(const thesis *p) { return p->out; }

/* ---- stepping with events ------------------------------------------------------ */

/* After the state has crossed the guards flagged in crossed[]: switch modes, or end
 * the run. Several can cross at one instant (a stop on a grade breakpoint). */
static void apply_events(thesis *p, const int *crossed) {
  /* The first stop rule in guard order names the reason. */
  for (int k = 0; k < NG; ++k) {
    if (!crossed[k]) continue;
    p->events++;
    switch (k) {
    case G_VLOW: if (p->status == PLANT_RUNNING) p->status = PLANT_STOP_VOLTAGE_LOW; break;
    case G_VHIGH: if (p->status == PLANT_RUNNING) p->status = PLANT_STOP_VOLTAGE_HIGH; break;
    case G_XMAX: if (p->status == PLANT_RUNNING) p->status = PLANT_STOP_DISTANCE; break;
    case G_TMAX: if (p->status == PLANT_RUNNING) p->status = PLANT_STOP_TIME; break;
    case G_MOTION:
      if (p->m.motion != 0) p->y.x[XP3] = 0.0; /* came to rest (or reverses, decided by classify) */
      break;
    case G_ACCEL:
      if (p->m.asign > 0) p->launched = 1; /* first peak of speed: the launch is over */
      break;
    default: break;
    }
  }
  classify(p, p->m.motion != 0 ? p->m.motion : 1);
  check_status(p);
}

/* Recording and statistics after every step, while the step's modes and stages hold. */
static void sys_on_step(void *ctx, hy_state *y, const double *x0, double t0, double h) {
  (void)y;
  thesis *p = (thesis *)ctx;
  series_record_step(p, x0, t0, h);
  update_stats(p);
}

static void sys_on_events(void *ctx, hy_state *y, const int *crossed) {
  (void)y;
  thesis *p = (thesis *)ctx;
  apply_events(p, crossed);
  update_stats(p);
}

/* One fixed step without refreshing the outputs (callers do that once). */
static void fixed_step(thesis *p, double dt) {
  if (p->status != PLANT_RUNNING) return;
  if (!(dt > 0.0) || !isfinite(dt)) {
    snprintf(p->err, p->errlen, "dt: %g s is not a positive finite step", dt);
    return;
  }
  /* An explicit step is stable only for h below about 3·τ (the motor's damping
   * time constant), so a step longer than τ is split into equal sub-steps. The
   * thesis's parameters (τ ≈ 10–100 s) never need this at dashboard steps. */
  const double tau = p->dv.tau_mech_s;
  int nsub = 1;
  if (dt > tau) nsub = dt / tau >= MAX_SUBSTEPS ? MAX_SUBSTEPS : (int)ceil(dt / tau);
  if (hy_advance_fixed(&SYS, p, &p->y, dt, nsub, MAX_EVENTS_PER_STEP) == HY_NONFINITE) {
    p->status = PLANT_NUMERIC_ERROR;
    snprintf(p->err, p->errlen, "numeric error at t = %g s: the state became non-finite (step %g s too large?)",
             p->y.t, p->y.h_failed);
  }
}

int thesis_advance_fixed(thesis *p, double dt, int n) {
  for (int k = 0; k < n && p->status == PLANT_RUNNING; ++k) fixed_step(p, dt);
  series_close(p);
  refresh_outputs(p);
  return p->status;
}

int thesis_hold_stalled(thesis *p, double dt_s) {
  if (p->status != PLANT_STALLED) return p->status;
  if (!(dt_s > 0.0) || !isfinite(dt_s)) {
    snprintf(p->err, p->errlen, "dt: %g s is not a positive finite step", dt_s);
    return p->status;
  }
  double t1 = p->y.t + dt_s;
  if (t1 >= p->set[PLANT_S_MAX_TIME]) {
    t1 = p->set[PLANT_S_MAX_TIME] > p->y.t ? p->set[PLANT_S_MAX_TIME] : p->y.t;
    p->status = PLANT_STOP_TIME;
    p->events++;
  }
  /* The state is constant, so the rows due are copies of it. */
  while (p->sinterval > 0.0 && p->snext <= t1) {
    if (series_append(p, p->snext, p->y.x) != 0) {
      p->sinterval = 0.0;
      snprintf(p->err, p->errlen, "series: out of memory after %d rows; recording stopped", p->srows);
      break;
    }
    p->snext_k += 1.0;
    p->snext = p->snext_k * p->sinterval;
  }
  p->y.t = t1;
  p->y.k1_valid = 0;
  /* Stalled is not an end here: the series closes only when the clock runs out. */
  if (p->status == PLANT_STOP_TIME) series_close(p);
  refresh_outputs(p);
  return p->status;
}

int thesis_advance_adaptive(thesis *p, double t_end) {
  const int r = hy_advance_adaptive(&SYS, p, &p->y, t_end, p->set[PLANT_S_MAX_STEP], MAX_STEPS_PER_CALL);
  if (r == HY_BUDGET) {
    p->status = PLANT_NUMERIC_ERROR;
    snprintf(p->err, p->errlen,
             "adaptive integrator: over %ld steps by t = %g s; the motor time constant J·Re/α² = %g s is too short "
             "for this ride (stiff settings)",
             MAX_STEPS_PER_CALL, p->y.t, p->dv.tau_mech_s);
  } else if (r == HY_UNDERFLOW) {
    p->status = PLANT_NUMERIC_ERROR;
    snprintf(p->err, p->errlen, "adaptive integrator: step size underflow at t = %g s", p->y.t);
  }
  series_close(p);
  refresh_outputs(p);
  return p->status;
}
