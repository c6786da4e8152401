/*
 * C unit tests of native/board.c (the prototype board: firmware + CVT actuator + EB1)
 * and native/rig.c (the board in the loop with the plant). Expectations come from
 * elsewhere: the protocol's own parser (pr_parse_line), the firmware driven directly
 * (fw_step), chapter VII's step response (loop_step_response), the spec's scaling
 * formulas, and the plant's closed forms and energy ledger.
 * Prints "N passed, N failed" and exits non-zero on any failure.
 */
#include "actuatorLoop.h"
#include "board.h"
#include "firmware.h"
#include "plant.h"
#include "protocol.h"
#include "rig.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

/* ---- helpers ------------------------------------------------------------------ */

static uint64_t rng_state = 20120517;
static uint64_t rnd(void) { /* splitmix64 */
  uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/* "$" body "*" CK "\r\n" into out; returns its length. */
static int mkline(const char *body, char *out) {
  unsigned ck = 0;
  for (const char *p = body; *p; ++p) ck ^= (unsigned char)*p;
  return sprintf(out, "$%s*%02X\r\n", body, ck);
}

static void send_body(board *b, const char *body) {
  char line[128];
  const int n = mkline(body, line);
  board_rx(b, (const uint8_t *)line, n);
}

/* The same line in EB2 framing: the XOR, then the CRC-16 of the same bytes. */
static void send_body_eb2(board *b, const char *body) {
  char line[128];
  unsigned ck = 0;
  for (const char *p = body; *p; ++p) ck ^= (unsigned char)*p;
  const int n = sprintf(line, "$%s*%02X%04X\r\n", body, ck, (unsigned)pr_crc16((const uint8_t *)body, (int)strlen(body)));
  board_rx(b, (const uint8_t *)line, n);
}

static void send_key(board *b, char key) {
  char body[16];
  if (key == '*')
    strcpy(body, "EBK,%2A");
  else
    sprintf(body, "EBK,%c", key);
  send_body(b, body);
}

enum { MAX_LINES = 4096 };
typedef struct {
  int n;
  pr_msg m[MAX_LINES];
  int framing[MAX_LINES]; /* PR_FRAME_EB1 / PR_FRAME_EB2 of each line */
  int bad;                /* lines that did not parse */
  int partial;            /* bytes after the last '\n' */
} lines;

/* Everything queued, split at '\n' and parsed by the protocol's own parser. */
static void take_lines(board *b, lines *L) {
  static uint8_t buf[BOARD_TX_CAP * 2];
  const int n = board_tx_take(b, buf, (int)sizeof buf);
  L->n = L->bad = L->partial = 0;
  int start = 0;
  for (int k = 0; k < n; ++k) {
    if (buf[k] != '\n') continue;
    int len = k - start;
    const int crlf = len >= 1 && buf[k - 1] == '\r';
    if (crlf) --len;
    pr_msg m;
    pr_drop why;
    int framing = 0;
    if (crlf && len <= PR_LINE_MAX - 2 && pr_parse_frame((const char *)buf + start, len, PR_FRAME_ANY, &m, &why, &framing) &&
        L->n < MAX_LINES) {
      L->framing[L->n] = framing;
      L->m[L->n++] = m;
    } else
      ++L->bad;
    start = k + 1;
  }
  L->partial = n - start;
}

/* An EB1 board's state answer starts with the offer V,2: checks it and removes it from L. */
static int take_offer(lines *L) {
  if (L->n < 1 || L->m[0].type != 'V' || L->m[0].ints[0] != PR_VERSION_MAX || L->framing[0] != PR_FRAME_EB1) return 0;
  memmove(L->m, L->m + 1, sizeof L->m[0] * (size_t)(L->n - 1));
  memmove(L->framing, L->framing + 1, sizeof L->framing[0] * (size_t)(L->n - 1));
  --L->n;
  return 1;
}

static int count_type(const lines *L, char t) {
  int c = 0;
  for (int k = 0; k < L->n; ++k) c += L->m[k].type == t;
  return c;
}

static const pr_msg *last_of(const lines *L, char t) {
  for (int k = L->n - 1; k >= 0; --k)
    if (L->m[k].type == t) return &L->m[k];
  return NULL;
}

static const board_sensors STILL = {50.0, 0.0, 0.0};

/* ---- negotiation (docs/serial-protocol.md, "Versions and negotiation") --------------- */

static int all_framed(const lines *L, int framing) {
  for (int k = 0; k < L->n; ++k)
    if (L->framing[k] != framing) return 0;
  return 1;
}

static void test_negotiation(void) {
  board *b = board_create();
  board_reset(b, 8, 3);
  lines L;
  take_lines(b, &L);
  CHECK(board_protocol_version(b) == 1 && all_framed(&L, PR_FRAME_EB1), "power-on: EB1");
  /* An EB2 Q: the state again, now EB2-framed, H version 2, no offer. */
  send_body_eb2(b, "EBQ");
  take_lines(b, &L);
  CHECK(L.n == 5 && L.bad == 0 && all_framed(&L, PR_FRAME_EB2) && L.m[0].type == 'H' && L.m[0].ints[0] == 2,
        "EB2 Q answered by 5 EB2 lines, H version 2 (%d lines, first %c)", L.n, L.n ? L.m[0].type : '-');
  CHECK(board_protocol_version(b) == 2, "board speaks EB2");
  board_step(b, &STILL, 0);
  board_step(b, &STILL, 0);
  take_lines(b, &L);
  CHECK(count_type(&L, 'T') == 1 && all_framed(&L, PR_FRAME_EB2), "telemetry in EB2 after the switch");
  /* EB1 lines other than Q are refused and counted; the EB2 key is taken. */
  const uint32_t bad0 = board_rx_bad(b);
  send_key(b, '2');
  send_body(b, "EBP,1,2,3");
  CHECK(board_keys_pending(b) == 0 && board_gain_kp(b) != 1 && board_rx_bad(b) == bad0 + 2,
        "EB1 K and P refused while in EB2: keys %d, rx_bad +%u", board_keys_pending(b), board_rx_bad(b) - bad0);
  send_body_eb2(b, "EBK,2");
  CHECK(board_keys_pending(b) == 1 && board_rx_bad(b) == bad0 + 2, "EB2 K taken");
  board_step(b, &STILL, 0);
  take_lines(b, &L);
  CHECK(count_type(&L, 'K') == 1 && last_of(&L, 'K')->ints[1] == 'R' && all_framed(&L, PR_FRAME_EB2), "K,2,R echoed in EB2");
  /* An EB1 Q (an EB1 host, or a host starting over): back to EB1, with the offer. */
  send_body(b, "EBQ");
  take_lines(b, &L);
  CHECK(L.n == 6 && all_framed(&L, PR_FRAME_EB1) && take_offer(&L) && L.m[0].type == 'H' && L.m[0].ints[0] == 1,
        "EB1 Q: back to EB1, V,2 then H version 1");
  CHECK(board_protocol_version(b) == 1, "board speaks EB1 again");
  /* In EB1 the board takes EB2 lines too (only a host that read the offer sends them). */
  send_body_eb2(b, "EBP,1,2,3");
  CHECK(board_gain_kp(b) == 1 && board_protocol_version(b) == 1, "EB2 P taken in EB1, no switch without a Q");
  /* A reset forgets the framing. */
  send_body_eb2(b, "EBQ");
  board_reset(b, 8, 3);
  take_lines(b, &L);
  CHECK(board_protocol_version(b) == 1 && L.n == 6 && take_offer(&L), "reset: EB1 and the offer");
  board_destroy(b);
}

/* ---- reset ------------------------------------------------------------------------ */

/* Power-on: H, L0, L1, M, G in that order, each a valid line, describing a firmware that
 * fw_init and one fw_step at the actuator's reading would show. */
static void test_reset_lines(void) {
  const struct {
    int bits, gear;
  } cases[] = {{8, 3}, {10, 5}, {8, 1}, {10, 9}};
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
    const int bits = cases[c].bits, gear = cases[c].gear;
    board *b = board_create();
    CHECK(board_reset(b, bits, gear) == 0, "reset %d bits gear %d", bits, gear);
    lines L;
    take_lines(b, &L);
    CHECK(L.bad == 0 && L.partial == 0 && L.n == 6, "%d-bit reset: %d lines, %d bad", bits, L.n, L.bad);
    CHECK(take_offer(&L), "%d-bit reset: the offer V,2 comes first, EB1-framed", bits);
    if (L.n != 5) {
      board_destroy(b);
      continue;
    }
    const char order[] = "HLLMG";
    for (int k = 0; k < 5; ++k) CHECK(L.m[k].type == order[k], "line %d is %c, want %c", k, L.m[k].type, order[k]);
    CHECK(L.m[0].ints[0] == 1 && strcmp(L.m[0].text, "PIC16F877A ebike") == 0 && L.m[0].ints[1] == bits &&
              L.m[0].ints[2] == 50,
          "H: version %d board '%s' bits %d period %d", L.m[0].ints[0], L.m[0].text, L.m[0].ints[1], L.m[0].ints[2]);
    /* The reference: the firmware itself at the set point's reading. */
    fw_config cfg = fw_default_config();
    cfg.adc_bits = bits;
    cfg.start_gear = gear;
    fw f;
    fw_init(&f, &cfg);
    const int sp = fw_adc8_to_bits(fw_gear_setpoint_adc8(gear), bits);
    fw_outputs o;
    fw_step(&f, &(fw_inputs){(uint16_t)sp, 0}, &o);
    CHECK(L.m[1].ints[0] == 0 && strcmp(L.m[1].text, o.lcd[0]) == 0, "L0 '%s' vs '%s'", L.m[1].text, o.lcd[0]);
    CHECK(L.m[2].ints[0] == 1 && strcmp(L.m[2].text, o.lcd[1]) == 0, "L1 '%s' vs '%s'", L.m[2].text, o.lcd[1]);
    CHECK(strcmp(board_lcd_row(b, 1), o.lcd[1]) == 0, "board_lcd_row agrees");
    CHECK(L.m[3].ints[0] == FW_MODE_OFF && L.m[3].ints[1] == 0xFF && L.m[3].ints[2] == FW_SCREEN_MAIN &&
              L.m[3].ints[3] == 0,
          "M: %d %02X %d %d", L.m[3].ints[0], L.m[3].ints[1], L.m[3].ints[2], L.m[3].ints[3]);
    CHECK(L.m[4].ints[0] == gear && L.m[4].ints[1] == sp && L.m[4].ints[2] == sp, "G: %d %d %d (set point %d)",
          L.m[4].ints[0], L.m[4].ints[1], L.m[4].ints[2], sp);
    CHECK(board_position_adc(b) == sp && board_setpoint_adc(b) == sp, "powers on settled at the start gear");
    CHECK(board_plant_mode(b) == PLANT_MODE_OPEN, "relays open at power-on");
    board_destroy(b);
  }
  board *b = board_create();
  CHECK(board_reset(b, 12, 3) == -1 && board_reset(b, 8, 0) == -1 && board_reset(b, 8, 10) == -1,
        "bad bits or gear refused");
  board_destroy(b);
}

