/*
 * firmware.h — the PIC16F877A firmware of Kalolia (2012), chapter VI, as portable C.
 *
 * One call of fw_step() is one pass of the main loop of figure 6.17: read the
 * keypad and the position ADC, run the menu, set the relays, run the PID of
 * Appendix C, and redraw the 16×2 LCD. The board is reached only through the
 * fw_inputs/fw_outputs structs (the HAL); firmware/README.md maps them onto pins.
 *
 * PID of Appendix C, in the PIC's integer types (CCS C: arithmetic in the
 * widest operand's type, no promotion to 32 bits, so every term wraps at 16 bits):
 *   error  = (int16)yref − (int16)y
 *   SumE   = clamp(SumE + error/16, SumE_Min, SumE_Max)     (/ truncates toward 0)
 *   P = wrap16(error·kp)   I = trunc(SumE·ki)   D = wrap16((error − errorold)·kd)
 *   temp   = wrap16(P + D + I)
 *   error = 0  → direction low, PWM 1023, brake high   (LMD18200 brake: short the motor)
 *   temp  > 0  → direction high, brake low, duty = clamp((uint16)temp, 40, 900)
 *   temp  < 0  → direction low,  brake low, duty = clamp((uint16)abs(temp), 40, 900)
 *   temp  = 0 with error ≠ 0 → pins keep their last state (no branch of App. C runs)
 * Gains: kp and kd are integers as in Appendix C; ki is fractional in the thesis
 * (0.01, 0.002, 0.001), held here as thousandths (ki_milli) and applied as the exact
 * product truncated toward zero, which is what assigning a float product to a
 * signed int16 does in CCS C (see firmware/README.md).
 *
 * Pure C: no I/O, no globals that change. Every fw instance is independent.
 */
#ifndef EBIKE_FIRMWARE_H
#define EBIKE_FIRMWARE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* PWM duty is CCPR2L:CCP2CON<5:4>, 10 bits. */
enum { FW_PWM_FULL = 1023, FW_PWM_MIN = 40, FW_PWM_MAX = 900 };

/* Appendix C never gives SumE_Max/Min. ±32000 keeps SumE + error/16 (|error/16| ≤ 63
 * for a 10-bit ADC) inside int16 before the clamp; a wider limit is allowed so
 * the wrap of the original types can still be reproduced. */
enum { FW_SUME_MAX_DEFAULT = 32000 };

/* Departures of the printed Appendix C from its evident intent. Off by default;
 * each one reproduces the listing literally when set. */
enum {
  /* errorold is never assigned in the listing: D acts as a second P term. */
  FW_QUIRK_ERROROLD_FROZEN = 1u << 0,
  /* No else between the brake and the temp branches: with a nonzero I term the
   * drive branch overrides the brake in the same call. */
  FW_QUIRK_BRAKE_OVERRIDDEN = 1u << 1,
  /* The listing ends with output_low(PIN_B6): every PID call switches relay RB6 on. */
  FW_QUIRK_PID_CLEARS_RB6 = 1u << 2
};

/* One fw_step() is one pass of figure 6.17's loop. 50 ms is a fitted choice: the
 * thesis gives no loop rate, and a pass that scans the keypad, converts, redraws
 * the LCD through CCS's lcd_putc and logs the sample over RS-232 for chapter VII's
 * plots takes tens of ms; at 50 ms the derivative term (error − errorold per pass)
 * has the effect on settling that figures 7.6 and 7.7 show. */
#define FW_CONTROL_PERIOD_S 0.05

/* Gain sets of chapter VII, plus "no gain" (kp = 1) for figure 7.1's open loop. */
typedef struct {
  int16_t kp;
  int16_t ki_milli; /* ki × 1000 */
  int16_t kd;
  int16_t sum_e_max; /* SumE_Max; SumE_Min = −sum_e_max */
} fw_gains;

/* The LMD18200 pins the PID drives (sign/magnitude PWM). */
typedef struct {
  uint16_t pwm_duty; /* 0..1023 of the period: CCP2 on RC1 */
  uint8_t direction; /* RC0 → LMD18200 pin 3; 1 = forward (position counts rise) */
  uint8_t brake;     /* RC2 → LMD18200 pin 4; 1 = short the motor */
} fw_drive;

/* PID memory: the statics of Appendix C. */
typedef struct {
  int16_t error, errorold, sum_e;
  int16_t p_term, i_term, d_term, temp; /* last values, for tests and the UI */
} fw_pid_state;

