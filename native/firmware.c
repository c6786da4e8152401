/*
 * firmware.c — see firmware.h for the equations and firmware/README.md for the
 * choices where the thesis is silent.
 */
#include "firmware.h"

#include <string.h>

/* CCS C keeps a signed int16 product or sum in 16 bits. Done through uint16_t so
 * the wrap is defined C on every target, not gcc's implementation choice. */
static int16_t wrap16(int32_t v) {
  const uint16_t u = (uint16_t)(uint32_t)v;
  return u <= 0x7FFFu ? (int16_t)u : (int16_t)((int32_t)u - 65536);
}

static uint16_t clamp_duty(uint16_t value) {
  if (value < FW_PWM_MIN) return FW_PWM_MIN;
  if (value > FW_PWM_MAX) return FW_PWM_MAX;
  return value;
}

int fw_pid(fw_pid_state *s, const fw_gains *g, unsigned quirks, int16_t yref, int16_t y, fw_drive *drive) {
  const int16_t error = wrap16((int32_t)yref - (int32_t)y);
  /* C99 and CCS both truncate signed division toward zero: |error| < 16 adds nothing. */
  int16_t sum_e = wrap16((int32_t)s->sum_e + error / 16);
  const int16_t sum_max = g->sum_e_max, sum_min = wrap16(-(int32_t)g->sum_e_max);
  if (sum_e > sum_max) sum_e = sum_max;
  if (sum_e < sum_min) sum_e = sum_min;
  const int16_t p = wrap16((int32_t)error * g->kp);
  /* SumE·ki with ki a float, assigned to a signed int16: truncation toward zero. */
  const int16_t i = wrap16((int32_t)sum_e * g->ki_milli / 1000);
  const int16_t d = wrap16(((int32_t)error - s->errorold) * g->kd);
  const int16_t temp = wrap16((int32_t)p + d + i);

  int braked = 0;
  if (error == 0) {
    drive->direction = 0;
    drive->pwm_duty = FW_PWM_FULL;
    drive->brake = 1;
    braked = 1;
  }
  if (!braked || (quirks & FW_QUIRK_BRAKE_OVERRIDDEN)) {
    if (temp > 0) {
      drive->pwm_duty = clamp_duty((uint16_t)temp);
      drive->direction = 1;
      drive->brake = 0;
    } else if (temp < 0) {
      /* abs(−32768) stays −32768 in int16; as unsigned int16 it is 32768 → 900. */
      const uint16_t mag = (uint16_t)(temp == INT16_MIN ? 32768 : -temp);
      drive->pwm_duty = clamp_duty(mag);
      drive->direction = 0;
      drive->brake = 0;
    }
  }
  s->error = error;
  s->sum_e = sum_e;
  s->p_term = p;
  s->i_term = i;
  s->d_term = d;
  s->temp = temp;
  if (!(quirks & FW_QUIRK_ERROROLD_FROZEN)) s->errorold = error;
  return (quirks & FW_QUIRK_PID_CLEARS_RB6) ? 1 : 0;
}

/* ---- ADC ------------------------------------------------------------------ */

uint16_t fw_adc_from_mv(int32_t vin_mv, int32_t vref_mv, int bits) {
  if (vref_mv <= 0 || vin_mv <= 0) return 0;
  int64_t c10 = (int64_t)vin_mv * 1024 / vref_mv;
  if (c10 > 1023) c10 = 1023;
  return bits == 8 ? (uint16_t)(c10 >> 2) : (uint16_t)c10;
}

int32_t fw_adc_to_mv(uint16_t counts, int32_t vref_mv, int bits) {
  const int32_t full = bits == 8 ? 255 : 1023;
  if (counts > full) counts = (uint16_t)full;
  return (int32_t)((int64_t)counts * vref_mv / full);
}

uint16_t fw_adc10_to_8(uint16_t adc10) { return (uint16_t)((adc10 > 1023 ? 1023 : adc10) >> 2); }

uint16_t fw_adc8_to_bits(uint16_t adc8, int bits) {
  if (adc8 > 255) adc8 = 255;
  return bits == 10 ? (uint16_t)(adc8 * 4u) : adc8;
}

/* ---- Menu and relays -------------------------------------------------------- */

uint16_t fw_gear_setpoint_adc8(int gear) {
  if (gear < 1) gear = 1;
  if (gear > FW_NGEARS) gear = FW_NGEARS;
  return (uint16_t)(FW_GEAR_ADC8_FIRST + FW_GEAR_ADC8_STEP * (gear - 1));
}

uint8_t fw_relays_for_mode(int mode) {
  switch (mode) {
  case FW_MODE_POWER: return FW_RELAYS_POWER;
  case FW_MODE_REGEN: return FW_RELAYS_REGEN;
  default: return FW_RELAYS_OFF;
  }
}

const char *fw_mode_name(int mode) {
  static const char *const names[FW_NMODES] = {"OFF", "POWER", "REGEN"};
  return mode >= 0 && mode < FW_NMODES ? names[mode] : "?";
}

fw_config fw_default_config(void) {
  /* The final design of §7.1.4: 10-bit ADC, Kp = 20. */
  fw_config c = {.adc_bits = 10, .gains = {20, 0, 0, FW_SUME_MAX_DEFAULT}, .quirks = 0, .start_gear = 3};
  return c;
}