/* Q answers the same five lines; P sets the gains and answers G. */
static void test_query_and_gains(void) {
  board *b = board_create();
  board_reset(b, 8, 3);
  lines L;
  take_lines(b, &L);
  send_body(b, "EBQ");
  take_lines(b, &L);
  CHECK(L.n == 6 && take_offer(&L) && L.m[0].type == 'H' && L.m[4].type == 'G', "Q answered with %d lines", L.n);
  send_body(b, "EBP,32,2,4");
  take_lines(b, &L);
  CHECK(L.n == 1 && L.m[0].type == 'G', "P answered with G (%d lines)", L.n);
  CHECK(board_gain_kp(b) == 32 && board_gain_ki_milli(b) == 2 && board_gain_kd(b) == 4, "gains %d %d %d",
        board_gain_kp(b), board_gain_ki_milli(b), board_gain_kd(b));
  CHECK(board_set_gains(b, 40000, 0, 0) == -1 && board_gain_kp(b) == 32, "gain outside int16 refused");
  /* The new gains act: a 3 → 5 shift now settles as chapter VII's Kp 32, Ki 0.002, Kd 4. */
  loop_result ref;
  loop_step_response(&(loop_config){.gains = {32, 2, 4, FW_SUME_MAX_DEFAULT}, .adc_bits = 8, .from_adc = 100,
                                    .to_adc = 150, .duration_s = 10.0},
                     NULL, 0, &ref);
  send_key(b, '1');
  board_step(b, &STILL, 0);
  send_key(b, '5');
  double last_out = 0;
  for (int k = 0; k < 200; ++k) {
    if (abs(board_position_adc(b) - 150) > 1) last_out = (k + 1) * FW_CONTROL_PERIOD_S;
    board_step(b, &STILL, 0);
  }
  CHECK(fabs(last_out - ref.settling_time_s) < 1e-9, "settling with P gains %.3f s vs the step response's %.3f s",
        last_out, ref.settling_time_s);
  board_destroy(b);
}

