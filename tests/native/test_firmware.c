/*
 * C unit tests of native/firmware.c (the PIC16F877A logic of chapter VI and
 * Appendix C) and native/actuator.c, closed loop against chapter VII's step
 * responses. Prints "N passed, N failed" and exits non-zero on any failure.
 */
#include "actuator.h"
#include "firmware.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

static const fw_gains G_P1 = {1, 0, 0, FW_SUME_MAX_DEFAULT};

static fw_drive pid_once(fw_pid_state *s, fw_gains g, unsigned quirks, int yref, int y) {
  fw_drive d = {FW_PWM_FULL, 0, 1};
  fw_pid(s, &g, quirks, (int16_t)yref, (int16_t)y, &d);
  return d;
}

static void test_pid_brake_direction_clamps(void) {
  fw_pid_state s = {0};
  fw_drive d = pid_once(&s, G_P1, 0, 150, 150);
  CHECK(d.brake == 1 && d.direction == 0 && d.pwm_duty == 1023, "zero error brakes: %u %u %u", d.brake, d.direction,
        d.pwm_duty);
  memset(&s, 0, sizeof s);
  d = pid_once(&s, G_P1, 0, 151, 150);
  CHECK(d.brake == 0 && d.direction == 1 && d.pwm_duty == 40, "+1 error runs forward at the 40 floor: %u %u %u",
        d.brake, d.direction, d.pwm_duty);
  memset(&s, 0, sizeof s);
  d = pid_once(&s, G_P1, 0, 149, 150);
  CHECK(d.brake == 0 && d.direction == 0 && d.pwm_duty == 40, "−1 error runs backward at the 40 floor: %u %u %u",
        d.brake, d.direction, d.pwm_duty);
  memset(&s, 0, sizeof s);
  d = pid_once(&s, G_P1, 0, 800, 300);
  CHECK(d.direction == 1 && d.pwm_duty == 500, "inside the clamps the duty is temp itself: %u", d.pwm_duty);
  memset(&s, 0, sizeof s);
  d = pid_once(&s, (fw_gains){10, 0, 0, FW_SUME_MAX_DEFAULT}, 0, 1000, 0);
  CHECK(d.direction == 1 && d.pwm_duty == 900, "duty ceiling 900: %u", d.pwm_duty);
  memset(&s, 0, sizeof s);
  d = pid_once(&s, (fw_gains){10, 0, 0, FW_SUME_MAX_DEFAULT}, 0, 0, 1000);
  CHECK(d.direction == 0 && d.pwm_duty == 900, "duty ceiling 900 backwards: %u", d.pwm_duty);
  /* Direction change: the same instance, set point crossed. */
  memset(&s, 0, sizeof s);
  fw_drive dd = {0, 0, 0};
  fw_gains g = {20, 0, 0, FW_SUME_MAX_DEFAULT};
  fw_pid(&s, &g, 0, 150, 140, &dd);
  const int fwd = dd.direction;
  fw_pid(&s, &g, 0, 150, 152, &dd);
  CHECK(fwd == 1 && dd.direction == 0 && dd.brake == 0 && dd.pwm_duty == 40, "reverses past the set point: %u %u",
        dd.direction, dd.pwm_duty);
  /* No branch runs when temp = 0 with error ≠ 0: the pins keep their levels. */
  memset(&s, 0, sizeof s);
  fw_drive keep = {123, 1, 0};
  fw_pid(&s, &(fw_gains){0, 0, 0, FW_SUME_MAX_DEFAULT}, 0, 10, 5, &keep);
  CHECK(keep.pwm_duty == 123 && keep.direction == 1 && keep.brake == 0, "temp 0, error 5: pins untouched");
}

