/*
 * rig_host — the native build of the rig (plant + board) behind a line script on stdin,
 * so tests can run one ride with the board in the loop natively and in wasm and compare
 * bit for bit (tests/nativeVsWasm.test.ts).
 *
 *   set NAME VALUE     a plant setting, by its name in plant.h
 *   grade N            followed by N lines "x_m angle_rad"
 *   board BITS GEAR    board_reset
 *   reset              plant_reset and rig_reset
 *   key C              rig_press_key (the board's own keypad)
 *   rx BODY            board_rx of the line "$BODY*CK\r\n" (e.g. "rx EBK,2")
 *   run DT_S N         rig_advance
 *   print              every plant output "name value" (%.17g), the board's state, and the
 *                      bytes sent since the last print as "tx HEX"
 *
 * Errors go to stderr with the line number, and the exit code is 1.
 */
#include "../board.h"
#include "../plant.h"
#include "plant_commands.h"
#include "../rig.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(void) {
  plant *p = plant_create();
  board *b = board_create();
  rig *r = rig_create();
  static uint8_t tx[1 << 22];
  int ntx = 0;
  char line[512], word[64];
  int lineno = 0;
  if (!p || !b || !r) return 1;
  while (fgets(line, sizeof line, stdin)) {
    ++lineno;
    if (sscanf(line, "%63s", word) != 1 || word[0] == '#') continue;
    const int handled = host_plant_command(p, word, line, stdin, &lineno);
    if (handled < 0) return 1;
    if (handled > 0) continue;
    if (strcmp(word, "board") == 0) {
      int bits, gear;
      if (sscanf(line, "%*s %d %d", &bits, &gear) != 2 || board_reset(b, bits, gear) != 0) goto syntax;
    } else if (strcmp(word, "reset") == 0) {
      plant_reset(p);
      rig_reset(r);
    } else if (strcmp(word, "key") == 0) {
      char c;
      if (sscanf(line, "%*s %c", &c) != 1 || rig_press_key(r, c) != 0) goto syntax;
    } else if (strcmp(word, "rx") == 0) {
      char body[256], framed[300];
      if (sscanf(line, "%*s %255s", body) != 1) goto syntax;
      unsigned ck = 0;
      for (const char *c = body; *c; ++c) ck ^= (unsigned char)*c;
      const int n = snprintf(framed, sizeof framed, "$%s*%02X\r\n", body, ck);
      board_rx(b, (const uint8_t *)framed, n);
    } else if (strcmp(word, "run") == 0) {
      double dt;
      int n;
      if (sscanf(line, "%*s %lf %d", &dt, &n) != 2 || !(dt > 0) || n < 0) goto syntax;
      /* Short calls, taking the bytes after each, so the board's queue never overflows. */
      for (int done = 0; done < n;) {
        const int k = n - done < 16 ? n - done : 16;
        rig_advance(r, p, b, dt, k);
        done += k;
        if (ntx + BOARD_TX_CAP > (int)sizeof tx) {
          fprintf(stderr, "line %d: more than %zu bytes sent between prints\n", lineno, sizeof tx);
          return 1;
        }
        ntx += board_tx_take(b, tx + ntx, BOARD_TX_CAP);
      }
    } else if (strcmp(word, "print") == 0) {
      const double *o = plant_outputs(p);
      for (int i = 0; i < plant_output_count(); ++i) printf("%s %.17g\n", plant_output_name(i), o[i]);
      printf("rig_time_s %.17g\nrig_passes %.17g\n", rig_time_s(r), rig_passes(r));
      printf("board_mode %d\nboard_portb %d\nboard_screen %d\nboard_gear %d\nboard_setpoint_adc %d\n", board_mode(b),
             board_portb(b), board_screen(b), board_gear(b), board_setpoint_adc(b));
      printf("board_position_adc %d\nboard_cvt_ratio %.17g\nboard_plant_mode %d\nboard_rx_bad %u\n",
             board_position_adc(b), board_cvt_ratio(b), board_plant_mode(b), board_rx_bad(b));
      printf("lcd0 %s\nlcd1 %s\n", board_lcd_row(b, 0), board_lcd_row(b, 1));
      ntx += board_tx_take(b, tx + ntx, BOARD_TX_CAP);
      printf("tx ");
      for (int k = 0; k < ntx; ++k) printf("%02x", tx[k]);
      printf("\n");
      ntx = 0;
    } else {
      goto syntax;
    }
  }
  rig_destroy(r);
  board_destroy(b);
  plant_destroy(p);
  return 0;
syntax:
  fprintf(stderr, "line %d: cannot parse: %s", lineno, line);
  return 1;
}
