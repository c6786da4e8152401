/* board.c — see board.h for the pass, the scaling, the relay map and the lines it sends. */
#include "board.h"

#include "actuator.h"
#include "plant.h"
#include "protocol.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct board {
  fw f;
  actuator a;
  pr_rx rx;
  fw_outputs out; /* what the LCD, PORTB and the LMD18200 pins show now */
  /* What the page was last told, so only changes are sent. */
  char sent_lcd[2][17];
  int sent_mode, sent_portb, sent_screen, sent_wait, sent_gear, sent_setpoint;
  /* Remote keys, a ring. */
  char keys[BOARD_KEYQ_CAP];
  int key_head, key_count;
  uint32_t keys_refused;
  /* TX: whole lines back to back; tx_partial says the first one was partly taken. */
  uint8_t tx[BOARD_TX_CAP];
  int tx_len, tx_partial;
  uint32_t tx_dropped;
  uint32_t passes;
  uint16_t telemetry_seq;
  int framing; /* PR_FRAME_EB1 or PR_FRAME_EB2: what the board sends, set by the last Q */
};

/* ---- TX ------------------------------------------------------------------ */

/* Index just past the '\n' that ends the line starting at from (tx_len if none). */
static int line_end(const board *b, int from) {
  const uint8_t *nl = memchr(b->tx + from, '\n', (size_t)(b->tx_len - from));
  return nl ? (int)(nl - b->tx) + 1 : b->tx_len;
}

static void tx_push(board *b, const pr_msg *m) {
  char line[PR_LINE_MAX + 1];
  const int len = pr_format_frame(m, b->framing, line, (int)sizeof line);
  if (len <= 0) return; /* a message the board builds is always valid; nothing half-sent if not */
  while (BOARD_TX_CAP - b->tx_len < len) {
    /* Drop the oldest whole line, keeping one that is partly on the wire already. */
    const int start = b->tx_partial ? line_end(b, 0) : 0;
    const int end = line_end(b, start);
    if (end <= start) return; /* cannot happen: len ≤ PR_LINE_MAX ≪ BOARD_TX_CAP */
    memmove(b->tx + start, b->tx + end, (size_t)(b->tx_len - end));
    b->tx_len -= end - start;
    if (b->tx_dropped < UINT32_MAX) ++b->tx_dropped;
  }
  memcpy(b->tx + b->tx_len, line, (size_t)len);
  b->tx_len += len;
}

int board_tx_take(board *b, uint8_t *out, int cap) {
  const int n = cap < b->tx_len ? (cap > 0 ? cap : 0) : b->tx_len;
  if (n == 0) return 0;
  memcpy(out, b->tx, (size_t)n);
  memmove(b->tx, b->tx + n, (size_t)(b->tx_len - n));
  b->tx_len -= n;
  b->tx_partial = out[n - 1] != '\n';
  return n;
}

int board_tx_pending(const board *b) { return b->tx_len; }
uint32_t board_tx_dropped_lines(const board *b) { return b->tx_dropped; }

/* ---- messages -------------------------------------------------------------- */

static pr_msg msg(char type, int nints) {
  pr_msg m;
  memset(&m, 0, sizeof m);
  m.type = type;
  m.nints = nints;
  return m;
}

static void send_hello(board *b) {
  if (b->framing == PR_FRAME_EB1) {
    /* The offer: an EB2 host answers with a Q in EB2 framing; an EB1 host drops V unread. */
    pr_msg v = msg('V', 1);
    v.ints[0] = PR_VERSION_MAX;
    tx_push(b, &v);
  }
  pr_msg m = msg('H', 3);
  m.ints[0] = b->framing == PR_FRAME_EB2 ? PR_VERSION_EB2 : PR_VERSION;
  m.ints[1] = b->f.cfg.adc_bits;
  m.ints[2] = (int32_t)(FW_CONTROL_PERIOD_S * 1000.0 + 0.5);
  strcpy(m.text, BOARD_NAME);
  tx_push(b, &m);
}