static void test_pid_integer_semantics(void) {
  fw_pid_state s = {0};
  fw_gains g = {0, 1000, 0, FW_SUME_MAX_DEFAULT};
  fw_drive d = {0, 0, 0};
  /* error/16 truncates toward zero, both signs. */
  fw_pid(&s, &g, 0, 15, 0, &d);
  CHECK(s.sum_e == 0, "15/16 adds 0, SumE %d", s.sum_e);
  fw_pid(&s, &g, 0, 0, 15, &d);
  CHECK(s.sum_e == 0, "−15/16 adds 0, SumE %d", s.sum_e);
  fw_pid(&s, &g, 0, 0, 33, &d);
  CHECK(s.sum_e == -2, "−33/16 adds −2, SumE %d", s.sum_e);
  fw_pid(&s, &g, 0, 47, 0, &d);
  CHECK(s.sum_e == 0, "47/16 adds 2, SumE %d", s.sum_e);
  /* SumE clamps. */
  g.sum_e_max = 100;
  for (int k = 0; k < 10; ++k) fw_pid(&s, &g, 0, 1023, 0, &d);
  CHECK(s.sum_e == 100, "SumE clamps at SumE_Max, %d", s.sum_e);
  for (int k = 0; k < 10; ++k) fw_pid(&s, &g, 0, 0, 1023, &d);
  CHECK(s.sum_e == -100, "SumE clamps at SumE_Min, %d", s.sum_e);
  /* ki in thousandths, product truncated toward zero. */
  fw_gains gi = {0, 10, 0, FW_SUME_MAX_DEFAULT};
  s = (fw_pid_state){.sum_e = 150 - 0};
  fw_pid(&s, &gi, 0, 1, 0, &d);
  CHECK(s.i_term == 1, "150·0.01 = 1.5 → 1, got %d", s.i_term);
  s = (fw_pid_state){.sum_e = -150};
  fw_pid(&s, &gi, 0, 0, 1, &d);
  CHECK(s.i_term == -1, "−150·0.01 = −1.5 → −1, got %d", s.i_term);
  /* 16-bit wrap at the extremes. kp = 40, error 1023: 40920 → −24616, the motor runs backwards. */
  memset(&s, 0, sizeof s);
  d = pid_once(&s, (fw_gains){40, 0, 0, FW_SUME_MAX_DEFAULT}, 0, 1023, 0);
  CHECK(s.p_term == -24616 && s.temp == -24616 && d.direction == 0 && d.pwm_duty == 900,
        "error·kp wraps: P %d temp %d dir %u", s.p_term, s.temp, d.direction);
  /* Kp = 32, Kd = 4 of figure 7.7 on a full 10-bit step: P + D = 36828 → −28708. */
  memset(&s, 0, sizeof s);
  d = pid_once(&s, (fw_gains){32, 2, 4, FW_SUME_MAX_DEFAULT}, 0, 1023, 0);
  CHECK(s.p_term == 32736 && s.d_term == 4092 && s.temp == -28708 && d.direction == 0,
        "P + D wraps: P %d D %d temp %d", s.p_term, s.d_term, s.temp);
  /* The same gains on the 8-bit scale never wrap. */
  memset(&s, 0, sizeof s);
  d = pid_once(&s, (fw_gains){32, 2, 4, FW_SUME_MAX_DEFAULT}, 0, 255, 0);
  CHECK(s.temp == 255 * 36 && d.direction == 1 && d.pwm_duty == 900, "8-bit full step: temp %d", s.temp);
  /* abs(−32768) stays negative in int16; as unsigned it is 32768, clamped to 900. */
  memset(&s, 0, sizeof s);
  d = pid_once(&s, (fw_gains){32, 0, 0, FW_SUME_MAX_DEFAULT}, 0, 0, 1024);
  CHECK(s.temp == -32768 && d.direction == 0 && d.pwm_duty == 900, "temp −32768: dir %u duty %u", d.direction,
        d.pwm_duty);
  /* With SumE_Max at the int16 limit the sum wraps before the clamp can act. */
  s = (fw_pid_state){.sum_e = 32760};
  fw_pid(&s, &(fw_gains){0, 0, 0, 32767}, 0, 1023, 0, &d);
  CHECK(s.sum_e == -32713, "SumE + 63 from 32760 wraps to −32713, got %d", s.sum_e);
  s = (fw_pid_state){.sum_e = 31990};
  fw_pid(&s, &(fw_gains){0, 0, 0, FW_SUME_MAX_DEFAULT}, 0, 1023, 0, &d);
  CHECK(s.sum_e == 32000, "the default limit clamps before any wrap, got %d", s.sum_e);
  /* Derivative on the change of error, errorold updated. */
  memset(&s, 0, sizeof s);
  fw_gains gd = {0, 0, 10, FW_SUME_MAX_DEFAULT};
  fw_pid(&s, &gd, 0, 50, 0, &d);
  fw_pid(&s, &gd, 0, 50, 3, &d);
  CHECK(s.d_term == -30 && s.errorold == 47, "D = kd·(error − errorold): %d", s.d_term);
}

