/*
 * plant.c — Kalolia (2012) e-bike bond graph (figs. 4.15/4.16) as a hybrid ODE.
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
 * One Runge–Kutta tableau (Dormand–Prince 5(4)) serves both the fixed-step mode
 * (error estimate ignored) and the adaptive mode (error-controlled).
 */
#include "plant.h"
#include "detmath.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { XP3, XQ, XX, XH, LBOUT, LBIN, LPED, LRE, LFR, LFF, LROLL, LPE, NX };
enum { NX_CONTROLLED = XH + 1 };
enum { G_VLOW, G_VHIGH, G_XMAX, G_TMAX, G_SEG, G_CLAMP, G_ISIGN, G_MOTION, G_ACCEL, NG };

#define MAX_ANGLE_RAD 0.6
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
  double k[7][NX]; /* k[0] = f(x0) … k[6] = f(x1); k[6] valid only when has_k7 */
  int has_k7;
} stages;

typedef struct {
  double weight_n, inertia_mass, j_total, bt;
  double tau_mech_s; /* J·Re/α²: how fast the motor's back-EMF damps the wheel */
  /* Products and reciprocals the right-hand side would otherwise redo each call. */
  double inv_jr, inv_cb, inv_re, inv_bt, t_pedal, r_weight, r_weight_crr, t_fric_fixed;
  double re, tfr, tff, weight_crr;
} derived;

typedef struct {
  double x0, a0, slope, sin_a, cos_a;
  int flat;
} segment;

struct plant {
  double set[PLANT_NSETTINGS];
  derived dv;
  double t, x[NX], x0[NX];
  modes m;
  segment segc; /* the line of the grade segment m.seg */
  int status;
  int launched;
  double min_speed, min_speed_all, max_speed, max_rpm;
  double ke0; /* kinetic energy the ledger counts from */
  double h_next;
  stages st;   /* the last step's stages; st.k[0] = f(x) when k1_valid */
  int k1_valid; /* also: g_start holds the guards at x */
  double g_start[NG];
  double *series; /* recorded rows of PLANT_NSERIES columns */
  int srows, scap, sclosed;
  double sinterval, snext, snext_k;
  long steps, rhs_evals, events;
  double *gx, *ga; /* grade table */
  int gn;
  double out[PLANT_NOUTPUTS];
  char err[200];
};

/* A loop, not memcpy: wasm has no inline memcpy for these small fixed sizes, and
 * musl's out-of-line one is slow for them. clang would turn the loop back into a
 * memcpy call; build-wasm.sh passes -fno-builtin-memcpy to keep it a loop. */
static inline void copy_n(double *dst, const double *src, int n) {
  for (int j = 0; j < n; ++j) dst[j] = src[j];
}

/* ---- the settings table ---------------------------------------------------- */

static const char *const setting_names[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) #name,
    PLANT_SETTINGS(X_)
#undef X_
};
static const char *const setting_units[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) unit,
    PLANT_SETTINGS(X_)
#undef X_
};
static const char *const setting_descs[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) desc,
    PLANT_SETTINGS(X_)
#undef X_
};
static const double setting_defaults[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) def,
    PLANT_SETTINGS(X_)
#undef X_
};
static const double setting_mins[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) lo,
    PLANT_SETTINGS(X_)
#undef X_
};
static const double setting_maxs[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) hi,
    PLANT_SETTINGS(X_)
#undef X_
};
static const int setting_models[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) models,
    PLANT_SETTINGS(X_)
#undef X_
};
static const char *const setting_groups[] = {
#define X_(id, name, def, lo, hi, unit, models, group, desc) group,
    PLANT_SETTINGS(X_)
#undef X_
};
static const char *const series_names[] = {
#define X_(id, name) #name,
    PLANT_SERIES(X_)
#undef X_
};
static const char *const output_names[] = {
#define X_(id, name) #name,
    PLANT_OUTPUTS(X_)
#undef X_
};

int plant_setting_count(void) { return PLANT_NSETTINGS; }
int plant_output_count(void) { return PLANT_NOUTPUTS; }
static int valid_setting(int id) { return id >= 0 && id < PLANT_NSETTINGS; }
const char *plant_setting_name(int id) { return valid_setting(id) ? setting_names[id] : ""; }
int plant_setting_by_name(const char *name) {
  for (int i = 0; name && i < PLANT_NSETTINGS; ++i)
    if (strcmp(setting_names[i], name) == 0) return i;
  return -1;
}
const char *plant_setting_unit(int id) { return valid_setting(id) ? setting_units[id] : ""; }
const char *plant_setting_description(int id) { return valid_setting(id) ? setting_descs[id] : ""; }
double plant_setting_default(int id) { return valid_setting(id) ? setting_defaults[id] : 0.0; }
double plant_setting_min(int id) { return valid_setting(id) ? setting_mins[id] : 0.0; }
double plant_setting_max(int id) { return valid_setting(id) ? setting_maxs[id] : 0.0; }
int plant_setting_models(int id) { return valid_setting(id) ? setting_models[id] : 0; }
const char *plant_setting_group(int id) { return valid_setting(id) ? setting_groups[id] : ""; }
const char *plant_output_name(int id) { return (id >= 0 && id < PLANT_NOUTPUTS) ? output_names[id] : ""; }