static void send_lcd(board *b, int row) {
  pr_msg m = msg('L', 1);
  m.ints[0] = row;
  memcpy(m.text, b->out.lcd[row], 16);
  m.text[16] = 0;
  tx_push(b, &m);
  memcpy(b->sent_lcd[row], b->out.lcd[row], 17);
}

static void send_mode(board *b) {
  pr_msg m = msg('M', 4);
  m.ints[0] = b->f.mode;
  m.ints[1] = b->out.portb;
  m.ints[2] = b->f.screen;
  m.ints[3] = b->f.dead_ticks > 0;
  tx_push(b, &m);
  b->sent_mode = m.ints[0];
  b->sent_portb = m.ints[1];
  b->sent_screen = m.ints[2];
  b->sent_wait = m.ints[3];
}

static void send_gear(board *b, int position_adc) {
  pr_msg m = msg('G', 3);
  m.ints[0] = b->f.gear;
  m.ints[1] = b->f.setpoint;
  m.ints[2] = position_adc;
  tx_push(b, &m);
  b->sent_gear = b->f.gear;
  b->sent_setpoint = b->f.setpoint;
}

static void send_key(board *b, char key, char source) {
  pr_msg m = msg('K', 2);
  m.ints[0] = (unsigned char)key;
  m.ints[1] = source;
  tx_push(b, &m);
}

/* (V in EB1,) H, both rows, M and G: the whole present state (reset, Q). */
static void send_all(board *b) {
  send_hello(b);
  send_lcd(b, 0);
  send_lcd(b, 1);
  send_mode(b);
  send_gear(b, actuator_adc(&b->a, b->f.cfg.adc_bits));
}

static int adc_round(double x, int top) {
  if (!(x > 0.0)) return 0; /* also NaN */
  if (x >= top) return top;
  const int c = (int)floor(x + 0.5);
  return c > top ? top : c;
}

static void send_telemetry(board *b, const board_sensors *s) {
  pr_msg m = msg('T', 7);
  const double v = fabs(s->wheel_speed_mps);
  int32_t hall_us = 0;
  /* One pulse per turn; none for 2 s reads as stopped. (v ≥ C/2 also keeps the period
   * ≤ 2·10⁶ µs, far inside int32.) */
  if (v >= BOARD_WHEEL_CIRCUMFERENCE_M / 2.0 && isfinite(v)) hall_us = (int32_t)floor(BOARD_WHEEL_CIRCUMFERENCE_M / v * 1e6 + 0.5);
  const uint32_t t_ms = b->passes * (uint32_t)(FW_CONTROL_PERIOD_S * 1000.0 + 0.5); /* wraps at 2³² */
  m.ints[0] = b->telemetry_seq++;
  m.ints[1] = (int32_t)(t_ms <= INT32_MAX ? (int64_t)t_ms : (int64_t)t_ms - 4294967296LL);
  m.ints[2] = adc_round(s->battery_v * 1023.0 / BOARD_VBAT_FULL_SCALE_V, 1023);
  m.ints[3] = adc_round(512.0 + s->battery_a * 512.0 / BOARD_IBAT_FULL_SCALE_A, 1023);
  m.ints[4] = hall_us;
  m.ints[5] = actuator_adc(&b->a, b->f.cfg.adc_bits);
  m.ints[6] = (int32_t)board_rx_bad(b);
  tx_push(b, &m);
}

/* ---- lifecycle ----------------------------------------------------------------- */

board *board_create(void) {
  board *b = (board *)calloc(1, sizeof(board));
  if (!b) return NULL;
  board_reset(b, 8, 3);
  return b;
}

void board_destroy(board *b) { free(b); }