static void test_pid_quirks(void) {
  fw_pid_state s = {0};
  fw_drive d = {0, 0, 0};
  fw_gains gd = {0, 0, 10, FW_SUME_MAX_DEFAULT};
  fw_pid(&s, &gd, FW_QUIRK_ERROROLD_FROZEN, 50, 0, &d);
  fw_pid(&s, &gd, FW_QUIRK_ERROROLD_FROZEN, 50, 3, &d);
  CHECK(s.d_term == 470 && s.errorold == 0, "frozen errorold: D = kd·error, %d", s.d_term);
  /* An I term left over at zero error: the listing without else drives on. */
  fw_gains gi = {0, 1000, 0, FW_SUME_MAX_DEFAULT};
  s = (fw_pid_state){.sum_e = 5};
  d = pid_once(&s, gi, 0, 80, 80);
  CHECK(d.brake == 1 && d.pwm_duty == 1023, "intended: brake at zero error despite I = %d", s.i_term);
  s = (fw_pid_state){.sum_e = 5};
  d = pid_once(&s, gi, FW_QUIRK_BRAKE_OVERRIDDEN, 80, 80);
  CHECK(d.brake == 0 && d.direction == 1 && d.pwm_duty == 40, "literal: I = 5 overrides the brake");
  fw_config c = fw_default_config();
  c.quirks = FW_QUIRK_PID_CLEARS_RB6;
  fw f;
  fw_init(&f, &c);
  fw_outputs o;
  fw_step(&f, &(fw_inputs){0, 0}, &o);
  CHECK(o.portb == (FW_RELAYS_OFF & ~0x40u), "literal: PID switches RB6 on, PORTB %02X", o.portb);
}

static void test_adc(void) {
  CHECK(fw_adc_from_mv(2889, 4913, 8) == 150, "2.889 V → 150 (8-bit), %u", fw_adc_from_mv(2889, 4913, 8));
  CHECK(fw_adc_from_mv(1920, 4913, 8) == 100, "1.920 V → 100 (8-bit), %u", fw_adc_from_mv(1920, 4913, 8));
  CHECK(fw_adc_from_mv(2889, 4913, 10) == 602, "2.889 V → 602 (10-bit), %u", fw_adc_from_mv(2889, 4913, 10));
  CHECK(fw_adc_from_mv(6000, 5000, 10) == 1023 && fw_adc_from_mv(6000, 5000, 8) == 255, "over range saturates");
  CHECK(fw_adc_from_mv(-10, 5000, 10) == 0, "below ground reads 0");
  CHECK(fw_adc_to_mv(1, 5000, 8) == 19 && fw_adc_to_mv(1, 5000, 10) == 4, "(6.11): 19.6 mV and 4.9 mV steps");
  CHECK(fw_adc_to_mv(255, 5000, 8) == 5000 && fw_adc_to_mv(1023, 5000, 10) == 5000, "full scale is Vref");
  CHECK(fw_adc_to_mv(150, 4913, 8) == 2890, "150 → 2.890 V, %d", fw_adc_to_mv(150, 4913, 8));
  int mono = 1;
  for (uint16_t c = 0; c < 1024; ++c) mono &= fw_adc10_to_8(c) == c / 4;
  CHECK(mono && fw_adc10_to_8(4000) == 255, "8-bit is the upper 8 bits of the 10-bit result");
  CHECK(fw_adc8_to_bits(150, 10) == 600 && fw_adc8_to_bits(150, 8) == 150, "set point scaling");
  actuator a;
  actuator_init(&a);
  CHECK(actuator_adc(&a, 8) == 100, "actuator starts at 100 counts, %u", actuator_adc(&a, 8));
  const uint16_t via_mv = fw_adc_from_mv((int32_t)floor(actuator_pot_v(&a) * 1000.0), 4913, 10);
  CHECK(abs((int)via_mv - (int)actuator_adc(&a, 10)) <= 1, "actuator ADC agrees with the PIC transfer");
}