/* ---- keys --------------------------------------------------------------------- */

static void test_remote_keys(void) {
  board *b = board_create();
  board_reset(b, 8, 3);
  lines L;
  take_lines(b, &L);
  send_key(b, '2');
  CHECK(board_keys_pending(b) == 1 && board_mode(b) == FW_MODE_OFF, "a key waits for the next pass");
  board_step(b, &STILL, 0);
  take_lines(b, &L);
  CHECK(board_mode(b) == FW_MODE_POWER && board_portb(b) == FW_RELAYS_POWER, "'2' → power, PORTB %02X",
        board_portb(b));
  CHECK(board_plant_mode(b) == PLANT_MODE_BATTERY, "power relays → battery mode");
  const pr_msg *k = last_of(&L, 'K'), *m = last_of(&L, 'M'), *l = last_of(&L, 'L');
  CHECK(k && k->ints[0] == '2' && k->ints[1] == 'R', "echo K,2,R");
  CHECK(m && m->ints[0] == FW_MODE_POWER && m->ints[1] == 0xE3 && m->ints[3] == 0, "M POWER E3");
  CHECK(l && l->ints[0] == 1 && strncmp(l->text, "POWER", 5) == 0, "LCD row 1 '%s'", l ? l->text : "?");
  CHECK(count_type(&L, 'L') == 1, "only the changed row is sent (%d L lines)", count_type(&L, 'L'));
  /* Gear screen and a gear. */
  send_key(b, '1');
  send_key(b, '7');
  board_step(b, &STILL, 0);
  take_lines(b, &L);
  CHECK(board_screen(b) == FW_SCREEN_GEAR && count_type(&L, 'M') == 1, "'1' → gear screen, M sent");
  CHECK(count_type(&L, 'L') == 2, "both rows change on the gear screen");
  board_step(b, &STILL, 0);
  take_lines(b, &L);
  const pr_msg *g = last_of(&L, 'G');
  CHECK(board_gear(b) == 7 && g && g->ints[0] == 7 && g->ints[1] == 200, "'7' → gear 7 set point 200 (G %d %d)",
        g ? g->ints[0] : -1, g ? g->ints[1] : -1);
  /* The board's own echo looped back is not a key press. */
  send_body(b, "EBK,0,R");
  send_body(b, "EBK,0,L");
  CHECK(board_keys_pending(b) == 0, "K with a source ignored");
  /* A local key waits while a remote one is taken. */
  send_key(b, '0');
  board_step(b, &STILL, '3');
  take_lines(b, &L);
  k = last_of(&L, 'K');
  CHECK(count_type(&L, 'K') == 1 && k->ints[0] == '0' && k->ints[1] == 'R' && board_mode(b) == FW_MODE_OFF,
        "remote key first, local not read");
  board_step(b, &STILL, '3');
  take_lines(b, &L);
  k = last_of(&L, 'K');
  CHECK(k && k->ints[0] == '3' && k->ints[1] == 'L', "local key echoed with source L");
  /* Queue overflow: 16 wait, the rest are refused and counted. */
  for (int i = 0; i < BOARD_KEYQ_CAP + 4; ++i) send_key(b, '#');
  CHECK(board_keys_pending(b) == BOARD_KEYQ_CAP && board_rx_bad(b) == 4, "queue %d, refused %u",
        board_keys_pending(b), board_rx_bad(b));
  board_destroy(b);
}