int board_reset(board *b, int adc_bits, int start_gear) {
  if ((adc_bits != 8 && adc_bits != 10) || start_gear < 1 || start_gear > FW_NGEARS) return -1;
  fw_config c = fw_default_config();
  c.adc_bits = adc_bits;
  c.start_gear = start_gear;
  fw_init(&b->f, &c);
  actuator_init(&b->a);
  /* Mid-count of the start gear's set point, so the board powers on settled. */
  actuator_set(&b->a, ACT_S_START, (b->f.setpoint + 0.5) / (adc_bits == 8 ? 256.0 : 1024.0));
  actuator_reset(&b->a);
  pr_rx_init(&b->rx);
  b->framing = PR_FRAME_EB1;
  b->key_head = b->key_count = 0;
  b->keys_refused = 0;
  b->tx_len = b->tx_partial = 0;
  b->tx_dropped = 0;
  b->passes = 0;
  b->telemetry_seq = 0;
  /* The display the first pass draws, without running a pass: a copy takes it. */
  fw preview = b->f;
  fw_step(&preview, &(fw_inputs){actuator_adc(&b->a, adc_bits), 0}, &b->out);
  b->out.drive = b->f.drive;
  b->out.portb = b->f.relays;
  send_all(b);
  return 0;
}

/* ---- receive ---------------------------------------------------------------------- */

/* Negotiation (docs/serial-protocol.md): a Q sets the framing of everything the board sends
 * to the framing the Q came in, so a host that speaks EB1 (or restarts) always gets EB1.
 * While the board speaks EB2 it takes no other EB1 line: a key or gains need the CRC. */
static void on_message(board *b, const pr_msg *m, int framing) {
  if (m->type == 'Q') b->framing = framing;
  if (b->framing == PR_FRAME_EB2 && framing != PR_FRAME_EB2) {
    pr_rx_refuse(&b->rx, PR_DROP_CHECKSUM);
    return;
  }
  switch (m->type) {
  case 'K':
    if (m->ints[1] != 0) return; /* a board's own K (with a source) looped back */
    if (b->key_count == BOARD_KEYQ_CAP) {
      if (b->keys_refused < UINT32_MAX) ++b->keys_refused;
      return;
    }
    b->keys[(b->key_head + b->key_count++) % BOARD_KEYQ_CAP] = (char)m->ints[0];
    return;
  case 'Q': send_all(b); return;
  case 'P':
    board_set_gains(b, m->ints[0], m->ints[1], m->ints[2]);
    send_gear(b, actuator_adc(&b->a, b->f.cfg.adc_bits));
    return;
  default: return; /* H, L, M, G, T, V are board → page; nothing to do */
  }
}

void board_rx(board *b, const uint8_t *bytes, int n) {
  pr_msg m;
  for (int k = 0; k < n; ++k)
    if (pr_rx_byte(&b->rx, bytes[k], &m)) on_message(b, &m, b->rx.framing);
}

int board_keys_pending(const board *b) { return b->key_count; }

/* ---- one pass -------------------------------------------------------------------- */

static int is_key(char k) { return (k >= '0' && k <= '9') || k == '*' || k == '#'; }

void board_step(board *b, const board_sensors *s, char key) {
  char k = 0, source = 0;
  if (b->key_count > 0) {
    k = b->keys[b->key_head];
    b->key_head = (b->key_head + 1) % BOARD_KEYQ_CAP;
    --b->key_count;
    source = 'R';
  } else if (is_key(key)) {
    k = key;
    source = 'L';
  }
  const int bits = b->f.cfg.adc_bits;
  const uint16_t y = actuator_adc(&b->a, bits);
  fw_step(&b->f, &(fw_inputs){y, k}, &b->out);
  if (k) send_key(b, k, source);
  for (int row = 0; row < 2; ++row)
    if (memcmp(b->out.lcd[row], b->sent_lcd[row], 16) != 0) send_lcd(b, row);
  if (b->f.mode != b->sent_mode || b->out.portb != b->sent_portb || b->f.screen != b->sent_screen ||
      (b->f.dead_ticks > 0) != b->sent_wait)
    send_mode(b);
  if (b->f.gear != b->sent_gear || b->f.setpoint != b->sent_setpoint) send_gear(b, y);
  actuator_step(&b->a, b->out.drive.pwm_duty, b->out.drive.direction, b->out.drive.brake, FW_CONTROL_PERIOD_S);
  ++b->passes;
  if (b->passes % BOARD_TELEMETRY_PASSES == 0) send_telemetry(b, s);
}

