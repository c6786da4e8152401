/*
 * actuatorLoop.h — chapter VII's step-response bench: the firmware's PID (firmware.h)
 * driving the CVT actuator (actuator.h), stepped together once per control period,
 * exactly as tests/native/test_firmware.c runs it. Shared by the native tests, the
 * wasm module and the `npm run pid` CLI so all three report the same numbers.
 *
 * Each period: read the ADC, run one fw_step() on that reading, then hold the
 * LMD18200 pins it set on the actuator for FW_CONTROL_PERIOD_S.
 * Settled: the reading stays within ±2 % of the step |to − from| from then on; the
 * settling time is one period after the last reading outside that band (the loop
 * cannot know it is back inside before the next sample). Pure C, no globals.
 */
#ifndef EBIKE_ACTUATOR_LOOP_H
#define EBIKE_ACTUATOR_LOOP_H

#include "firmware.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  fw_gains gains;
  unsigned quirks;   /* FW_QUIRK_* */
  int adc_bits;      /* 8 or 10 */
  int from_adc;      /* actuator rests here at t = 0 (mid-count, so it reads exactly this) */
  int to_adc;        /* set point from t = 0 */
  double duration_s; /* test_firmware.c uses 30 s */
} loop_config;

/* All doubles so JavaScript can read it as one Float64Array. */
typedef struct {
  double settling_time_s;  /* = duration_s when it never settles */
  double overshoot_pct;    /* of |to − from|, past the set point in the step's direction; ≥ 0 */
  double rise_time_s;      /* 10 % → 90 % of the step; −1 when it never gets there */
  double final_adc;        /* reading at t = duration_s */
  double peak_adc;         /* furthest reading in the step's direction */
  double samples;          /* rows the run has (written or not) */
} loop_result;

/* Series columns, one row per control period at t = k·FW_CONTROL_PERIOD_S. */
#define LOOP_SERIES(X) X(time_s) X(setpoint_adc) X(adc) X(duty) X(direction) X(brake)
enum {
#define LOOP_X_ENUM(name) LOOP_COL_##name,
  LOOP_SERIES(LOOP_X_ENUM)
#undef LOOP_X_ENUM
  LOOP_NCOLS
};
enum { LOOP_RESULT_FIELDS = (int)(sizeof(loop_result) / sizeof(double)) };

/* Why a config is refused (loop_check), so a caller can name the bad option. */
enum { LOOP_OK = 0, LOOP_BAD_BITS = -1, LOOP_BAD_FROM = -2, LOOP_BAD_TO = -3, LOOP_BAD_DURATION = -4 };

int loop_check(const loop_config *c);
/* Runs the step. Writes min(rows, cap) rows of LOOP_NCOLS into series (may be NULL)
 * and *r. Returns the row count, or a LOOP_BAD_* code (nothing written). */
int loop_step_response(const loop_config *c, double *series, int cap, loop_result *r);
/* The same with scalar arguments, for callers that cannot build C structs (wasm);
 * result points at LOOP_RESULT_FIELDS doubles in loop_result's order. */
int loop_run(int kp, int ki_milli, int kd, int sum_e_max, unsigned quirks, int adc_bits, int from_adc, int to_adc,
             double duration_s, double *series, int cap, double *result);
int loop_rows_for(double duration_s);
int loop_ncols(void);
const char *loop_col_name(int col);
double loop_control_period_s(void);

#ifdef __cplusplus
}
#endif
#endif