/* Every key on every screen and in every mode, remote or local, in a seeded sequence:
 * the board's firmware state after each pass is the firmware's own (fw_step driven
 * directly with the same readings and keys), and each key read is echoed once. */
static void test_keys_match_firmware(void) {
  static const char KEYS[] = "0123456789*#";
  for (int bits = 8; bits <= 10; bits += 2) {
    board *b = board_create();
    board_reset(b, bits, 3);
    fw_config cfg = fw_default_config();
    cfg.adc_bits = bits;
    fw f;
    fw_init(&f, &cfg);
    lines L;
    take_lines(b, &L);
    int mismatches = 0, echo_bad = 0;
    int visited[FW_NSCREENS][FW_NMODES][12] = {{{0}}};
    for (int k = 0; k < 3000; ++k) {
      const char key = KEYS[rnd() % 12];
      const int remote = rnd() & 1, idle = rnd() % 3 == 0;
      if (!idle) visited[f.screen][f.mode][strchr(KEYS, key) - KEYS] = 1;
      const uint16_t y = (uint16_t)board_position_adc(b);
      if (!idle && remote) send_key(b, key);
      board_step(b, &STILL, idle || remote ? 0 : key);
      fw_outputs o;
      fw_step(&f, &(fw_inputs){y, idle ? 0 : key}, &o);
      mismatches += f.mode != board_mode(b) || f.screen != board_screen(b) || f.gear != board_gear(b) ||
                    f.setpoint != board_setpoint_adc(b) || o.portb != board_portb(b) ||
                    strcmp(o.lcd[0], board_lcd_row(b, 0)) != 0 || strcmp(o.lcd[1], board_lcd_row(b, 1)) != 0;
      take_lines(b, &L);
      const pr_msg *e = last_of(&L, 'K');
      if (idle)
        echo_bad += e != NULL;
      else
        echo_bad += count_type(&L, 'K') != 1 || e->ints[0] != key || e->ints[1] != (remote ? 'R' : 'L');
    }
    int unvisited = 0;
    for (int s = 0; s < FW_NSCREENS; ++s)
      for (int m = 0; m < FW_NMODES; ++m)
        for (int q = 0; q < 12; ++q) unvisited += !visited[s][m][q];
    CHECK(mismatches == 0, "%d-bit: %d passes differ from fw_step", bits, mismatches);
    CHECK(echo_bad == 0, "%d-bit: %d passes with a wrong echo", bits, echo_bad);
    CHECK(unvisited == 0, "%d-bit: %d (screen, mode, key) triples never tried", bits, unvisited);
    board_destroy(b);
  }
}

/* ---- the actuator's real time ----------------------------------------------------- */

/* 3 → 5 on the 8-bit board: the ratio moves gradually with the measured position, and
 * its path is chapter VII's step response (the same firmware and actuator, from the pass
 * that reads '5'); it settles in the thesis's ~1–2.5 s. */
static void test_gear_change_takes_time(void) {
  board *b = board_create();
  board_reset(b, 8, 3);
  const double r3 = board_cvt_ratio(b);
  const double r_of = 3.4 / 200.0; /* ratio per 8-bit count: (4.6 − 1.2)/(250 − 50) */
  CHECK(fabs(r3 - (1.2 + 50 * r_of)) < 1e-12, "gear 3 ratio %.15g", r3);
  loop_result ref;
  enum { N = 200 };
  double series[N * LOOP_NCOLS];
  loop_step_response(&(loop_config){.gains = fw_default_config().gains, .adc_bits = 8, .from_adc = 100,
                                    .to_adc = 150, .duration_s = N * FW_CONTROL_PERIOD_S},
                     series, N, &ref);
  send_key(b, '1');
  board_step(b, &STILL, 0);
  send_key(b, '5');
  int path_diff = 0, monotone = 1, between = 0;
  double prev = r3, reach_s = -1;
  for (int k = 0; k < N; ++k) {
    const int y = board_position_adc(b);
    path_diff += y != (int)series[k * LOOP_NCOLS + LOOP_COL_adc];
    const double ratio = board_cvt_ratio(b);
    CHECK(fabs(ratio - (1.2 + (y - 50) * r_of)) < 1e-12, "ratio follows the reading (%d → %.15g)", y, ratio);
    if (ratio < prev - 1e-12 && y < 150) monotone = 0;
    if (ratio > r3 + 1e-9 && ratio < 2.9 - 1e-9) ++between;
    if (reach_s < 0 && fabs(ratio - 2.9) <= r_of + 1e-12) reach_s = k * FW_CONTROL_PERIOD_S;
    prev = ratio;
    board_step(b, &STILL, 0);
  }
  CHECK(path_diff == 0, "position path differs from loop_step_response in %d passes", path_diff);
  CHECK(monotone, "the ratio rises without stepping back before the set point");
  CHECK(between >= 5, "%d passes strictly between the gear 3 and gear 5 ratios (gradual)", between);
  CHECK(reach_s > 0.3 && reach_s < 2.5, "within a count of the gear-5 ratio 2.9 after %.2f s", reach_s);
  CHECK(ref.settling_time_s > 1.0 && ref.settling_time_s < 2.5, "settles in %.2f s (thesis: 1.2–2.4 s)",
        ref.settling_time_s);
  CHECK(fabs(board_cvt_ratio(b) - 2.9) <= r_of + 1e-12, "ends at %.4f", board_cvt_ratio(b));
  board_destroy(b);
}

