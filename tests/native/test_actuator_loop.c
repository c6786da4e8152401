/*
 * native/actuatorLoop.c against tests/native/test_firmware.c's closed loop: the
 * same chapter VII settling times (within 20 % of §7.1) and the config refusals.
 */
#include "actuatorLoop.h"

#include "actuator.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

/* test_firmware.c's step_response, copied verbatim in effect: the reference the
 * library must reproduce exactly (it is static there, so it cannot be linked). */
static double reference_settling_s(fw_gains g) {
  actuator a;
  actuator_init(&a);
  actuator_set(&a, ACT_S_START, (100 + 0.5) / 256.0);
  actuator_reset(&a);
  fw_config c = fw_default_config();
  c.adc_bits = 8;
  c.gains = g;
  fw f;
  fw_init(&f, &c);
  fw_set_setpoint(&f, 150);
  double last_out = 0.0;
  for (int k = 0; k < (int)(30.0 / FW_CONTROL_PERIOD_S); ++k) {
    fw_outputs o;
    const uint16_t y = actuator_adc(&a, 8);
    if (fabs((double)y - 150) > 1.0) last_out = (k + 1) * FW_CONTROL_PERIOD_S;
    fw_step(&f, &(fw_inputs){y, 0}, &o);
    actuator_step(&a, o.drive.pwm_duty, o.drive.direction, o.drive.brake, FW_CONTROL_PERIOD_S);
  }
  return last_out;
}

static loop_config step_100_150(fw_gains g) {
  return (loop_config){.gains = g, .adc_bits = 8, .from_adc = 100, .to_adc = 150, .duration_s = 30.0};
}

static void test_thesis_steps(void) {
  const struct {
    const char *name;
    fw_gains g;
    double thesis_s;
  } cases[] = {
      {"open loop (kp 1)", {1, 0, 0, FW_SUME_MAX_DEFAULT}, 10.0},
      {"Kp 10", {10, 0, 0, FW_SUME_MAX_DEFAULT}, 2.4},
      {"Kp 20 Ki 0.01", {20, 10, 0, FW_SUME_MAX_DEFAULT}, 1.56},
      {"Kp 20 Ki 0.001 Kd 10", {20, 1, 10, FW_SUME_MAX_DEFAULT}, 1.9},
      {"Kp 32 Ki 0.002 Kd 4", {32, 2, 4, FW_SUME_MAX_DEFAULT}, 1.21},
  };
  static double series[600 * LOOP_NCOLS];
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    const loop_config c = step_100_150(cases[k].g);
    loop_result r;
    const int rows = loop_step_response(&c, series, 600, &r);
    printf("  loop 100→150 %-22s settles %.2f s, rise %.2f s, overshoot %.1f %%\n", cases[k].name, r.settling_time_s,
           r.rise_time_s, r.overshoot_pct);
    CHECK(rows == 600, "%s: %d rows", cases[k].name, rows);
    CHECK(r.settling_time_s == reference_settling_s(cases[k].g), "%s: %.2f s, test_firmware.c's loop %.2f s",
          cases[k].name, r.settling_time_s, reference_settling_s(cases[k].g));
    CHECK(fabs(r.settling_time_s / cases[k].thesis_s - 1.0) <= 0.20, "%s: %.2f s vs %.2f s", cases[k].name,
          r.settling_time_s, cases[k].thesis_s);
    CHECK(r.overshoot_pct <= 20.0, "%s: overshoot %.1f %%", cases[k].name, r.overshoot_pct);
    CHECK(series[LOOP_COL_adc] == 100 && series[LOOP_COL_setpoint_adc] == 150 && series[LOOP_COL_time_s] == 0,
          "%s: first row starts at 100 counts", cases[k].name);
    /* No series buffer: the metrics alone must come out the same. */
    loop_result bare;
    loop_step_response(&c, NULL, 0, &bare);
    CHECK(memcmp(&bare, &r, sizeof r) == 0, "%s: series buffer does not change the result", cases[k].name);
  }
}

static void test_flat_entry_and_refusals(void) {
  double res[LOOP_RESULT_FIELDS];
  const int rows = loop_run(32, 2, 4, FW_SUME_MAX_DEFAULT, 0, 8, 100, 150, 30.0, NULL, 0, res);
  loop_result r;
  const loop_config c = step_100_150((fw_gains){32, 2, 4, FW_SUME_MAX_DEFAULT});
  loop_step_response(&c, NULL, 0, &r);
  CHECK(rows == 600 && res[0] == r.settling_time_s && res[3] == r.final_adc, "loop_run = loop_step_response");
  loop_config bad = c;
  bad.adc_bits = 9;
  CHECK(loop_step_response(&bad, NULL, 0, &r) == LOOP_BAD_BITS, "9 bits refused");
  bad = c;
  bad.from_adc = 256;
  CHECK(loop_step_response(&bad, NULL, 0, &r) == LOOP_BAD_FROM, "from 256 on 8 bits refused");
  bad = c;
  bad.adc_bits = 10;
  bad.to_adc = 1024;
  CHECK(loop_step_response(&bad, NULL, 0, &r) == LOOP_BAD_TO, "to 1024 on 10 bits refused");
  bad = c;
  bad.duration_s = 0.0;
  CHECK(loop_step_response(&bad, NULL, 0, &r) == LOOP_BAD_DURATION, "zero duration refused");
  CHECK(strcmp(loop_col_name(LOOP_COL_brake), "brake") == 0 && loop_ncols() == 6, "series columns");
}

int main(void) {
  test_thesis_steps();
  test_flat_entry_and_refusals();
  return check_summary("native actuator loop");
}
