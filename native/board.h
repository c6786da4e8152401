/*
 * board.h — the prototype board as one object: the firmware core (firmware.h), the CVT
 * actuator it positions (actuator.h), the board's sensor ADCs, and the board side of
 * the serial protocols EB1/EB2 (protocol.h, docs/serial-protocol.md).
 *
 * One board_step() is one pass of figure 6.17's loop (FW_CONTROL_PERIOD_S = 50 ms):
 *   key   = next remote key from the UART, else the local key given to this pass
 *   fw_step(adc_position = pot ADC of the actuator, key)
 *   the actuator moves for 50 ms under the LMD18200 pins fw_step set
 *   telemetry sampled from board_sensors every BOARD_TELEMETRY_PASSES passes
 *   changed LCD rows / mode / gear are queued as protocol lines on the TX buffer
 * The CVT ratio the bike sees follows the actuator's measured position (not the
 * requested gear), so a gear change takes the actuator's real time:
 *   ratio = clamp(BOARD_RATIO_LOW + (pos8 − gear1_adc8)/(gear9_adc8 − gear1_adc8)·(HIGH − LOW))
 * with pos8 the position on the 8-bit scale and gear1/gear9 the set points of the end gears.
 *
 * Sensor scaling (docs/serial-protocol.md, 10-bit ADCs at Vref 5 V):
 *   vbat_adc       = round(V·1023/60)          clamped 0..1023  (AN1, 12:1 divider)
 *   ibat_adc       = round(512 + I·512/20)     clamped 0..1023  (AN2, ±20 A Hall sensor)
 *   hall_period_us = round(C/|v|·1e6), C = 2π·0.3345 m; 0 when |v| < C/2 s (no pulse for 2 s)
 *   pot_adc        = the actuator pot at adc_bits (actuator_adc)
 * The wheel's Hall sensor has one magnet and cannot tell direction, hence |v|.
 *
 * The relays make the plant's drive mode (board_plant_mode): a relay group conducts only
 * with all three of its relays closed, so
 *   RB2–RB4 all low, RB5–RB7 not all low → PLANT_MODE_BATTERY (the controller drives the motor)
 *   RB5–RB7 all low, RB2–RB4 not all low → PLANT_MODE_REGEN   (the rectifier/boost charges)
 *   otherwise (off, the dead time, one stray relay) → PLANT_MODE_OPEN (i = 0)
 *
 * Protocol lines the board queues (each a whole line; BOARD_TX_CAP bytes at most, the oldest
 * whole lines dropped first, and never the rest of a line already partly taken):
 *   reset, and Q received: (V,) H, L row 0, L row 1, M, G   (the present state)
 * Framing: EB1 from reset (V,2 before H offers EB2); a Q sets it to the framing the Q came in
 * (an EB2 Q: EB2, H says version 2, no V; an EB1 Q: back to EB1). While in EB2 every received
 * EB1 line but Q is refused and counted in rx_bad. EB2 lines are taken in either framing.
 *   each pass: K,<key>,L|R for the key the firmware read (every key it was given, including
 *              one its menu ignores, so the page can tell an ignored key from a lost one);
 *              L for each changed row; M on a change of mode, portb, screen or wait;
 *              G on a change of gear or set point; T every BOARD_TELEMETRY_PASSES passes
 *   P received: the gains from the next pass, answered with G
 * K lines received with a source field (the board's own echo looped back) are not acted on.
 * Remote keys wait in a queue of BOARD_KEYQ_CAP; a key that finds it full is dropped and
 * counted in rx_bad.
 *
 * Pure C: no I/O. Bytes in and out go through board_rx()/board_tx_take().
 */
#ifndef EBIKE_BOARD_H
#define EBIKE_BOARD_H

#include <stdint.h>
#include "firmware.h"