static int is_enum_setting(int id) {
  return id == PLANT_S_MODEL || id == PLANT_S_MODE || id == PLANT_S_STOP_LOW_ON || id == PLANT_S_STOP_HIGH_ON;
}

/* ---- derived quantities ---------------------------------------------------- */

static void derive(plant *p) {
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
}

/* ---- grade table ----------------------------------------------------------- */

/* The locked segment's line θ = a0 + slope·(x − x0), and sin/cos when it is flat
 * (every thesis profile), so the right-hand side evaluates no series then. */
static void cache_segment(plant *p) {
  segment *c = &p->segc;
  const int n = p->gn, k = p->m.seg;
  c->x0 = 0.0;
  c->slope = 0.0;
  if (n == 0)
    c->a0 = 0.0;
  else if (k < 0)
    c->a0 = p->ga[0];
  else if (k >= n - 1)
    c->a0 = p->ga[n - 1];
  else {
    /* Within a locked segment the line is extrapolated, so a stage that overshoots
     * a breakpoint sees a smooth right-hand side. */
    c->x0 = p->gx[k];
    c->a0 = p->ga[k];
    c->slope = (p->ga[k + 1] - p->ga[k]) / (p->gx[k + 1] - p->gx[k]);
  }
  c->flat = c->slope == 0.0;
  c->sin_a = det_sin(c->a0);
  c->cos_a = det_cos(c->a0);
}

/* The segment that holds x when moving in direction dir (ties go the way of travel). */
static int find_segment(const plant *p, double x, int dir) {
  const int n = p->gn;
  if (n == 0) return -1;
  if (dir >= 0) {
    if (x < p->gx[0]) return -1;
    int k = 0;
    while (k + 1 < n && p->gx[k + 1] <= x) ++k; /* x ≥ x_k+1: beyond this segment */
    return k;
  }
  if (x <= p->gx[0]) return -1;
  int k = 0;
  while (k + 1 < n && p->gx[k + 1] < x) ++k;
  return k;
}

int plant_set_grade_table(plant *p, const double *x_m, const double *angle_rad, int n) {
  if (n < 0 || n > 10000000) {
    snprintf(p->err, sizeof p->err, "grade table: point count %d is out of range", n);
    return -1;
  }
  for (int k = 0; k < n; ++k) {
    if (!isfinite(x_m[k]) || !isfinite(angle_rad[k])) {
      snprintf(p->err, sizeof p->err, "grade table: point %d is not a finite number", k);
      return -1;
    }
    if (fabs(angle_rad[k]) > MAX_ANGLE_RAD) {
      snprintf(p->err, sizeof p->err, "grade table: point %d has angle %g rad, beyond the ±%g rad the plant accepts",
               k, angle_rad[k], MAX_ANGLE_RAD);
      return -1;
    }
    if (k > 0 && x_m[k] < x_m[k - 1]) {
      snprintf(p->err, sizeof p->err, "grade table: distance decreases at point %d (%g m after %g m)", k, x_m[k],
               x_m[k - 1]);
      return -1;
    }
    if (k > 1 && x_m[k] == x_m[k - 2]) {
      snprintf(p->err, sizeof p->err, "grade table: more than two points share distance %g m (point %d)", x_m[k], k);
      return -1;
    }
  }
  double *gx = NULL, *ga = NULL;
  if (n > 0) {
    gx = (double *)malloc(sizeof(double) * (size_t)n);
    ga = (double *)malloc(sizeof(double) * (size_t)n);
    if (!gx || !ga) {
      free(gx);
      free(ga);
      snprintf(p->err, sizeof p->err, "grade table: out of memory for %d points", n);
      return -1;
    }
    memcpy(gx, x_m, sizeof(double) * (size_t)n);
    memcpy(ga, angle_rad, sizeof(double) * (size_t)n);
  }
  free(p->gx);
  free(p->ga);
  p->gx = gx;
  p->ga = ga;
  p->gn = n;
  p->m.seg = find_segment(p, p->x[XX], p->m.motion >= 0 ? 1 : -1);
  cache_segment(p);
  p->k1_valid = 0;
  return 0;
}

/* ---- the model ------------------------------------------------------------- */

typedef struct {
  double omega, v, V, i_raw, i, theta, sin_t, cos_t;
  double t_pedal, t_motor, t_grade, t_fric, t_other, t_net;
  double p3dot;
} forces;

