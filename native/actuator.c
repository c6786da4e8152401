/* actuator.c — see actuator.h for the equations. */
#include "actuator.h"

#include <math.h>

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

static void substep(actuator *a, double v, double h) {
  const double *p = a->p;
  const double R = p[ACT_S_R], L = p[ACT_S_L], K = p[ACT_S_KE], J = p[ACT_S_J];
  /* Backward Euler in i: L/R may be shorter than the step. */
  a->i_a = (a->i_a + h / L * (v - K * a->omega_radps)) / (1.0 + h * R / L);
  const double tm = K * a->i_a;
  const double w0 = a->omega_radps;
  if (w0 == 0.0 && fabs(tm) <= p[ACT_S_TS]) return; /* stuck */
  const double dir = w0 != 0.0 ? (w0 > 0 ? 1.0 : -1.0) : (tm > 0 ? 1.0 : -1.0);
  double w = w0 + h / J * (tm - p[ACT_S_B] * w0 - p[ACT_S_TC] * dir);
  /* Coulomb friction stops the shaft; it cannot drive it backwards. */
  if (w * dir < 0.0) w = 0.0;
  a->omega_radps = w;
  const double tmax = p[ACT_S_POT_RANGE];
  a->theta_rad += h * w / p[ACT_S_N];
  if (a->theta_rad < 0.0 || a->theta_rad > tmax) {
    a->theta_rad = a->theta_rad < 0.0 ? 0.0 : tmax;
    a->omega_radps = 0.0;
  }
}

void actuator_step(actuator *a, uint16_t pwm_duty, int direction, int brake, double dt_s) {
  if (pwm_duty > 1023) pwm_duty = 1023;
  const double v = brake ? 0.0 : (direction ? 1.0 : -1.0) * a->p[ACT_S_SUPPLY] * pwm_duty / 1023.0;
  const double hmax = a->p[ACT_S_SUBSTEP];
  const int n = dt_s > 0 ? (int)ceil(dt_s / hmax - 1e-9) : 0;
  for (int k = 0; k < n; ++k) substep(a, v, dt_s / n);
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