void board_step_values(board *b, double battery_v, double battery_a, double wheel_speed_mps, int key) {
  const board_sensors s = {battery_v, battery_a, wheel_speed_mps};
  board_step(b, &s, (char)key);
}

/* ---- state ------------------------------------------------------------------------- */

const char *board_lcd_row(const board *b, int row) { return b->out.lcd[row == 1 ? 1 : 0]; }
int board_mode(const board *b) { return b->f.mode; }
int board_portb(const board *b) { return b->out.portb; }
int board_screen(const board *b) { return b->f.screen; }
int board_gear(const board *b) { return b->f.gear; }
int board_setpoint_adc(const board *b) { return b->f.setpoint; }
int board_position_adc(const board *b) { return actuator_adc(&b->a, b->f.cfg.adc_bits); }
int board_wait(const board *b) { return b->f.dead_ticks > 0; }
int board_adc_bits(const board *b) { return b->f.cfg.adc_bits; }
int board_protocol_version(const board *b) { return b->framing == PR_FRAME_EB2 ? PR_VERSION_EB2 : PR_VERSION; }
uint32_t board_passes(const board *b) { return b->passes; }

double board_ratio_for_position(int position_adc, int adc_bits) {
  const double pos8 = adc_bits == 10 ? position_adc / 4.0 : (double)position_adc;
  const double lo = fw_gear_setpoint_adc8(1), hi = fw_gear_setpoint_adc8(FW_NGEARS);
  const double ratio = BOARD_RATIO_LOW + (pos8 - lo) / (hi - lo) * (BOARD_RATIO_HIGH - BOARD_RATIO_LOW);
  return ratio < BOARD_RATIO_LOW ? BOARD_RATIO_LOW : ratio > BOARD_RATIO_HIGH ? BOARD_RATIO_HIGH : ratio;
}

int board_plant_mode_for_portb(int portb) {
  const unsigned pb = (unsigned)portb;
  const int power = (pb & 0x1Cu) == 0; /* RB2–RB4 all on (low) */
  const int regen = (pb & 0xE0u) == 0; /* RB5–RB7 all on */
  if (power && !regen) return PLANT_MODE_BATTERY;
  if (regen && !power) return PLANT_MODE_REGEN;
  return PLANT_MODE_OPEN;
}

double board_cvt_ratio(const board *b) { return board_ratio_for_position(board_position_adc(b), b->f.cfg.adc_bits); }

int board_plant_mode(const board *b) { return board_plant_mode_for_portb(b->out.portb); }

int board_set_gains(board *b, int kp, int ki_milli, int kd) {
  const int lo = -32768, hi = 32767;
  if (kp < lo || kp > hi || ki_milli < lo || ki_milli > hi || kd < lo || kd > hi) return -1;
  b->f.cfg.gains.kp = (int16_t)kp;
  b->f.cfg.gains.ki_milli = (int16_t)ki_milli;
  b->f.cfg.gains.kd = (int16_t)kd;
  return 0;
}

int board_gain_kp(const board *b) { return b->f.cfg.gains.kp; }
int board_gain_ki_milli(const board *b) { return b->f.cfg.gains.ki_milli; }
int board_gain_kd(const board *b) { return b->f.cfg.gains.kd; }

uint32_t board_rx_bad(const board *b) {
  const uint64_t sum = (uint64_t)pr_rx_bad(&b->rx) + b->keys_refused;
  return sum > 65535 ? 65535u : (uint32_t)sum;
}

uint32_t board_rx_lines_ok(const board *b) { return b->rx.lines_ok; }