static inline __attribute__((always_inline)) void eval_forces(const plant *p, const modes *m, const double *x,
                                                             forces *f) {
  const double *s = p->set;
  const derived *d = &p->dv;
  const segment *c = &p->segc;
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
static inline __attribute__((always_inline)) void rhs(plant *p, const modes *m, const double *x,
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
static double mode_guard_clamp(const plant *p, const modes *m, const forces *f) {
  const int mode = (int)p->set[PLANT_S_MODE];
  if (mode == PLANT_MODE_BATTERY) return m->clamp ? -f->i_raw : f->i_raw;
  if (mode == PLANT_MODE_MANUAL) return m->clamp ? f->i_raw : -f->i_raw;
  return 1.0;
}

static void eval_guards(const plant *p, const modes *m, double t, const double *x, double *g) {
  forces f;
  eval_forces(p, m, x, &f);
  const double *s = p->set;
  g[G_VLOW] = s[PLANT_S_STOP_LOW_ON] != 0.0 ? f.V - s[PLANT_S_STOP_LOW] : 1.0;
  g[G_VHIGH] = s[PLANT_S_STOP_HIGH_ON] != 0.0 ? s[PLANT_S_STOP_HIGH] - f.V : 1.0;
  g[G_XMAX] = s[PLANT_S_MAX_DISTANCE] - x[XX];
  g[G_TMAX] = s[PLANT_S_MAX_TIME] - t;
  g[G_SEG] = 1.0;
  if (p->gn > 0 && m->motion > 0 && m->seg < p->gn - 1) g[G_SEG] = p->gx[m->seg + 1] - x[XX];
  if (p->gn > 0 && m->motion < 0 && m->seg >= 0) g[G_SEG] = x[XX] - p->gx[m->seg];
  g[G_CLAMP] = mode_guard_clamp(p, m, &f);
  g[G_ISIGN] = m->clamp ? 1.0 : (double)m->isign * f.i;
  if (m->motion == 0)
    g[G_MOTION] = f.t_fric - fabs(f.t_other); /* static friction holds while ≥ 0 */
  else
    g[G_MOTION] = (double)m->motion * x[XP3];
  g[G_ACCEL] = (m->motion == 0) ? 1.0 : (double)m->asign * f.p3dot;
}

/* Choose every discrete mode from the continuous state, so that all guards are ≥ 0. */
static void classify(plant *p, int dir_hint) {
  modes *m = &p->m;
  forces f;
  const int mode = (int)p->set[PLANT_S_MODE];
  const int dir = p->x[XP3] > 0.0 ? 1 : p->x[XP3] < 0.0 ? -1 : dir_hint;
  m->seg = find_segment(p, p->x[XX], dir);
  cache_segment(p);
  if (p->x[XP3] > 0.0)
    m->motion = 1;
  else if (p->x[XP3] < 0.0)
    m->motion = -1;
  else {
    /* At rest the motor current is (V/Re) limited by the mode's clamp. */
    m->motion = 0;
    m->clamp = 0;
    eval_forces(p, m, p->x, &f);
    m->clamp = (mode == PLANT_MODE_BATTERY && f.i_raw < 0.0) || (mode == PLANT_MODE_MANUAL && f.i_raw > 0.0) ||
               mode == PLANT_MODE_OPEN;
    eval_forces(p, m, p->x, &f);
    if (fabs(f.t_other) > f.t_fric) m->motion = f.t_other > 0.0 ? 1 : -1;
  }
  if (m->motion != 0 && m->motion != dir) {
    m->seg = find_segment(p, p->x[XX], m->motion);
    cache_segment(p);
  }
  m->clamp = 0;
  m->isign = 1;
  eval_forces(p, m, p->x, &f);
  if (mode == PLANT_MODE_BATTERY) m->clamp = f.i_raw < 0.0;
  if (mode == PLANT_MODE_MANUAL) m->clamp = f.i_raw > 0.0;
  if (mode == PLANT_MODE_OPEN) m->clamp = 1;
  eval_forces(p, m, p->x, &f);
  m->isign = (mode == PLANT_MODE_MANUAL || (mode == PLANT_MODE_REGEN && f.i < 0.0)) ? -1 : 1;
  m->asign = f.p3dot < 0.0 ? -1 : 1;
  p->k1_valid = 0;
}

/* ---- Dormand–Prince 5(4) ----------------------------------------------------- */

static const double A21 = 1.0 / 5.0;
static const double A31 = 3.0 / 40.0, A32 = 9.0 / 40.0;
static const double A41 = 44.0 / 45.0, A42 = -56.0 / 15.0, A43 = 32.0 / 9.0;
static const double A51 = 19372.0 / 6561.0, A52 = -25360.0 / 2187.0, A53 = 64448.0 / 6561.0, A54 = -212.0 / 729.0;
static const double A61 = 9017.0 / 3168.0, A62 = -355.0 / 33.0, A63 = 46732.0 / 5247.0, A64 = 49.0 / 176.0,
                    A65 = -5103.0 / 18656.0;
static const double B1 = 35.0 / 384.0, B3 = 500.0 / 1113.0, B4 = 125.0 / 192.0, B5 = -2187.0 / 6784.0,
                    B6 = 11.0 / 84.0;
static const double E1 = 71.0 / 57600.0, E3 = -71.0 / 16695.0, E4 = 71.0 / 1920.0, E5 = -17253.0 / 339200.0,
                    E6 = 22.0 / 525.0, E7 = -1.0 / 40.0;

/* One step of length h from p->x with st->k[0] = f(p->x). Writes x1; with
 * want_k7 or err, also st->k[6] = f(x1) (the next step's first stage); with err,
 * the scaled error norm. */
static void dp_step(plant *p, stages *st, double h, double *x1, int want_k7, double *err) {
  double y[NX];
  double(*k)[NX] = st->k;
  const double *x0 = p->x;
  const modes *m = &p->m;
  int j;
  for (j = 0; j < NX; ++j) y[j] = x0[j] + h * A21 * k[0][j];
  rhs(p, m, y, k[1]);
  for (j = 0; j < NX; ++j) y[j] = x0[j] + h * (A31 * k[0][j] + A32 * k[1][j]);
  rhs(p, m, y, k[2]);
  for (j = 0; j < NX; ++j) y[j] = x0[j] + h * (A41 * k[0][j] + A42 * k[1][j] + A43 * k[2][j]);
  rhs(p, m, y, k[3]);
  for (j = 0; j < NX; ++j) y[j] = x0[j] + h * (A51 * k[0][j] + A52 * k[1][j] + A53 * k[2][j] + A54 * k[3][j]);
  rhs(p, m, y, k[4]);
  for (j = 0; j < NX; ++j)
    y[j] = x0[j] + h * (A61 * k[0][j] + A62 * k[1][j] + A63 * k[2][j] + A64 * k[3][j] + A65 * k[4][j]);
  rhs(p, m, y, k[5]);
  for (j = 0; j < NX; ++j)
    x1[j] = x0[j] + h * (B1 * k[0][j] + B3 * k[2][j] + B4 * k[3][j] + B5 * k[4][j] + B6 * k[5][j]);
  if (p->m.motion == 0) x1[XP3] = 0.0; /* at rest the momentum is exactly zero */
  st->has_k7 = 0;
  if (!want_k7 && !err) return;
  rhs(p, m, x1, k[6]);
  st->has_k7 = 1;
  if (!err) return;
  const double rtol = p->set[PLANT_S_RTOL];
  const double atol = p->set[PLANT_S_ATOL_SCALE];
  /* Nominal sizes make the absolute tolerance meaningful for each state's unit. */
  const double nominal[NX_CONTROLLED] = {p->set[PLANT_S_JR] * 30.0, p->set[PLANT_S_CB] * 50.0, 1e4, 100.0};
  /* The error is controlled on the physical states; the ledger quadratures are
   * smooth functions of them and ride along (the energy-balance check confirms). */
  double sum = 0.0;
  for (j = 0; j < NX_CONTROLLED; ++j) {
    const double e =
        h * (E1 * k[0][j] + E3 * k[2][j] + E4 * k[3][j] + E5 * k[4][j] + E6 * k[5][j] + E7 * k[6][j]);
    const double sc = atol * nominal[j] + rtol * fmax(fabs(x0[j]), fabs(x1[j]));
    const double q = e / sc;
    sum += q * q;
  }
  *err = sqrt(sum / NX_CONTROLLED);
}

/* Dormand–Prince's 4th-order continuous extension (Hairer & Wanner's dopri5):
 * the state at x0 + θ·h, 0 ≤ θ ≤ 1, from the stages of an accepted step. */
static void dp_dense(const double *x0, const double *x1, const stages *st, double h, double th, double *y) {
  static const double D1 = -12715105075.0 / 11282082432.0, D3 = 87487479700.0 / 32700410799.0,
                      D4 = -10690763975.0 / 1880347072.0, D5 = 701980252875.0 / 199316789632.0,
                      D6 = -1453857185.0 / 822651844.0, D7 = 69997945.0 / 29380423.0;
  const double(*k)[NX] = st->k;
  const double th1 = 1.0 - th;
  for (int j = 0; j < NX; ++j) {
    const double ydiff = x1[j] - x0[j];
    const double bspl = h * k[0][j] - ydiff;
    const double c4 = ydiff - h * k[6][j] - bspl;
    const double c5 = h * (D1 * k[0][j] + D3 * k[2][j] + D4 * k[3][j] + D5 * k[4][j] + D6 * k[5][j] + D7 * k[6][j]);
    y[j] = x0[j] + th * (ydiff + th1 * (bspl + th * (c4 + th1 * c5)));
  }
}

static double current_omega(const plant *p) {
  return (p->m.motion == 0) ? 0.0 : p->x[XP3] / p->set[PLANT_S_JR];
}

/* ---- the recorded time series -------------------------------------------------- */

static int series_append(plant *p, double t, const double *x) {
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
static void series_record_step(plant *p, const double *x0, double t0, stages *st, double h) {
  if (!(p->sinterval > 0.0)) return;
  const double t1 = t0 + h;
  while (p->snext <= t1) {
    double y[NX];
    const double th = (p->snext - t0) / h;
    if (th <= 0.0) {
      memcpy(y, x0, sizeof y);
    } else {
      if (!st->has_k7) {
        rhs(p, &p->m, p->x, st->k[6]);
        st->has_k7 = 1;
      }
      dp_dense(x0, p->x, st, h, th, y);
    }
    if (series_append(p, p->snext, y) != 0) {
      p->sinterval = 0.0;
      snprintf(p->err, sizeof p->err, "series: out of memory after %d rows; recording stopped", p->srows);
      return;
    }
    p->snext_k += 1.0;
    p->snext = p->snext_k * p->sinterval;
  }
}

int plant_record(plant *p, double interval_s) {
  if (!(interval_s >= 0.0) || !isfinite(interval_s)) {
    snprintf(p->err, sizeof p->err, "record interval: %g s is not a finite number ≥ 0", interval_s);
    return -1;
  }
  p->srows = 0;
  p->sinterval = interval_s;
  p->snext_k = 0.0;
  p->snext = 0.0;
  if (interval_s > 0.0) {
    /* Rows fall on whole multiples of the interval from t = 0. */
    p->snext_k = ceil(p->t / interval_s);
    p->snext = p->snext_k * interval_s;
    if (p->snext == p->t) {
      series_append(p, p->t, p->x);
      p->snext_k += 1.0;
      p->snext = p->snext_k * interval_s;
    }
  }
  return 0;
}

/* The final state of a run ends the series, whatever the interval. */
static void series_close(plant *p) {
  if (p->sinterval > 0.0 && p->status != PLANT_RUNNING && !p->sclosed) {
    const double *last = p->srows ? p->series + (size_t)(p->srows - 1) * PLANT_NSERIES : NULL;
    if (!last || last[PLANT_C_TIME] != p->t) series_append(p, p->t, p->x);
    p->sclosed = 1;
  }
}

const double *plant_series(const plant *p) { return p->series; }
int plant_series_rows(const plant *p) { return p->srows; }
int plant_series_cols(void) { return PLANT_NSERIES; }
const char *plant_series_col_name(int c) { return (c >= 0 && c < PLANT_NSERIES) ? series_names[c] : ""; }

/* ---- outputs and statistics ----------------------------------------------------- */

static void refresh_outputs(plant *p) {
  forces f;
  eval_forces(p, &p->m, p->x, &f);
  const double *s = p->set;
  const double r = s[PLANT_S_RADIUS], g = s[PLANT_S_GEAR], M = p->dv.weight_n;
  double *o = p->out;
  o[PLANT_O_TIME] = p->t;
  o[PLANT_O_DISTANCE] = p->x[XX];
  o[PLANT_O_SPEED] = f.v;
  o[PLANT_O_WHEEL_OMEGA] = f.omega;
  o[PLANT_O_PEDAL_RPM] = f.omega / g * 60.0 / TWO_PI;
  o[PLANT_O_VOLTAGE] = f.V;
  o[PLANT_O_CURRENT] = f.i;
  o[PLANT_O_GRADE] = f.theta;
  o[PLANT_O_ELEVATION] = p->x[XH];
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

  o[PLANT_O_BATT_OUT] = p->x[LBOUT];
  o[PLANT_O_BATT_IN] = p->x[LBIN];
  o[PLANT_O_PEDAL_WORK] = p->x[LPED];
  o[PLANT_O_RE_LOSS] = p->x[LRE];
  o[PLANT_O_FRIC_REAR] = p->x[LFR];
  o[PLANT_O_FRIC_FRONT] = p->x[LFF];
  o[PLANT_O_ROLLING] = p->x[LROLL];
  o[PLANT_O_DPE] = p->x[LPE];
  /* ΔKE from the states, not from a quadrature, so the balance below checks the integration. */
  const double dke = 0.5 * p->dv.j_total * f.omega * f.omega - p->ke0;
  o[PLANT_O_DKE] = dke;
  const double supplied = p->x[LBOUT] - p->x[LBIN] + p->x[LPED];
  const double used = p->x[LRE] + p->x[LFR] + p->x[LFF] + p->x[LROLL] + p->x[LPE] + dke;
  const double scale = p->x[LBOUT] + p->x[LBIN] + p->x[LPED];
  o[PLANT_O_BALANCE] = scale > 0.0 ? fabs(supplied - used) / scale : 0.0;
  o[PLANT_O_CHARGE_OUT] = p->x0[XQ] - p->x[XQ];
  o[PLANT_O_MIN_SPEED] = p->launched ? p->min_speed : p->min_speed_all;
  o[PLANT_O_MAX_SPEED] = p->max_speed;
  o[PLANT_O_MAX_PEDAL_RPM] = p->max_rpm;
  o[PLANT_O_MEAN_CURRENT] = p->t > 0.0 ? (p->x0[XQ] - p->x[XQ]) / p->t : f.i;
  o[PLANT_O_STEPS] = (double)p->steps;
  o[PLANT_O_RHS_EVALS] = (double)p->rhs_evals;
  o[PLANT_O_EVENTS] = (double)p->events;
}

/* Speed extrema are exact: they are sampled at every step end and at every
 * acceleration-sign event. The launch from rest is left out of the minimum. */
static void update_stats(plant *p) {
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
static void check_status(plant *p) {
  if (p->status != PLANT_RUNNING) return;
  double g[NG];
  eval_guards(p, &p->m, p->t, p->x, g);
  if (g[G_VLOW] < 0.0) p->status = PLANT_STOP_VOLTAGE_LOW;
  else if (g[G_VHIGH] < 0.0) p->status = PLANT_STOP_VOLTAGE_HIGH;
  else if (g[G_XMAX] < 0.0) p->status = PLANT_STOP_DISTANCE;
  else if (g[G_TMAX] < 0.0) p->status = PLANT_STOP_TIME;
  if (p->status != PLANT_RUNNING || p->m.motion != 0) return;
  forces f;
  eval_forces(p, &p->m, p->x, &f);
  if (f.i == 0.0) p->status = PLANT_STALLED;
}

/* ---- lifecycle and settings --------------------------------------------------- */

plant *plant_create(void) {
  plant *p = (plant *)calloc(1, sizeof(plant));
  if (!p) return NULL;
  for (int k = 0; k < PLANT_NSETTINGS; ++k) p->set[k] = setting_defaults[k];
  plant_reset(p);
  return p;
}

void plant_destroy(plant *p) {
  if (!p) return;
  free(p->gx);
  free(p->ga);
  free(p->series);
  free(p);
}

void plant_reset(plant *p) {
  derive(p);
  memset(p->x, 0, sizeof p->x);
  p->t = 0.0;
  p->x[XQ] = p->set[PLANT_S_START_VOLTAGE] * p->set[PLANT_S_CB];
  p->x[XP3] = p->set[PLANT_S_START_SPEED] / p->set[PLANT_S_RADIUS] * p->set[PLANT_S_JR];
  memcpy(p->x0, p->x, sizeof p->x);
  p->status = PLANT_RUNNING;
  p->steps = p->rhs_evals = p->events = 0;
  p->h_next = 0.0;
  p->err[0] = 0;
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

int plant_set(plant *p, int id, double value) {
  if (!valid_setting(id)) {
    snprintf(p->err, sizeof p->err, "setting id %d does not exist (0..%d)", id, PLANT_NSETTINGS - 1);
    return -1;
  }
  const char *name = setting_names[id];
  if (!isfinite(value)) {
    snprintf(p->err, sizeof p->err, "%s: %g is not a finite number", name, value);
    return -1;
  }
  if (value < setting_mins[id] || value > setting_maxs[id]) {
    const char *unit = setting_units[id];
    if (strcmp(unit, "1") == 0 || strcmp(unit, "enum") == 0 || strcmp(unit, "bool") == 0) unit = "";
    snprintf(p->err, sizeof p->err, "%s: %g%s%s is outside the allowed range %g to %g", name, value, *unit ? " " : "",
             unit, setting_mins[id], setting_maxs[id]);
    return -1;
  }
  if (is_enum_setting(id) && value != floor(value)) {
    snprintf(p->err, sizeof p->err, "%s: %g is not one of the whole-number choices", name, value);
    return -1;
  }
  const double old_j = p->dv.j_total;
  const double omega = current_omega(p);
  p->set[id] = value;
  derive(p);
  /* A mass change mid-ride keeps the wheel speed (how the rider's momentum changes
   * is outside this model); the kinetic-energy baseline takes the jump, so the
   * ledger stays a balance of bond powers. */
  p->ke0 += 0.5 * (p->dv.j_total - old_j) * omega * omega;
  if (p->status == PLANT_STALLED) p->status = PLANT_RUNNING;
  classify(p, p->m.motion != 0 ? p->m.motion : 1);
  check_status(p);
  refresh_outputs(p);
  return 0;
}

double plant_get(const plant *p, int id) { return valid_setting(id) ? p->set[id] : 0.0; }
int plant_status_of(const plant *p) { return p->status; }
const double *plant_outputs(const plant *p) { return p->out; }
const char *plant_error(const plant *p) { return p->err; }

/* ---- stepping with events ------------------------------------------------------ */

static int all_finite(const double *x) {
  for (int j = 0; j < NX; ++j)
    if (!isfinite(x[j])) return 0;
  return 1;
}

/* After the state has crossed the guards flagged in crossed[]: switch modes, or end
 * the run. Several can cross at one instant (a stop on a grade breakpoint). */
static void apply_events(plant *p, const int *crossed) {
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
      if (p->m.motion != 0) p->x[XP3] = 0.0; /* came to rest (or reverses, decided by classify) */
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

/*
 * Advance by at most h. In adaptive mode the step may be rejected (returns 0 and
 * sets *h_suggest). Otherwise returns 1, with *h_taken the length actually
 * advanced (shorter than h when an event cut it).
 */
static int attempt(plant *p, double h, int adaptive, double *h_taken, double *h_suggest) {
  double x1[NX], g0[NG], g1[NG], err = 0.0;
  stages *st = &p->st;
  if (!p->k1_valid) {
    rhs(p, &p->m, p->x, st->k[0]);
    p->k1_valid = 1;
  }
  dp_step(p, st, h, x1, 1, adaptive ? &err : NULL);
  if (adaptive) {
    double fac;
    if (!isfinite(err)) err = 1e10;
    fac = (err <= 1e-30) ? 5.0 : 0.9 * det_pow_m1_5(err);
    if (fac > 5.0) fac = 5.0;
    if (fac < 0.2) fac = 0.2;
    *h_suggest = h * fac;
    if (err > 1.0 || !all_finite(x1)) return 0;
  }
  if (!all_finite(x1)) {
    p->status = PLANT_NUMERIC_ERROR;
    snprintf(p->err, sizeof p->err, "numeric error at t = %g s: the state became non-finite (step %g s too large?)",
             p->t, h);
    *h_taken = 0.0;
    return 1;
  }
  if (p->k1_valid == 2)
    copy_n(g0, p->g_start, NG);
  else
    eval_guards(p, &p->m, p->t, p->x, g0);
  eval_guards(p, &p->m, p->t + h, x1, g1);
  /* The guards that hold at the start are the live ones; the step crosses an event
   * when their minimum goes negative. */
  int live[NG], any = 0;
  double g0min = 1e300, g1min = 1e300;
  for (int j = 0; j < NG; ++j) {
    live[j] = g0[j] >= 0.0;
    if (!live[j]) continue;
    if (g0[j] < g0min) g0min = g0[j];
    if (g1[j] < g1min) g1min = g1[j];
    if (g1[j] < 0.0) any = 1;
  }
  double x0[NX];
  const double t0 = p->t;
  copy_n(x0, p->x, NX);
  if (!any) {
    copy_n(p->x, x1, NX);
    p->t += h;
    *h_taken = h;
    p->steps++;
    series_record_step(p, x0, t0, st, h);
    update_stats(p);
    /* First same as last: f(x1) and the guards at x1 start the next step. */
    if (st->has_k7) {
      copy_n(st->k[0], st->k[6], NX);
      copy_n(p->g_start, g1, NG);
      p->k1_valid = 2;
    } else {
      p->k1_valid = 0;
    }
    return 1;
  }
  /* Illinois on the step length for F(h) = min of the live guards, which is continuous,
   * ≥ 0 at 0 and < 0 at h: its first root is the earliest event, whichever guard it is. */
  double xs[NX], gs[NG];
  double lo = 0.0, hi = h, glo = g0min, ghi = g1min;
  int side = 0;
  const double tol = 4.0 * DBL_EPSILON * fabs(p->t + h) + 1e-12;
  for (int it = 0; it < 200 && hi - lo > tol; ++it) {
    double hm = hi - ghi * (hi - lo) / (ghi - glo);
    if (!(hm > lo && hm < hi)) hm = 0.5 * (lo + hi);
    /* Keep a tolerance's distance from the ends: once the estimate has converged,
     * the next probe lands across the root and closes the bracket. */
    if (hm - lo < 0.5 * tol) hm = lo + 0.5 * tol;
    if (hi - hm < 0.5 * tol) hm = hi - 0.5 * tol;
    dp_step(p, st, hm, xs, 0, NULL);
    eval_guards(p, &p->m, p->t + hm, xs, gs);
    double gm = 1e300;
    for (int j = 0; j < NG; ++j)
      if (live[j] && gs[j] < gm) gm = gs[j];
    if (gm < 0.0) {
      hi = hm;
      ghi = gm;
      if (side == -1) glo *= 0.5;
      side = -1;
    } else {
      lo = hm;
      glo = gm;
      if (side == 1) ghi *= 0.5;
      side = 1;
    }
  }
  dp_step(p, st, hi, xs, 0, NULL);
  eval_guards(p, &p->m, p->t + hi, xs, gs);
  int crossed[NG];
  for (int j = 0; j < NG; ++j) crossed[j] = live[j] && gs[j] < 0.0;
  copy_n(p->x, xs, NX);
  p->t += hi;
  *h_taken = hi;
  p->steps++;
  series_record_step(p, x0, t0, st, hi);
  update_stats(p);
  apply_events(p, crossed);
  update_stats(p);
  p->k1_valid = 0;
  return 1;
}

/* One fixed step without refreshing the outputs (callers do that once). */
static void fixed_step(plant *p, double dt) {
  if (p->status != PLANT_RUNNING) return;
  if (!(dt > 0.0) || !isfinite(dt)) {
    snprintf(p->err, sizeof p->err, "dt: %g s is not a positive finite step", dt);
    return;
  }
  /* An explicit step is stable only for h below about 3·τ (the motor's damping
   * time constant), so a step longer than τ is split into equal sub-steps. The
   * thesis's parameters (τ ≈ 10–100 s) never need this at dashboard steps. */
  const double tau = p->dv.tau_mech_s;
  int nsub = 1;
  if (dt > tau) nsub = dt / tau >= MAX_SUBSTEPS ? MAX_SUBSTEPS : (int)ceil(dt / tau);
  const double t_start = p->t;
  for (int k = 1; k <= nsub && p->status == PLANT_RUNNING; ++k) {
    const double t_end = k == nsub ? t_start + dt : t_start + dt * ((double)k / nsub);
    for (int n = 0; n < MAX_EVENTS_PER_STEP && p->status == PLANT_RUNNING; ++n) {
      double h = t_end - p->t, taken = 0.0, sug = 0.0;
      if (h <= 4.0 * DBL_EPSILON * fabs(t_end)) break;
      attempt(p, h, 0, &taken, &sug);
      if (taken == h) break;
    }
  }
}

int plant_step_fixed(plant *p, double dt) { return plant_advance_fixed(p, dt, 1); }

int plant_advance_fixed(plant *p, double dt, int n) {
  for (int k = 0; k < n && p->status == PLANT_RUNNING; ++k) fixed_step(p, dt);
  series_close(p);
  refresh_outputs(p);
  return p->status;
}

int plant_hold_stalled(plant *p, double dt_s) {
  if (p->status != PLANT_STALLED) return p->status;
  if (!(dt_s > 0.0) || !isfinite(dt_s)) {
    snprintf(p->err, sizeof p->err, "dt: %g s is not a positive finite step", dt_s);
    return p->status;
  }
  double t1 = p->t + dt_s;
  if (t1 >= p->set[PLANT_S_MAX_TIME]) {
    t1 = p->set[PLANT_S_MAX_TIME] > p->t ? p->set[PLANT_S_MAX_TIME] : p->t;
    p->status = PLANT_STOP_TIME;
    p->events++;
  }
  /* The state is constant, so the rows due are copies of it. */
  while (p->sinterval > 0.0 && p->snext <= t1) {
    if (series_append(p, p->snext, p->x) != 0) {
      p->sinterval = 0.0;
      snprintf(p->err, sizeof p->err, "series: out of memory after %d rows; recording stopped", p->srows);
      break;
    }
    p->snext_k += 1.0;
    p->snext = p->snext_k * p->sinterval;
  }
  p->t = t1;
  p->k1_valid = 0;
  /* Stalled is not an end here: the series closes only when the clock runs out. */
  if (p->status == PLANT_STOP_TIME) series_close(p);
  refresh_outputs(p);
  return p->status;
}

int plant_advance_adaptive(plant *p, double t_end) {
  if (p->h_next <= 0.0) p->h_next = 1e-3;
  long budget = MAX_STEPS_PER_CALL;
  while (p->status == PLANT_RUNNING && p->t < t_end) {
    if (--budget < 0) {
      p->status = PLANT_NUMERIC_ERROR;
      snprintf(p->err, sizeof p->err,
               "adaptive integrator: over %ld steps by t = %g s; the motor time constant J·Re/α² = %g s is too short "
               "for this ride (stiff settings)",
               MAX_STEPS_PER_CALL, p->t, p->dv.tau_mech_s);
      break;
    }
    const double rest = t_end - p->t;
    const int clipped = p->h_next >= rest;
    double h = clipped ? rest : p->h_next;
    double taken = 0.0, sug = h;
    if (!attempt(p, h, 1, &taken, &sug)) {
      p->h_next = sug;
      if (p->h_next < 1e-12 * fmax(1.0, fabs(p->t))) {
        p->status = PLANT_NUMERIC_ERROR;
        snprintf(p->err, sizeof p->err, "adaptive integrator: step size underflow at t = %g s", p->t);
      }
      continue;
    }
    /* A step clipped to land on t_end says nothing about the next step's size; one
     * cut short by an event grows from the length it really had. */
    if (taken < h) sug = fmin(sug, 5.0 * taken);
    if (!clipped || sug > p->h_next) p->h_next = sug;
    /* A nearly polynomial solution estimates almost no error, so without a ceiling
     * the step would grow without bound and events would be hunted across eons. */
    if (p->h_next > p->set[PLANT_S_MAX_STEP]) p->h_next = p->set[PLANT_S_MAX_STEP];
    if (clipped && taken == h) p->t = t_end;
  }
  series_close(p);
  refresh_outputs(p);
  return p->status;
}

/* ---- road-model tables (stubs until native/road.c lands) ------------------------ */

int plant_set_heading_table(plant *p, const double *x_m, const double *heading_rad, int n) {
  (void)p; (void)x_m; (void)heading_rad; (void)n;
  return 0;
}
int plant_set_surface_table(plant *p, const double *x_m, const double *crr, int n) {
  (void)p; (void)x_m; (void)crr; (void)n;
  return 0;
}
int plant_set_stops(plant *p, const double *x_m, int n) {
  (void)p; (void)x_m; (void)n;
  return 0;
}
double plant_battery_ocv(const plant *p, double soc) {
  (void)p;
  return soc;
}
void plant_motor_point(const plant *p, double omega_radps, double current_a, double *out4) {
  (void)p; (void)omega_radps; (void)current_a;
  for (int k = 0; k < 4; ++k) out4[k] = 0.0;
}