/* ---- Menu ----------------------------------------------------------------- */

typedef struct {
  int screen;
  char key;
  int next_screen;
  int next_mode; /* −1: unchanged */
  int next_gear; /* −1: unchanged */
} menu_row;

static const char KEYS[] = {0, '0', '1', '2', '3', '4', '5', '6', '7', '8', '9', '*', '#'};

static const menu_row MENU[] = {
    {FW_SCREEN_MAIN, 0, FW_SCREEN_MAIN, -1, -1},
    {FW_SCREEN_MAIN, '0', FW_SCREEN_MAIN, FW_MODE_OFF, -1},
    {FW_SCREEN_MAIN, '1', FW_SCREEN_GEAR, -1, -1},
    {FW_SCREEN_MAIN, '2', FW_SCREEN_MAIN, FW_MODE_POWER, -1},
    {FW_SCREEN_MAIN, '3', FW_SCREEN_MAIN, FW_MODE_REGEN, -1},
    {FW_SCREEN_MAIN, '4', FW_SCREEN_MAIN, -1, -1},
    {FW_SCREEN_MAIN, '5', FW_SCREEN_MAIN, -1, -1},
    {FW_SCREEN_MAIN, '6', FW_SCREEN_MAIN, -1, -1},
    {FW_SCREEN_MAIN, '7', FW_SCREEN_MAIN, -1, -1},
    {FW_SCREEN_MAIN, '8', FW_SCREEN_MAIN, -1, -1},
    {FW_SCREEN_MAIN, '9', FW_SCREEN_MAIN, -1, -1},
    {FW_SCREEN_MAIN, '*', FW_SCREEN_MAIN, -1, -1},
    {FW_SCREEN_MAIN, '#', FW_SCREEN_MAIN, -1, -1},
    {FW_SCREEN_GEAR, 0, FW_SCREEN_GEAR, -1, -1},
    {FW_SCREEN_GEAR, '0', FW_SCREEN_GEAR, -1, -1},
    {FW_SCREEN_GEAR, '1', FW_SCREEN_MAIN, -1, 1},
    {FW_SCREEN_GEAR, '2', FW_SCREEN_MAIN, -1, 2},
    {FW_SCREEN_GEAR, '3', FW_SCREEN_MAIN, -1, 3},
    {FW_SCREEN_GEAR, '4', FW_SCREEN_MAIN, -1, 4},
    {FW_SCREEN_GEAR, '5', FW_SCREEN_MAIN, -1, 5},
    {FW_SCREEN_GEAR, '6', FW_SCREEN_MAIN, -1, 6},
    {FW_SCREEN_GEAR, '7', FW_SCREEN_MAIN, -1, 7},
    {FW_SCREEN_GEAR, '8', FW_SCREEN_MAIN, -1, 8},
    {FW_SCREEN_GEAR, '9', FW_SCREEN_MAIN, -1, 9},
    {FW_SCREEN_GEAR, '*', FW_SCREEN_MAIN, -1, -1},
    {FW_SCREEN_GEAR, '#', FW_SCREEN_GEAR, -1, -1},
};

/* A firmware instance brought to (screen, mode) through keys only. */
static void bring_to(fw *f, int screen, int mode, int adc_bits) {
  fw_config c = fw_default_config();
  c.adc_bits = adc_bits;
  fw_init(f, &c);
  fw_outputs o;
  const char mode_key = mode == FW_MODE_POWER ? '2' : mode == FW_MODE_REGEN ? '3' : '0';
  fw_step(f, &(fw_inputs){0, mode_key}, &o);
  for (int k = 0; k < FW_RELAY_DEAD_TICKS + 2; ++k) fw_step(f, &(fw_inputs){0, 0}, &o);
  if (screen == FW_SCREEN_GEAR) fw_step(f, &(fw_inputs){0, '1'}, &o);
}