void fw_init(fw *f, const fw_config *cfg) {
  memset(f, 0, sizeof *f);
  f->cfg = *cfg;
  if (f->cfg.adc_bits != 8) f->cfg.adc_bits = 10;
  if (f->cfg.start_gear < 1 || f->cfg.start_gear > FW_NGEARS) f->cfg.start_gear = 3;
  f->screen = FW_SCREEN_MAIN;
  f->mode = FW_MODE_OFF;
  f->relays = FW_RELAYS_OFF;
  f->gear = f->cfg.start_gear;
  f->setpoint = fw_adc8_to_bits(fw_gear_setpoint_adc8(f->gear), f->cfg.adc_bits);
  /* Until the first PID call the LMD18200 is held braked. */
  f->drive.pwm_duty = FW_PWM_FULL;
  f->drive.brake = 1;
}

void fw_set_setpoint(fw *f, uint16_t setpoint) {
  const uint16_t full = f->cfg.adc_bits == 8 ? 255 : 1023;
  f->setpoint = setpoint > full ? full : setpoint;
}

/* The key map (figure 6.17 shows only "enter a mode on the keypad"; this is the
 * choice documented in firmware/README.md):
 *   main:  1 → gear screen, 2 → power mode, 3 → regeneration mode, 0 → relays off
 *   gear:  1–9 → that CVT position and back to main, * → back to main
 *   every other key is ignored on that screen. */
static void on_key(fw *f, char key) {
  if (f->screen == FW_SCREEN_MAIN) {
    switch (key) {
    case '1': f->screen = FW_SCREEN_GEAR; break;
    case '2': f->mode = FW_MODE_POWER; break;
    case '3': f->mode = FW_MODE_REGEN; break;
    case '0': f->mode = FW_MODE_OFF; break;
    default: break;
    }
  } else if (key >= '1' && key <= '9') {
    f->gear = key - '0';
    f->setpoint = fw_adc8_to_bits(fw_gear_setpoint_adc8(f->gear), f->cfg.adc_bits);
    f->screen = FW_SCREEN_MAIN;
  } else if (key == '*') {
    f->screen = FW_SCREEN_MAIN;
  }
}

static void update_relays(fw *f) {
  const uint8_t target = fw_relays_for_mode(f->mode);
  if (f->relays == target) {
    f->dead_ticks = 0;
  } else if (target == FW_RELAYS_OFF) {
    f->relays = FW_RELAYS_OFF;
    f->dead_ticks = 0;
  } else if (f->relays != FW_RELAYS_OFF) {
    /* Some relay is closed (the other group, or RB6 by the quirk): open all first. */
    f->relays = FW_RELAYS_OFF;
    f->dead_ticks = FW_RELAY_DEAD_TICKS;
  } else if (f->dead_ticks > 0) {
    --f->dead_ticks;
  }
  if (f->relays == FW_RELAYS_OFF && f->dead_ticks == 0) f->relays = target;
}

/* A tiny formatter: the firmware must not need stdio. */
typedef struct {
  char *s;
  int n;
} line;

static void put_s(line *l, const char *s) {
  while (*s && l->n < 16) l->s[l->n++] = *s++;
}

static void put_u(line *l, unsigned v, int width) {
  char d[6];
  int k = 0;
  do {
    d[k++] = (char)('0' + v % 10);
    v /= 10;
  } while (v && k < 5);
  for (int pad = width - k; pad > 0 && l->n < 16; --pad) l->s[l->n++] = ' ';
  while (k > 0 && l->n < 16) l->s[l->n++] = d[--k];
}

static void draw(const fw *f, fw_outputs *out) {
  for (int r = 0; r < 2; ++r) {
    memset(out->lcd[r], ' ', 16);
    out->lcd[r][16] = '\0';
  }
  line l0 = {out->lcd[0], 0}, l1 = {out->lcd[1], 0};
  if (f->screen == FW_SCREEN_MAIN) {
    put_s(&l0, "1Gear 2Pwr 3Reg");
    put_s(&l1, f->dead_ticks > 0 ? "WAIT" : fw_mode_name(f->mode));
    l1.n = 6;
    put_s(&l1, "G");
    put_u(&l1, (unsigned)f->gear, 1);
    put_s(&l1, " y");
    put_u(&l1, (unsigned)f->pid_y, 4);
  } else {
    put_s(&l0, "Gear 1-9 *:back");
    put_s(&l1, "Now G");
    put_u(&l1, (unsigned)f->gear, 1);
    put_s(&l1, " set");
    put_u(&l1, f->setpoint, 4);
  }
}

void fw_step(fw *f, const fw_inputs *in, fw_outputs *out) {
  if (in->key) on_key(f, in->key);
  update_relays(f);
  const uint16_t full = f->cfg.adc_bits == 8 ? 255 : 1023;
  const uint16_t y = in->adc_position > full ? full : in->adc_position;
  f->pid_y = y;
  if (fw_pid(&f->pid, &f->cfg.gains, f->cfg.quirks, (int16_t)f->setpoint, (int16_t)y, &f->drive))
    f->relays = (uint8_t)(f->relays & ~(1u << 6));
  ++f->ticks;
  out->drive = f->drive;
  out->portb = f->relays;
  draw(f, out);
}