#ifdef __cplusplus
extern "C" {
#endif

#define BOARD_RATIO_LOW 1.2
#define BOARD_RATIO_HIGH 4.6
enum { BOARD_TELEMETRY_PASSES = 2 }; /* 2 × 50 ms: telemetry at 10 Hz */
enum { BOARD_TX_CAP = 4096 };        /* bytes queued for the UART; oldest whole lines drop first */
enum { BOARD_KEYQ_CAP = 16 };        /* remote keys waiting for a pass */
#define BOARD_NAME "PIC16F877A ebike"
#define BOARD_WHEEL_CIRCUMFERENCE_M (6.283185307179586 * 0.3345) /* the protocol's wheel, 2π·0.3345 m */
#define BOARD_VBAT_FULL_SCALE_V 60.0                               /* 1023 counts on AN1 */
#define BOARD_IBAT_FULL_SCALE_A 20.0                               /* ±512 counts about 512 on AN2 */

/* What the board's sensors see this pass (from the bike plant, or from the real bike). */
typedef struct {
  double battery_v;
  double battery_a;       /* > 0 discharging */
  double wheel_speed_mps; /* hall sensor, one magnet per wheel turn */
} board_sensors;

typedef struct board board;

board *board_create(void);
void board_destroy(board *b);
/* Power-on reset with this ADC resolution (8 or 10) and start gear (1..9); queues H, L, L, M, G.
 * Firmware defaults (fw_default_config: Kp 20), relays open, the actuator resting at the start
 * gear's set point (mid-count, so it reads exactly that). Returns 0, or −1 for a bad argument
 * (nothing changes). */
int board_reset(board *b, int adc_bits, int start_gear);
/* Bytes from the UART (any amount, any garbage). */
void board_rx(board *b, const uint8_t *bytes, int n);
/* One pass; key is a local keypad press ('0'..'9', '*', '#') or 0 (anything else counts as 0).
 * The local key is not read in a pass that takes a remote key (see board_keys_pending). */
void board_step(board *b, const board_sensors *s, char key);
/* The same with scalar arguments, for callers that cannot build C structs (wasm). */
void board_step_values(board *b, double battery_v, double battery_a, double wheel_speed_mps, int key);
/* Moves up to cap queued TX bytes into out; returns the count. A cap ≥ board_tx_pending()
 * takes whole lines only. */
int board_tx_take(board *b, uint8_t *out, int cap);
int board_tx_pending(const board *b);           /* bytes queued */
uint32_t board_tx_dropped_lines(const board *b); /* whole lines dropped on overflow since reset */
int board_keys_pending(const board *b);         /* remote keys not yet read by a pass */

/* Present state, for the scheduler and the UI. */
const char *board_lcd_row(const board *b, int row); /* 16 chars + NUL */
int board_mode(const board *b);                      /* fw_mode */
int board_portb(const board *b);
int board_screen(const board *b);
int board_gear(const board *b);
int board_setpoint_adc(const board *b);
int board_position_adc(const board *b);
double board_cvt_ratio(const board *b);
/* The plant drive mode the relays make: POWER closed → battery, REGEN → regeneration,
 * none closed (off, or the dead time) → open circuit (PLANT_MODE_OPEN). */
int board_plant_mode(const board *b);
int board_wait(const board *b);     /* 1 while the relay dead time runs */
int board_adc_bits(const board *b);
int board_protocol_version(const board *b); /* 1 (EB1) or 2 (EB2): the framing it sends */
uint32_t board_passes(const board *b); /* passes since reset; the board clock is passes·50 ms */
/* Appendix C's gains from the next pass (ki as thousandths). Returns 0, or −1 when one is
 * outside int16 (nothing changes). */
/* The two mappings as functions of what a board reports (EB1's pot_adc and portb), for a
 * page that mirrors a real board with the plant (the digital twin): board_cvt_ratio and
 * board_plant_mode are these applied to the board's own state. */
double board_ratio_for_position(int position_adc, int adc_bits);
int board_plant_mode_for_portb(int portb);
int board_set_gains(board *b, int kp, int ki_milli, int kd);
int board_gain_kp(const board *b);
int board_gain_ki_milli(const board *b);
int board_gain_kd(const board *b);
/* Lines the board dropped: the receiver's (pr_rx_bad) plus remote keys the full queue
 * refused, saturating at 65535 (T's rx_bad). */
uint32_t board_rx_bad(const board *b);
uint32_t board_rx_lines_ok(const board *b);

#ifdef __cplusplus
}
#endif
#endif