static void test_menu_table(void) {
  const int nrows = (int)(sizeof MENU / sizeof MENU[0]);
  CHECK(nrows == 2 * (int)sizeof KEYS, "the table covers every key on both screens");
  for (int bits = 8; bits <= 10; bits += 2) {
    for (int mode = 0; mode < FW_NMODES; ++mode) {
      for (int r = 0; r < nrows; ++r) {
        const menu_row *m = &MENU[r];
        fw f;
        bring_to(&f, m->screen, mode, bits);
        CHECK(f.screen == m->screen && f.mode == mode && f.gear == 3, "setup row %d", r);
        fw_outputs o;
        fw_step(&f, &(fw_inputs){0, m->key}, &o);
        const int want_mode = m->next_mode < 0 ? mode : m->next_mode;
        const int want_gear = m->next_gear < 0 ? 3 : m->next_gear;
        const uint16_t want_sp = fw_adc8_to_bits(fw_gear_setpoint_adc8(want_gear), bits);
        CHECK(f.screen == m->next_screen && f.mode == want_mode && f.gear == want_gear && f.setpoint == want_sp,
              "screen %d mode %d key '%c' (%d bits): screen %d mode %d gear %d set point %u", m->screen, mode,
              m->key ? m->key : '-', bits, f.screen, f.mode, f.gear, f.setpoint);
      }
    }
  }
  /* Gear positions run low to high and stay on the pot. */
  int rising = 1;
  for (int g = 2; g <= FW_NGEARS; ++g) rising &= fw_gear_setpoint_adc8(g) > fw_gear_setpoint_adc8(g - 1);
  CHECK(rising && fw_gear_setpoint_adc8(1) == 50 && fw_gear_setpoint_adc8(3) == 100 && fw_gear_setpoint_adc8(5) == 150 &&
            fw_gear_setpoint_adc8(9) <= 255 && fw_gear_setpoint_adc8(0) == 50 && fw_gear_setpoint_adc8(99) == 250,
        "gear table");
}

static void test_lcd(void) {
  fw f;
  fw_outputs o;
  bring_to(&f, FW_SCREEN_MAIN, FW_MODE_POWER, 8);
  fw_step(&f, &(fw_inputs){100, 0}, &o);
  CHECK(strcmp(o.lcd[0], "1Gear 2Pwr 3Reg ") == 0, "main line 1 '%s'", o.lcd[0]);
  CHECK(strcmp(o.lcd[1], "POWER G3 y 100  ") == 0, "main line 2 '%s'", o.lcd[1]);
  fw_step(&f, &(fw_inputs){100, '1'}, &o);
  CHECK(strcmp(o.lcd[0], "Gear 1-9 *:back ") == 0, "gear line 1 '%s'", o.lcd[0]);
  CHECK(strcmp(o.lcd[1], "Now G3 set 100  ") == 0, "gear line 2 '%s'", o.lcd[1]);
  fw_step(&f, &(fw_inputs){100, '3'}, &o);
  fw_step(&f, &(fw_inputs){100, '3'}, &o);
  CHECK(strcmp(o.lcd[1], "WAIT  G3 y 100  ") == 0, "relay dead time shown '%s'", o.lcd[1]);
  bring_to(&f, FW_SCREEN_MAIN, FW_MODE_OFF, 10);
  fw_step(&f, &(fw_inputs){1023, 0}, &o);
  CHECK(strcmp(o.lcd[1], "OFF   G3 y1023  ") == 0 && strlen(o.lcd[0]) == 16, "10-bit line 2 '%s'", o.lcd[1]);
}

/* ---- Relays --------------------------------------------------------------- */

static int power_closed(uint8_t pb) { return (pb & 0x1Cu) != 0x1Cu; }
static int regen_closed(uint8_t pb) { return (pb & 0xE0u) != 0xE0u; }