/* ---- relays ------------------------------------------------------------------------ */

/* Off → power closes at once (nothing to open first); power → regeneration opens all
 * six for FW_RELAY_DEAD_TICKS passes (200 ms, the plant sees an open circuit), then closes. */
static void test_relay_dead_time(void) {
  board *b = board_create();
  board_reset(b, 8, 3);
  lines L;
  board_step(b, &STILL, '2');
  CHECK(board_plant_mode(b) == PLANT_MODE_BATTERY && board_wait(b) == 0, "off → power in the same pass");
  take_lines(b, &L);
  board_step(b, &STILL, '3');
  int open_passes = 0;
  take_lines(b, &L);
  const pr_msg *m = last_of(&L, 'M');
  CHECK(m && m->ints[0] == FW_MODE_REGEN && m->ints[1] == 0xFF && m->ints[3] == 1, "M REGEN FF wait 1");
  CHECK(strncmp(board_lcd_row(b, 1), "WAIT", 4) == 0, "LCD shows WAIT: '%s'", board_lcd_row(b, 1));
  while (board_plant_mode(b) == PLANT_MODE_OPEN && open_passes < 100) {
    ++open_passes;
    board_step(b, &STILL, 0);
  }
  CHECK(open_passes * FW_CONTROL_PERIOD_S == FW_RELAY_DEAD_TICKS * FW_CONTROL_PERIOD_S,
        "open for %d passes, want %d (200 ms)", open_passes, FW_RELAY_DEAD_TICKS);
  take_lines(b, &L);
  m = last_of(&L, 'M');
  CHECK(board_plant_mode(b) == PLANT_MODE_REGEN && m && m->ints[1] == 0x1F && m->ints[3] == 0, "then REGEN 1F");
  board_step(b, &STILL, '0');
  CHECK(board_plant_mode(b) == PLANT_MODE_OPEN && board_portb(b) == 0xFF && !board_wait(b), "'0' opens all at once");
  board_destroy(b);
}

/* ---- telemetry ------------------------------------------------------------------------ */

static void test_telemetry(void) {
  board *b = board_create();
  board_reset(b, 10, 3);
  lines L;
  take_lines(b, &L);
  /* 10 Hz: 100 passes (5 s) → 50 lines, seq 0…49, t_ms every 100 ms. */
  int seq_ok = 1, t_ok = 1, total = 0;
  for (int k = 0; k < 100; ++k) {
    board_step(b, &STILL, 0);
    take_lines(b, &L);
    for (int i = 0; i < L.n; ++i) {
      if (L.m[i].type != 'T') continue;
      seq_ok &= L.m[i].ints[0] == total;
      t_ok &= (uint32_t)L.m[i].ints[1] == (uint32_t)(100 * (total + 1));
      ++total;
    }
  }
  CHECK(total == 50 && seq_ok && t_ok, "5 s of passes: %d T lines (seq ok %d, t_ms ok %d)", total, seq_ok, t_ok);
  /* Scaling round trips through the spec's decoding formulas. */
  const double C = 2 * 3.141592653589793 * 0.3345;
  const board_sensors cases[] = {{47.3, -3.7, 5.2},  {40.0, 0.505, 1.1}, {52.9, 12.0, 11.0},
                                 {0.0, 0.0, 0.0},    {70.0, 25.0, 0.5},  {-3.0, -25.0, -5.2},
                                 {NAN, NAN, NAN},    {59.99, 19.98, 60.0}, {33.3, -19.9, C / 2.0}};
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
    const board_sensors s = cases[c];
    board_step(b, &s, 0);
    board_step(b, &s, 0);
    take_lines(b, &L);
    const pr_msg *t = last_of(&L, 'T');
    if (!t) {
      CHECK(0, "case %zu: no telemetry", c);
      continue;
    }
    const int vb = t->ints[2], ib = t->ints[3], hall = t->ints[4];
    CHECK(vb >= 0 && vb <= 1023 && ib >= 0 && ib <= 1023, "case %zu: counts in range %d %d", c, vb, ib);
    if (isfinite(s.battery_v) && s.battery_v >= 0 && s.battery_v <= 60)
      CHECK(fabs(vb * 60.0 / 1023.0 - s.battery_v) <= 0.5 * 60.0 / 1023.0 + 1e-12, "case %zu: %g V → %d → %g V", c,
            s.battery_v, vb, vb * 60.0 / 1023.0);
    else
      CHECK(vb == (s.battery_v > 60 ? 1023 : 0), "case %zu: %g V clamps to %d", c, s.battery_v, vb);
    if (isfinite(s.battery_a) && fabs(s.battery_a) <= 19.98)
      CHECK(fabs((ib - 512) * 20.0 / 512.0 - s.battery_a) <= 0.5 * 20.0 / 512.0 + 1e-12, "case %zu: %g A → %d", c,
            s.battery_a, ib);
    else
      CHECK(ib == (s.battery_a > 0 ? 1023 : 0), "case %zu: %g A clamps to %d", c, s.battery_a, ib);
    const double v = fabs(s.wheel_speed_mps);
    if (isfinite(v) && v >= C / 2.0)
      CHECK(hall > 0 && fabs(C / (hall * 1e-6) - v) <= v * 0.5 / hall + 1e-9, "case %zu: %g m/s → %d µs", c,
            s.wheel_speed_mps, hall);
    else
      CHECK(hall == 0, "case %zu: below C/2 s (%g m/s) reads stopped, got %d", c, s.wheel_speed_mps, hall);
    CHECK(t->ints[5] == board_position_adc(b), "pot_adc %d = position %d", t->ints[5], board_position_adc(b));
  }
  board_destroy(b);
}

