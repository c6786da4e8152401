/*
 * fwScript.c — what native/firmware.c shows for a script of key presses, for the
 * browser test of the board panel (tests/browser/board.test.ts). Built from the same
 * firmware.c the board runs, so the test's expectations are the C firmware's own.
 *
 *   fw_script ADC_BITS START_GEAR Y KEYS
 * powers on, runs one idle pass, then for each key of KEYS one pass with that key and
 * FW_RELAY_DEAD_TICKS + 1 idle passes (past any relay dead time), all with the pot
 * reading Y. After power-on, and after each key both at once and once settled, it prints
 *   key|phase|lcd row 0|lcd row 1|PORTB hex|mode|screen|gear|set point|dead time running
 * (key "-" and phase "on" for power-on; phase "pass" right after the key's pass,
 * "settled" after the idle passes). Row 1 of the main screen holds Y at columns 11–14.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware.h"

static void print(char key, const char *phase, const fw *f, const fw_outputs *o) {
  printf("%c|%s|%s|%s|%02X|%s|%s|%d|%u|%d\n", key ? key : '-', phase, o->lcd[0], o->lcd[1], o->portb, fw_mode_name(f->mode),
         f->screen == FW_SCREEN_MAIN ? "MAIN" : "GEAR", f->gear, f->setpoint, f->dead_ticks > 0);
}

int main(int argc, char **argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: fw_script ADC_BITS START_GEAR Y KEYS\n");
    return 2;
  }
  fw_config c = fw_default_config();
  c.adc_bits = atoi(argv[1]);
  c.start_gear = atoi(argv[2]);
  const uint16_t y = (uint16_t)atoi(argv[3]);
  fw f;
  fw_init(&f, &c);
  fw_outputs o;
  fw_step(&f, &(fw_inputs){y, 0}, &o);
  print(0, "on", &f, &o);
  for (const char *k = argv[4]; *k; ++k) {
    fw_step(&f, &(fw_inputs){y, *k}, &o);
    print(*k, "pass", &f, &o);
    for (int t = 0; t <= FW_RELAY_DEAD_TICKS; ++t) fw_step(&f, &(fw_inputs){y, 0}, &o);
    print(*k, "settled", &f, &o);
  }
  return 0;
}