static void test_relays(void) {
  CHECK(fw_relays_for_mode(FW_MODE_OFF) == 0xFF && fw_relays_for_mode(FW_MODE_POWER) == 0xE3 &&
            fw_relays_for_mode(FW_MODE_REGEN) == 0x1F,
        "patterns: off FF, power E3 (RB2–RB4 low), regen 1F (RB5–RB7 low)");
  for (int mode = 0; mode < FW_NMODES; ++mode) {
    fw f;
    bring_to(&f, FW_SCREEN_MAIN, mode, 10);
    fw_outputs o;
    fw_step(&f, &(fw_inputs){0, 0}, &o);
    CHECK(o.portb == fw_relays_for_mode(mode) && (o.portb & 0x03u) == 0x03u, "mode %s PORTB %02X", fw_mode_name(mode),
          o.portb);
  }
  /* From off a group closes at once; power ↔ regen passes through all-open. */
  fw f;
  fw_outputs o;
  fw_config c = fw_default_config();
  fw_init(&f, &c);
  fw_step(&f, &(fw_inputs){0, '2'}, &o);
  CHECK(o.portb == FW_RELAYS_POWER, "off → power at once");
  fw_step(&f, &(fw_inputs){0, '3'}, &o);
  int open_ticks = 0;
  while (o.portb == FW_RELAYS_OFF && open_ticks < 100) {
    ++open_ticks;
    fw_step(&f, &(fw_inputs){0, 0}, &o);
  }
  CHECK(open_ticks == FW_RELAY_DEAD_TICKS && o.portb == FW_RELAYS_REGEN, "power → regen opens for %d passes",
        open_ticks);
  fw_step(&f, &(fw_inputs){0, '0'}, &o);
  CHECK(o.portb == FW_RELAYS_OFF, "any → off at once");
  /* A scripted key storm: the two groups are never closed together. */
  const char storm[] = "2323103232*#2933001232";
  int overlap = 0;
  for (int rep = 0; rep < 20; ++rep)
    for (const char *k = storm; *k; ++k)
      for (int t = 0; t < rep % 7; ++t) {
        fw_step(&f, &(fw_inputs){0, t == 0 ? *k : 0}, &o);
        overlap |= power_closed(o.portb) && regen_closed(o.portb);
      }
  CHECK(!overlap, "no pass closes both relay groups");
}

static void test_independent(void) {
  fw a, b;
  fw_config c = fw_default_config();
  fw_init(&a, &c);
  fw_init(&b, &c);
  fw_outputs oa, ob;
  fw_step(&a, &(fw_inputs){300, '1'}, &oa);
  fw_step(&a, &(fw_inputs){300, '7'}, &oa);
  fw_step(&b, &(fw_inputs){300, 0}, &ob);
  CHECK(a.gear == 7 && b.gear == 3 && a.setpoint != b.setpoint, "instances do not share state");
}

/* ---- Actuator --------------------------------------------------------------- */

static void test_actuator(void) {
  actuator a;
  actuator_init(&a);
  actuator_set(&a, ACT_S_START, 0.1);
  actuator_reset(&a);
  for (int k = 0; k < 300; ++k) actuator_step(&a, 512, 1, 0, 0.01);
  const double v = 24.0 * 512 / 1023.0, K = actuator_get(&a, ACT_S_KE);
  const double w_ss = (v - actuator_get(&a, ACT_S_R) * actuator_get(&a, ACT_S_TC) / K) / K;
  CHECK(fabs(a.omega_radps - w_ss) < 1e-5 * w_ss, "steady speed (V − R·Tc/K)/K: %g vs %g", a.omega_radps, w_ss);
  const double th = a.theta_rad;
  for (int k = 0; k < 100; ++k) actuator_step(&a, 1023, 0, 1, 0.01);
  CHECK(a.omega_radps == 0.0 && a.theta_rad > th, "the brake stops it, coasting forward first");
  const double held = a.theta_rad;
  actuator_step(&a, 1, 1, 0, 1.0);
  CHECK(a.theta_rad == held, "stiction holds it below the breakaway voltage");
  for (int k = 0; k < 2000; ++k) actuator_step(&a, 900, 0, 0, 0.01);
  CHECK(a.theta_rad == 0.0 && actuator_adc(&a, 10) == 0, "end stop at 0");
  for (int k = 0; k < 2000; ++k) actuator_step(&a, 900, 1, 0, 0.01);
  CHECK(actuator_adc(&a, 10) == 1023 && actuator_adc(&a, 8) == 255, "end stop at full scale");
  CHECK(actuator_set(&a, ACT_S_R, -1.0) == -1 && actuator_set(&a, 99, 1.0) == -1 && actuator_get(&a, ACT_S_R) == 6.0,
        "out-of-range settings are refused");
  actuator_set(&a, ACT_S_START, 0.5);
  actuator_reset(&a);
  CHECK(fabs(actuator_pot_source_ohm(&a) - 1250.0) < 1e-9, "mid-travel source impedance 1.25 kΩ");
  CHECK(strcmp(actuator_setting_name(ACT_S_N), "gear_ratio") == 0 && strcmp(actuator_setting_unit(ACT_S_J), "kg·m²") == 0,
        "setting table");
}