/* ---- noise ----------------------------------------------------------------------------- */

static void test_noise(void) {
  board *b = board_create();
  board_reset(b, 8, 3);
  lines L;
  take_lines(b, &L);
  /* 1 MB of random bytes in random chunks, passes in between: the board never stops. */
  static uint8_t noise[1 << 20];
  for (size_t k = 0; k < sizeof noise; ++k) noise[k] = (uint8_t)rnd();
  size_t at = 0;
  int passes = 0;
  while (at < sizeof noise) {
    const size_t n = 1 + rnd() % 5000;
    const size_t m = n < sizeof noise - at ? n : sizeof noise - at;
    board_rx(b, noise + at, (int)m);
    at += m;
    board_step(b, &STILL, 0);
    ++passes;
    take_lines(b, &L);
  }
  const uint32_t bad = board_rx_bad(b);
  CHECK(bad > 1000, "1 MB of noise: %u lines dropped (about one per 256 bytes has a '$')", bad);
  CHECK(board_passes(b) == (uint32_t)passes, "every pass ran: %u of %d", board_passes(b), passes);
  /* A valid line right after noise (its own '$' resets the buffer) is read. */
  board_rx(b, noise, 77);
  send_key(b, '2');
  board_step(b, &STILL, 0);
  board_step(b, &STILL, 0);
  take_lines(b, &L);
  CHECK(board_mode(b) == FW_MODE_POWER, "a key after noise is acted on");
  const pr_msg *t = last_of(&L, 'T');
  CHECK(t && (uint32_t)t->ints[6] == board_rx_bad(b) && board_rx_bad(b) >= bad, "T reports rx_bad %d (%u)",
        t ? t->ints[6] : -1, board_rx_bad(b));
  /* Bytes with no line open are dropped uncounted; bad lines are counted and saturate. */
  const uint32_t before = board_rx_bad(b);
  board_rx(b, (const uint8_t *)"hello\r\nworld\n", 13);
  CHECK(board_rx_bad(b) == before, "stray text outside a line is not a line");
  for (int k = 0; k < 70000; ++k) board_rx(b, (const uint8_t *)"$X\n", 3);
  CHECK(board_rx_bad(b) == 65535, "rx_bad saturates at 65535: %u", board_rx_bad(b));
  board_destroy(b);
}

/* ---- TX overflow --------------------------------------------------------------------- */

static void test_tx_overflow(void) {
  board *b = board_create();
  board_reset(b, 10, 3);
  /* Nobody reads for 400 s: far more than 4096 bytes of telemetry and LCD rows. */
  for (int k = 0; k < 8000; ++k) {
    const board_sensors s = {40.0 + k * 1e-3, 1.0, 3.0};
    board_step(b, &s, k % 97 == 0 ? '1' : k % 97 == 1 ? (char)('1' + k % 9) : 0);
  }
  CHECK(board_tx_pending(b) <= BOARD_TX_CAP && board_tx_pending(b) > BOARD_TX_CAP - PR_LINE_MAX,
        "the queue is full but within its cap: %d", board_tx_pending(b));
  CHECK(board_tx_dropped_lines(b) > 1000, "old lines dropped: %u", board_tx_dropped_lines(b));
  lines L;
  take_lines(b, &L);
  CHECK(L.bad == 0 && L.partial == 0 && L.n > 40, "every queued line whole and valid: %d ok, %d bad", L.n, L.bad);
  const pr_msg *t = last_of(&L, 'T');
  CHECK(t && t->ints[0] == 3999 % 65536, "the newest telemetry is kept (seq %d)", t ? t->ints[0] : -1);
  /* A line partly taken is never cut: take 10 bytes, overflow, then take the rest. */
  for (int k = 0; k < 4; ++k) board_step(b, &STILL, 0);
  static uint8_t buf[2 * BOARD_TX_CAP];
  int n = board_tx_take(b, buf, 10);
  for (int k = 0; k < 8000; ++k) board_step(b, &(board_sensors){45.0, 2.0, (k % 50) * 0.2}, 0);
  n += board_tx_take(b, buf + n, (int)sizeof buf - n);
  int start = 0, bad = 0, ok = 0;
  for (int k = 0; k < n; ++k) {
    if (buf[k] != '\n') continue;
    pr_msg m;
    pr_drop why;
    if (buf[start] == '$' && buf[k - 1] == '\r' && pr_parse_line((const char *)buf + start, k - 1 - start, &m, &why))
      ++ok;
    else
      ++bad;
    start = k + 1;
  }
  CHECK(bad == 0 && start == n && ok > 40, "after a partial take and an overflow: %d whole lines, %d cut", ok, bad);
  board_destroy(b);
}