/* One PID call. Pure: reads s and g, updates s and *drive (left as it was when no
 * branch of Appendix C runs). Returns 1 when the listing's output_low(PIN_B6)
 * would run (FW_QUIRK_PID_CLEARS_RB6), else 0. */
int fw_pid(fw_pid_state *s, const fw_gains *g, unsigned quirks, int16_t yref, int16_t y, fw_drive *drive);

/* ---- ADC (§6.8.2) ---------------------------------------------------------- */
/* The PIC converts Vin to floor(Vin·2^10/Vref), at most 1023; with CCS's ADC=8 the
 * result is the upper 8 bits of that. §6.11 gives the step as Vref/(2^n − 1). */
uint16_t fw_adc_from_mv(int32_t vin_mv, int32_t vref_mv, int bits);
int32_t fw_adc_to_mv(uint16_t counts, int32_t vref_mv, int bits);
uint16_t fw_adc10_to_8(uint16_t adc10);
/* A set point in 8-bit counts on the other scale: ×4 keeps 8-bit values exact. */
uint16_t fw_adc8_to_bits(uint16_t adc8, int bits);

/* ---- Menu and relays (§6.4, §6.9, figure 6.17) -------------------------- */
typedef enum { FW_SCREEN_MAIN = 0, FW_SCREEN_GEAR = 1, FW_NSCREENS } fw_screen;
typedef enum { FW_MODE_OFF = 0, FW_MODE_POWER = 1, FW_MODE_REGEN = 2, FW_NMODES } fw_mode;

/* RB2..RB7 as PORTB bits; a relay is ON while its pin is LOW. RB0/RB1 are not
 * relays and are reported high. */
#define FW_RELAY_MASK 0xFCu
#define FW_RELAYS_OFF 0xFFu
/* Power: RB2–RB4 close, joining the hub motor's three phases to the controller. */
#define FW_RELAYS_POWER 0xE3u
/* Regeneration: RB5–RB7 close, joining the three phases to the rectifier/boost. */
#define FW_RELAYS_REGEN 0x1Fu
/* Both relay groups open this many control periods on a change between modes,
 * so a phase is never joined to the controller and the rectifier at once. */
enum { FW_RELAY_DEAD_TICKS = 4 };

/* Nine CVT positions, low to high ratio, as 8-bit ADC set points. Gear 3 = 100 and
 * gear 5 = 150 make chapter VII's step one gear change of two positions. */
enum { FW_NGEARS = 9, FW_GEAR_ADC8_FIRST = 50, FW_GEAR_ADC8_STEP = 25 };
uint16_t fw_gear_setpoint_adc8(int gear); /* gear 1..9; out of range → clamped */
uint8_t fw_relays_for_mode(int mode);

/* Keys: '0'–'9', '*', '#' (the 4×3 keypad of the CCS board); 0 = no key this pass. */
typedef struct {
  uint16_t adc_position; /* AN0: the actuator potentiometer, adc_bits wide */
  char key;              /* one debounced key press, or 0 */
} fw_inputs;

typedef struct {
  fw_drive drive;
  uint8_t portb;  /* RB7..RB0 levels; relays on RB2–RB7, active low */
  char lcd[2][17]; /* two lines of 16 characters, NUL-terminated */
} fw_outputs;

typedef struct {
  int adc_bits;     /* 8 or 10 */
  fw_gains gains;
  unsigned quirks;  /* FW_QUIRK_* */
  int start_gear;   /* gear the set point starts at, 1..9 */
} fw_config;

typedef struct {
  fw_config cfg;
  int screen;        /* fw_screen */
  int mode;          /* fw_mode: the requested drive mode */
  uint8_t relays;    /* PORTB level now driven */
  int dead_ticks;    /* left before the requested relay group closes */
  int gear;          /* 1..9 */
  uint16_t setpoint; /* yref, adc_bits wide */
  uint16_t pid_y;    /* last position read */
  fw_pid_state pid;
  fw_drive drive;
  uint32_t ticks;
} fw;

fw_config fw_default_config(void);
/* Power-on reset (figure 6.17: set up ADC and PWM, relays off, main menu). */
void fw_init(fw *f, const fw_config *cfg);
/* A set point directly in ADC counts (the chapter VII tests bypass the gear table). */
void fw_set_setpoint(fw *f, uint16_t setpoint);
/* One pass of the main loop. */
void fw_step(fw *f, const fw_inputs *in, fw_outputs *out);

const char *fw_mode_name(int mode);

#ifdef __cplusplus
}
#endif
#endif