/* ---- Chapter VII step responses ---------------------------------------------- */

typedef struct {
  const char *name;
  fw_gains g;
  double thesis_s; /* settling time read in §7.1 */
} step_case;

/* Set point 100 → 150 on the 8-bit ADC. Settled: within ±2 % of the 50-count step
 * (±1 count) from then on. "Open loop" is the same code with no gain (kp = 1):
 * the duty is the error itself, held at the 40 floor. */
static void step_response(fw_gains g, int bits, uint16_t from, uint16_t to, double *ts, double *os) {
  actuator a;
  actuator_init(&a);
  const double full = bits == 8 ? 256.0 : 1024.0;
  actuator_set(&a, ACT_S_START, (from + 0.5) / full);
  actuator_reset(&a);
  fw_config c = fw_default_config();
  c.adc_bits = bits;
  c.gains = g;
  fw f;
  fw_init(&f, &c);
  fw_set_setpoint(&f, to);
  const double band = 0.02 * fabs((double)to - from);
  double last_out = 0.0, peak = from;
  const int n = (int)(30.0 / FW_CONTROL_PERIOD_S);
  for (int k = 0; k < n; ++k) {
    fw_outputs o;
    const uint16_t y = actuator_adc(&a, bits);
    if (fabs((double)y - to) > band) last_out = (k + 1) * FW_CONTROL_PERIOD_S;
    if (y > peak) peak = y;
    fw_step(&f, &(fw_inputs){y, 0}, &o);
    actuator_step(&a, o.drive.pwm_duty, o.drive.direction, o.drive.brake, FW_CONTROL_PERIOD_S);
  }
  *ts = last_out;
  *os = peak - to;
}

static void test_step_responses(void) {
  const step_case cases[] = {
      {"open loop (kp 1)", G_P1, 10.0},
      {"Kp 10", {10, 0, 0, FW_SUME_MAX_DEFAULT}, 2.4},
      {"Kp 20 Ki 0.01", {20, 10, 0, FW_SUME_MAX_DEFAULT}, 1.56},
      {"Kp 20 Ki 0.001 Kd 10", {20, 1, 10, FW_SUME_MAX_DEFAULT}, 1.9},
      {"Kp 32 Ki 0.002 Kd 4", {32, 2, 4, FW_SUME_MAX_DEFAULT}, 1.21},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
    double ts, os;
    step_response(cases[k].g, 8, 100, 150, &ts, &os);
    printf("  step 100→150 %-22s settles %.2f s (thesis %.2f s, %+.0f %%), overshoot %.0f counts\n", cases[k].name, ts,
           cases[k].thesis_s, 100.0 * (ts / cases[k].thesis_s - 1.0), os);
    CHECK(fabs(ts / cases[k].thesis_s - 1.0) <= 0.20, "%s: %.2f s vs %.2f s", cases[k].name, ts, cases[k].thesis_s);
    CHECK(os <= 10.0, "%s: overshoot %.0f counts", cases[k].name, os);
  }
  /* §7.1.4: Kp = 20 on the 10-bit ADC settles too (no figure to match: 600/800 in the
   * thesis do not match its own voltages). */
  double ts, os;
  step_response((fw_gains){20, 0, 0, FW_SUME_MAX_DEFAULT}, 10, 400, 600, &ts, &os);
  printf("  step 400→600 (10-bit) Kp 20          settles %.2f s, overshoot %.0f counts\n", ts, os);
  CHECK(ts > 0.0 && ts < 5.0, "10-bit Kp 20 settles in %.2f s", ts);
}

int main(void) {
  test_pid_brake_direction_clamps();
  test_pid_integer_semantics();
  test_pid_quirks();
  test_adc();
  test_menu_table();
  test_lcd();
  test_relays();
  test_independent();
  test_actuator();
  test_step_responses();
  return check_summary("native firmware");
}