/* ---- the rig -------------------------------------------------------------------------- */

static double o_(const plant *p, int id) { return plant_outputs(p)[id]; }

/* On the flat: relays open, not one ampere flows and the bike stands (stalled, its clock
 * running); '2' closes the power relays and the motor draws; with a battery too big to
 * drain the current settles at the closed form i = ΣT/α, whatever the gear; '0' opens
 * them and the current is exactly 0 again while the bike coasts down. */
static void test_rig_power_and_off(void) {
  plant *p = plant_create();
  const double x0[] = {0.0}, a0[] = {0.0};
  plant_set_grade_table(p, x0, a0, 1);
  plant_set(p, PLANT_S_CB, 1e9);
  plant_set(p, PLANT_S_STOP_LOW_ON, 0);
  plant_reset(p);
  board *b = board_create();
  board_reset(b, 8, 3);
  rig *r = rig_create();
  const double dt = 0.05;
  int nonzero = 0;
  for (int k = 0; k < 200; ++k) {
    rig_advance(r, p, b, dt, 1);
    nonzero += o_(p, PLANT_O_CURRENT) != 0.0;
  }
  CHECK(nonzero == 0 && o_(p, PLANT_O_MODE) == PLANT_MODE_OPEN, "OFF: current exactly 0 for 10 s (%d steps not)",
        nonzero);
  CHECK(plant_status_of(p) == PLANT_STALLED && o_(p, PLANT_O_SPEED) == 0.0, "stands, stalled");
  CHECK(fabs(o_(p, PLANT_O_TIME) - 10.0) < 1e-9 && fabs(rig_time_s(r) - 10.0) < 1e-12,
        "the clock runs while stalled: plant %.12g s, rig %.12g s", o_(p, PLANT_O_TIME), rig_time_s(r));
  CHECK(rig_passes(r) == 200, "one pass per 50 ms step: %g", rig_passes(r));
  CHECK(o_(p, PLANT_O_GEAR) == board_cvt_ratio(b), "the plant's gear is the actuator's ratio %.6g",
        board_cvt_ratio(b));
  rig_press_key(r, '2');
  rig_advance(r, p, b, dt, 1);
  CHECK(board_mode(b) == FW_MODE_POWER && o_(p, PLANT_O_MODE) == PLANT_MODE_BATTERY, "'2' → battery mode");
  CHECK(o_(p, PLANT_O_CURRENT) > 0.0 && o_(p, PLANT_O_SPEED) > 0.0, "POWER: draws %g A, moves %g m/s",
        o_(p, PLANT_O_CURRENT), o_(p, PLANT_O_SPEED));
  rig_advance(r, p, b, dt, 60000); /* 50 min: past ten time constants of the thesis variant */
  const double M = 40.257 * 9.81 + 700.0;
  const double i_cf = (0.2806 + 0.58115 + 0.3345 * M * 0.0045) / 4.971;
  CHECK(fabs(o_(p, PLANT_O_CURRENT) / i_cf - 1) < 1e-6, "steady current %.9g vs ΣT/α = %.9g",
        o_(p, PLANT_O_CURRENT), i_cf);
  CHECK(o_(p, PLANT_O_BALANCE) < 1e-9, "energy balance %g", o_(p, PLANT_O_BALANCE));
  rig_press_key(r, '0');
  nonzero = 0;
  const double q = o_(p, PLANT_O_CHARGE_OUT), v0 = o_(p, PLANT_O_SPEED);
  for (int k = 0; k < 100; ++k) {
    rig_advance(r, p, b, dt, 1);
    nonzero += o_(p, PLANT_O_CURRENT) != 0.0 || o_(p, PLANT_O_CHARGE_OUT) != q;
  }
  CHECK(nonzero == 0, "OFF again: %d steps with current", nonzero);
  CHECK(o_(p, PLANT_O_SPEED) < v0 && o_(p, PLANT_O_SPEED) > 0, "coasting down: %g → %g m/s", v0,
        o_(p, PLANT_O_SPEED));
  CHECK(o_(p, PLANT_O_BALANCE) < 1e-9, "energy balance %g", o_(p, PLANT_O_BALANCE));
  rig_destroy(r);
  board_destroy(b);
  plant_destroy(p);
}

/* A gear change through the rig: the plant's gear_ratio follows the actuator pass by pass. */
static void test_rig_gear(void) {
  plant *p = plant_create();
  plant_set(p, PLANT_S_PEDAL_TORQUE, 20.0);
  plant_reset(p);
  board *b = board_create();
  board_reset(b, 8, 3);
  rig *r = rig_create();
  rig_press_key(r, '1');
  rig_press_key(r, '5');
  int steps_between = 0, follows = 1;
  for (int k = 0; k < 100; ++k) {
    rig_advance(r, p, b, 0.05, 1);
    follows &= o_(p, PLANT_O_GEAR) == board_cvt_ratio(b);
    steps_between += o_(p, PLANT_O_GEAR) > 2.05 + 1e-9 && o_(p, PLANT_O_GEAR) < 2.9 - 1e-9;
  }
  CHECK(follows, "gear_ratio = board_cvt_ratio after every step");
  CHECK(steps_between >= 5, "%d steps with the ratio between gears 3 and 5", steps_between);
  CHECK(fabs(o_(p, PLANT_O_GEAR) - 2.9) < 0.02, "reaches gear 5's 2.9: %g", o_(p, PLANT_O_GEAR));
  rig_destroy(r);
  board_destroy(b);
  plant_destroy(p);
}

