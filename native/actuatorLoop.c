/* actuatorLoop.c — see actuatorLoop.h. */
#include "actuatorLoop.h"

#include "actuator.h"

#include <math.h>
#include <stddef.h>

static const char *const col_names[] = {
#define LOOP_X_NAME(name) #name,
    LOOP_SERIES(LOOP_X_NAME)
#undef LOOP_X_NAME
};

int loop_rows_for(double duration_s) { return (int)(duration_s / FW_CONTROL_PERIOD_S); }
int loop_ncols(void) { return LOOP_NCOLS; }
const char *loop_col_name(int col) { return col >= 0 && col < LOOP_NCOLS ? col_names[col] : ""; }
double loop_control_period_s(void) { return FW_CONTROL_PERIOD_S; }

int loop_check(const loop_config *c) {
  if (c->adc_bits != 8 && c->adc_bits != 10) return LOOP_BAD_BITS;
  const int top = (1 << c->adc_bits) - 1;
  if (c->from_adc < 0 || c->from_adc > top) return LOOP_BAD_FROM;
  if (c->to_adc < 0 || c->to_adc > top) return LOOP_BAD_TO;
  /* An hour is 72 000 rows: far past any settling, and bounded for the caller's buffer. */
  if (!(c->duration_s >= FW_CONTROL_PERIOD_S && c->duration_s <= 3600.0)) return LOOP_BAD_DURATION;
  return LOOP_OK;
}

int loop_step_response(const loop_config *c, double *series, int cap, loop_result *r) {
  const int bad = loop_check(c);
  if (bad) return bad;
  actuator a;
  actuator_init(&a);
  const double full = c->adc_bits == 8 ? 256.0 : 1024.0;
  actuator_set(&a, ACT_S_START, (c->from_adc + 0.5) / full);
  actuator_reset(&a);
  fw_config fc = fw_default_config();
  fc.adc_bits = c->adc_bits;
  fc.gains = c->gains;
  fc.quirks = c->quirks;
  fw f;
  fw_init(&f, &fc);
  fw_set_setpoint(&f, (uint16_t)c->to_adc);

  const double from = c->from_adc, to = c->to_adc, span = to - from;
  const double sign = span < 0 ? -1.0 : 1.0;
  const double band = 0.02 * fabs(span);
  const double lo10 = from + 0.1 * span, hi90 = from + 0.9 * span;
  double last_out = 0.0, peak = from, t10 = -1.0, t90 = -1.0;
  const int n = loop_rows_for(c->duration_s);
  for (int k = 0; k < n; ++k) {
    const double t = k * FW_CONTROL_PERIOD_S;
    const uint16_t y = actuator_adc(&a, c->adc_bits);
    if (fabs((double)y - to) > band) last_out = (k + 1) * FW_CONTROL_PERIOD_S;
    if (sign * (y - peak) > 0) peak = y;
    if (span != 0) {
      if (t10 < 0 && sign * (y - lo10) >= 0) t10 = t;
      if (t90 < 0 && sign * (y - hi90) >= 0) t90 = t;
    }
    fw_outputs o;
    fw_step(&f, &(fw_inputs){y, 0}, &o);
    if (series && k < cap) {
      double *row = series + (size_t)k * LOOP_NCOLS;
      row[LOOP_COL_time_s] = t;
      row[LOOP_COL_setpoint_adc] = to;
      row[LOOP_COL_adc] = y;
      row[LOOP_COL_duty] = o.drive.pwm_duty;
      row[LOOP_COL_direction] = o.drive.direction;
      row[LOOP_COL_brake] = o.drive.brake;
    }
    actuator_step(&a, o.drive.pwm_duty, o.drive.direction, o.drive.brake, FW_CONTROL_PERIOD_S);
  }
  const double past = sign * (peak - to);
  r->settling_time_s = last_out;
  r->overshoot_pct = span != 0 && past > 0 ? 100.0 * past / fabs(span) : 0.0;
  r->rise_time_s = t10 >= 0 && t90 >= 0 ? t90 - t10 : -1.0;
  r->final_adc = actuator_adc(&a, c->adc_bits);
  r->peak_adc = peak;
  r->samples = n;
  return n;
}

int loop_run(int kp, int ki_milli, int kd, int sum_e_max, unsigned quirks, int adc_bits, int from_adc, int to_adc,
             double duration_s, double *series, int cap, double *result) {
  const loop_config c = {
      .gains = {(int16_t)kp, (int16_t)ki_milli, (int16_t)kd, (int16_t)sum_e_max},
      .quirks = quirks,
      .adc_bits = adc_bits,
      .from_adc = from_adc,
      .to_adc = to_adc,
      .duration_s = duration_s,
  };
  loop_result r;
  const int rows = loop_step_response(&c, series, cap, &r);
  if (rows >= 0 && result) {
    const double fields[LOOP_RESULT_FIELDS] = {r.settling_time_s, r.overshoot_pct, r.rise_time_s,
                                               r.final_adc,       r.peak_adc,      r.samples};
    for (int i = 0; i < LOOP_RESULT_FIELDS; ++i) result[i] = fields[i];
  }
  return rows;
}
