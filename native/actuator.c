/* actuator.c — see actuator.h for the equations. */
#include "actuator.h"

#include <math.h>
#include <string.h>

static const double defaults[ACT_NSETTINGS] = {
#define ACT_X_DEF(id, name, def, lo, hi, unit, desc) def,
    ACTUATOR_SETTINGS(ACT_X_DEF)
#undef ACT_X_DEF
};
static const double lo[ACT_NSETTINGS] = {
#define ACT_X_LO(id, name, def, lo, hi, unit, desc) lo,
    ACTUATOR_SETTINGS(ACT_X_LO)
#undef ACT_X_LO
};
static const double hi[ACT_NSETTINGS] = {
#define ACT_X_HI(id, name, def, lo, hi, unit, desc) hi,
    ACTUATOR_SETTINGS(ACT_X_HI)
#undef ACT_X_HI
};
static const char *const names[ACT_NSETTINGS] = {
#define ACT_X_NAME(id, name, def, lo, hi, unit, desc) #name,
    ACTUATOR_SETTINGS(ACT_X_NAME)
#undef ACT_X_NAME
};
static const char *const units[ACT_NSETTINGS] = {
#define ACT_X_UNIT(id, name, def, lo, hi, unit, desc) unit,
    ACTUATOR_SETTINGS(ACT_X_UNIT)
#undef ACT_X_UNIT
};

void actuator_reset(actuator *a) {
  a->i_a = 0.0;
  a->omega_radps = 0.0;
  a->theta_rad = a->p[ACT_S_START] * a->p[ACT_S_POT_RANGE];
  a->time_s = 0.0;
}

void actuator_init(actuator *a) {
  for (int k = 0; k < ACT_NSETTINGS; ++k) a->p[k] = defaults[k];
  actuator_reset(a);
}

int actuator_set(actuator *a, int id, double value) {
  if (id < 0 || id >= ACT_NSETTINGS || !(value >= lo[id] && value <= hi[id])) return -1;
  a->p[id] = value;
  return 0;
}

double actuator_get(const actuator *a, int id) { return id >= 0 && id < ACT_NSETTINGS ? a->p[id] : NAN; }

/* One substep of length h. The constants c_i = h/L, c_den = 1 + h·R/L and c_w = h/J are
 * precomputed once per actuator_step by the caller, in the same operation order as the
 * equations below would evaluate them, so the results are bit for bit those of the
 * straightforward expressions. */
typedef struct {
  double v, h, c_i, c_den, c_w, K, ts, tc, b, n, tmax;
} substep_k;

static inline void substep(const substep_k *k, double *i_a, double *omega, double *theta) {
  /* Backward Euler in i: L/R may be shorter than the step. */
  const double i = (*i_a + k->c_i * (k->v - k->K * *omega)) / k->c_den;
  *i_a = i;
  const double tm = k->K * i;
  const double w0 = *omega;
  if (w0 == 0.0 && fabs(tm) <= k->ts) return; /* stuck */
  const double dir = w0 != 0.0 ? (w0 > 0 ? 1.0 : -1.0) : (tm > 0 ? 1.0 : -1.0);
  double w = w0 + k->c_w * (tm - k->b * w0 - k->tc * dir);
  /* Coulomb friction stops the shaft; it cannot drive it backwards. */
  if (w * dir < 0.0) w = 0.0;
  *omega = w;
  *theta += k->h * w / k->n;
  if (*theta < 0.0 || *theta > k->tmax) {
    *theta = *theta < 0.0 ? 0.0 : k->tmax;
    *omega = 0.0;
  }
}

static uint64_t bits_of(double x) {
  uint64_t u;
  memcpy(&u, &x, sizeof u);
  return u;
}

void actuator_step(actuator *a, uint16_t pwm_duty, int direction, int brake, double dt_s) {
  if (pwm_duty > 1023) pwm_duty = 1023;
  const double *p = a->p;
  const double v = brake ? 0.0 : (direction ? 1.0 : -1.0) * p[ACT_S_SUPPLY] * pwm_duty / 1023.0;
  const double hmax = p[ACT_S_SUBSTEP];
  const int n = dt_s > 0 ? (int)ceil(dt_s / hmax - 1e-9) : 0;
  const double h = n > 0 ? dt_s / n : 0.0;
  const double R = p[ACT_S_R], L = p[ACT_S_L], J = p[ACT_S_J];
  const substep_k k = {.v = v,
                       .h = h,
                       .c_i = h / L,
                       .c_den = 1.0 + h * R / L,
                       .c_w = h / J,
                       .K = p[ACT_S_KE],
                       .ts = p[ACT_S_TS],
                       .tc = p[ACT_S_TC],
                       .b = p[ACT_S_B],
                       .n = p[ACT_S_N],
                       .tmax = p[ACT_S_POT_RANGE]};
  double i = a->i_a, w = a->omega_radps, th = a->theta_rad;
  for (int s = 0; s < n; ++s) {
    const uint64_t i0 = bits_of(i), w0 = bits_of(w), th0 = bits_of(th);
    substep(&k, &i, &w, &th);
    /* A substep is a pure function of (i, ω, θ) for fixed inputs: once one leaves the
     * state bit for bit unchanged (braked and at rest, or stuck with the current
     * settled), every later one would too, so the rest of the period is skipped.
     * The result is exactly that of running them all. */
    if (bits_of(i) == i0 && bits_of(w) == w0 && bits_of(th) == th0) break;
  }
  a->i_a = i;
  a->omega_radps = w;
  a->theta_rad = th;
  a->time_s += dt_s > 0 ? dt_s : 0.0;
}

double actuator_position_frac(const actuator *a) { return a->theta_rad / a->p[ACT_S_POT_RANGE]; }

double actuator_pot_v(const actuator *a) { return a->p[ACT_S_VREF] * actuator_position_frac(a); }

uint16_t actuator_adc(const actuator *a, int bits) {
  double c = floor(actuator_position_frac(a) * 1024.0);
  if (c > 1023) c = 1023;
  if (c < 0) c = 0;
  const uint16_t c10 = (uint16_t)c;
  return bits == 8 ? (uint16_t)(c10 >> 2) : c10;
}

double actuator_pot_source_ohm(const actuator *a) {
  const double x = actuator_position_frac(a), r = a->p[ACT_S_POT_R];
  return r * x * (1.0 - x);
}

const char *actuator_setting_name(int id) { return id >= 0 && id < ACT_NSETTINGS ? names[id] : "?"; }
const char *actuator_setting_unit(int id) { return id >= 0 && id < ACT_NSETTINGS ? units[id] : "?"; }
double actuator_setting_default(int id) { return id >= 0 && id < ACT_NSETTINGS ? defaults[id] : NAN; }