/* Any split of a ride into rig_advance calls, and any dt that divides the period, is
 * bit-identical: plant outputs, board state and the bytes sent. */
static void run_split(int seed, double dt, int total, double *out, char *lcd, uint8_t *tx, int *ntx) {
  plant *p = plant_create();
  plant_set(p, PLANT_S_PEDAL_TORQUE, 10.0);
  plant_reset(p);
  board *b = board_create();
  board_reset(b, 10, 3);
  rig *r = rig_create();
  uint64_t s = (uint64_t)seed;
  int done = 0;
  *ntx = 0;
  while (done < total) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    int n = seed ? 1 + (int)((s >> 33) % 37) : 20; /* short enough that TX never overflows */
    if (done < 300 && done + n > 300) n = 300 - done;
    if (done < 900 && done + n > 900) n = 900 - done;
    if (done + n > total) n = total - done;
    rig_advance(r, p, b, dt, n);
    done += n;
    if (done == 300) rig_press_key(r, '2');
    if (done == 900) {
      send_key(b, '1');
      send_key(b, '8');
    }
    *ntx += board_tx_take(b, tx + *ntx, BOARD_TX_CAP);
  }
  CHECK(board_tx_dropped_lines(b) == 0, "seed %d: nothing dropped from TX", seed);
  memcpy(out, plant_outputs(p), sizeof(double) * PLANT_NOUTPUTS);
  sprintf(lcd, "%s|%s|%d|%d", board_lcd_row(b, 0), board_lcd_row(b, 1), board_position_adc(b), board_gear(b));
  rig_destroy(r);
  board_destroy(b);
  plant_destroy(p);
}

static void test_rig_splitting(void) {
  enum { TOTAL = 3000 };
  static double a[PLANT_NOUTPUTS], c[PLANT_NOUTPUTS];
  static char la[128], lc[128];
  static uint8_t ta[1 << 20], tc[1 << 20];
  int na, nc;
  run_split(0, 0.05, TOTAL, a, la, ta, &na);
  for (int seed = 1; seed <= 3; ++seed) {
    run_split(seed, 0.05, TOTAL, c, lc, tc, &nc);
    CHECK(memcmp(a, c, sizeof a) == 0, "seed %d: plant outputs bit-identical", seed);
    CHECK(strcmp(la, lc) == 0, "seed %d: board state %s vs %s", seed, lc, la);
    CHECK(na == nc && memcmp(ta, tc, (size_t)na) == 0, "seed %d: same %d bytes sent (%d)", seed, na, nc);
  }
  CHECK(strstr(la, "|8") != NULL && a[PLANT_O_CURRENT] > 0, "the keys acted: %s, %g A", la, a[PLANT_O_CURRENT]);
  /* dt = 0.01: five steps per pass; the board's passes land on the same times. */
  plant *p = plant_create();
  board *b = board_create();
  rig *r = rig_create();
  rig_advance(r, p, b, 0.01, 1000);
  CHECK(rig_passes(r) == 200 && board_passes(b) == 200, "10 s of 10 ms steps: %g passes", rig_passes(r));
  rig_reset(r);
  board_reset(b, 8, 3);
  plant_reset(p);
  rig_advance(r, p, b, 0.2, 50);
  /* Passes run at the start of the step they fall due in: 0 … 9.8 s, i.e. 0 … 196. */
  CHECK(rig_passes(r) == 197, "10 s of 200 ms steps runs every pass owed: %g", rig_passes(r));
  rig_destroy(r);
  board_destroy(b);
  plant_destroy(p);
}

/* The run ends with the plant's: the rig stops stepping, and says why. */
static void test_rig_end(void) {
  plant *p = plant_create();
  plant_set(p, PLANT_S_START_VOLTAGE, 40.5);
  plant_reset(p);
  board *b = board_create();
  rig *r = rig_create();
  rig_press_key(r, '2');
  int st = PLANT_RUNNING;
  for (int k = 0; k < 100 && (st == PLANT_RUNNING || st == PLANT_STALLED); ++k) st = rig_advance(r, p, b, 0.05, 10000);
  CHECK(st == PLANT_STOP_VOLTAGE_LOW && fabs(o_(p, PLANT_O_VOLTAGE) - 40.0) < 1e-9, "stops at 40 V: status %d %.12g V",
        st, o_(p, PLANT_O_VOLTAGE));
  const double passes = rig_passes(r);
  CHECK(rig_advance(r, p, b, 0.05, 100) == st && rig_passes(r) == passes, "no pass after the end");
  CHECK(rig_press_key(r, 'x') == -1, "not a key");
  rig_destroy(r);
  board_destroy(b);
  plant_destroy(p);
}

int main(void) {
  test_negotiation();
  test_reset_lines();
  test_query_and_gains();
  test_remote_keys();
  test_keys_match_firmware();
  test_gear_change_takes_time();
  test_relay_dead_time();
  test_telemetry();
  test_noise();
  test_tx_overflow();
  test_rig_power_and_off();
  test_rig_gear();
  test_rig_splitting();
  test_rig_end();
  return check_summary("native board");
}
