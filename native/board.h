/*
 * board.h — the prototype board as one object: the firmware core (firmware.h), the CVT
 * actuator it positions (actuator.h), the board's sensor ADCs, and the board side of
 * the serial protocol EB1 (protocol.h, docs/serial-protocol.md).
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

/* What the board's sensors see this pass (from the bike plant, or from the real bike). */
typedef struct {
  double battery_v;
  double battery_a;       /* > 0 discharging */
  double wheel_speed_mps; /* hall sensor, one magnet per wheel turn */
} board_sensors;

typedef struct board board;

board *board_create(void);
void board_destroy(board *b);
/* Power-on reset with this ADC resolution (8 or 10) and start gear (1..9); queues H, L, L, M, G. */
int board_reset(board *b, int adc_bits, int start_gear);
/* Bytes from the UART (any amount, any garbage). */
void board_rx(board *b, const uint8_t *bytes, int n);
/* One pass; key is a local keypad press ('0'..'9', '*', '#') or 0. */
void board_step(board *b, const board_sensors *s, char key);
/* Moves up to cap queued TX bytes into out; returns the count. */
int board_tx_take(board *b, uint8_t *out, int cap);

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
int board_set_gains(board *b, int kp, int ki_milli, int kd);
uint32_t board_rx_bad(const board *b);

#ifdef __cplusplus
}
#endif
#endif
