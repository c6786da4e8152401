/*
 * protocol.c — serial protocols EB1 and EB2, board side (docs/serial-protocol.md, protocol.h).
 * One table describes every message's fields; the parser, the range checks and the
 * formatter all read it, so they cannot disagree. No I/O, no allocation, no mutable globals.
 */
#include "protocol.h"

#include <string.h>

/* ---- The message table ---------------------------------------------------- */

typedef enum {
  F_INT,    /* decimal, lo..hi */
  F_U32,    /* decimal 0..2^32−1, held in an int32's bits */
  F_BITS,   /* decimal, 8 or 10 */
  F_HEX2,   /* two upper-case hex digits */
  F_TEXT,   /* percent-encoded text, at most hi decoded bytes (into msg.text) */
  F_KEY,    /* percent-encoded, one of 0-9 * # */
  F_SOURCE, /* L or R */
  F_MODE,   /* OFF POWER REGEN */
  F_SCREEN  /* MAIN GEAR */
} fkind;

typedef struct {
  fkind kind;
  int64_t lo, hi;
} fspec;

enum { MAX_FIELDS = 8 };

typedef struct {
  char type;
  int nmin, nmax; /* wire fields */
  int nints;      /* ints a decoded message carries */
  fspec f[MAX_FIELDS];
} tspec;

#define I16_LO (-32768)
#define I16_HI 32767
#define ADC_HI 1023

static const tspec TYPES[] = {
    {'H', 4, 4, 3, {{F_INT, 1, INT32_MAX}, {F_TEXT, 0, PR_TEXT_MAX}, {F_BITS, 8, 10}, {F_INT, 1, 65535}}},
    {'L', 2, 2, 1, {{F_INT, 0, 1}, {F_TEXT, 0, PR_LCD_TEXT_MAX}}},
    {'K', 1, 2, 2, {{F_KEY, 0, 0}, {F_SOURCE, 0, 0}}},
    {'M', 4, 4, 4, {{F_MODE, 0, 2}, {F_HEX2, 0, 255}, {F_SCREEN, 0, 1}, {F_INT, 0, 1}}},
    {'G', 3, 3, 3, {{F_INT, 1, 9}, {F_INT, 0, ADC_HI}, {F_INT, 0, ADC_HI}}},
    {'T',
     7,
     7,
     7,
     {{F_INT, 0, 65535},
      {F_U32, 0, 4294967295LL},
      {F_INT, 0, ADC_HI},
      {F_INT, 0, ADC_HI},
      {F_INT, 0, INT32_MAX},
      {F_INT, 0, ADC_HI},
      {F_INT, 0, 65535}}},
    {'Q', 0, 0, 0, {{F_INT, 0, 0}}},
    {'P', 3, 3, 3, {{F_INT, I16_LO, I16_HI}, {F_INT, I16_LO, I16_HI}, {F_INT, I16_LO, I16_HI}}},
    {'V', 1, 1, 1, {{F_INT, 1, INT32_MAX}}},
};
enum { NTYPES = (int)(sizeof TYPES / sizeof TYPES[0]) };

static const char *const MODE_NAMES[] = {"OFF", "POWER", "REGEN"};
static const char *const SCREEN_NAMES[] = {"MAIN", "GEAR"};
static const char HEX[] = "0123456789ABCDEF";
static const char KEYS[] = "0123456789*#";

static const tspec *find_type(char t) {
  for (int i = 0; i < NTYPES; ++i)
    if (TYPES[i].type == t) return &TYPES[i];
  return 0;
}

/* ---- Small helpers ------------------------------------------------------- */

static int hex_value(int c) { /* upper-case only; −1 otherwise */
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

static int is_key(int c) { return c != 0 && memchr(KEYS, c, sizeof KEYS - 1) != 0; }

/* A byte a text field must escape. */
static int needs_escape(unsigned char c) {
  return c < 0x20 || c > 0x7E || c == '$' || c == '*' || c == ',' || c == '%' || c == '<' || c == '>';
}

static int token_index(const char *s, int n, const char *const *names, int count) {
  for (int i = 0; i < count; ++i) {
    int len = (int)strlen(names[i]);
    if (len == n && memcmp(s, names[i], (size_t)n) == 0) return i;
  }
  return -1;
}

/* CRC-16/CCITT-FALSE, bit by bit (what a PIC computes without a table). */
uint16_t pr_crc16(const uint8_t *bytes, int n) {
  unsigned crc = 0xFFFFu;
  for (int i = 0; i < n; ++i) {
    crc ^= (unsigned)bytes[i] << 8;
    for (int k = 0; k < 8; ++k) crc = (crc & 0x8000u) ? ((crc << 1) ^ 0x1021u) & 0xFFFFu : (crc << 1) & 0xFFFFu;
  }
  return (uint16_t)crc;
}

static unsigned xor8(const char *p, int n) {
  unsigned ck = 0;
  for (int i = 0; i < n; ++i) ck ^= (unsigned char)p[i];
  return ck;
}

/* ---- Parsing one field ----------------------------------------------------- */

/* The parsers below return PASS or a pr_drop (PR_DROP_CHECKSUM is 0, so "ok" cannot be 0). */
enum { PASS = -1 };

/* '-'? digit+, at most 11 characters; *v the value. */
static int parse_int(const char *s, int n, int64_t *v) {
  if (n < 1 || n > 11) return PR_DROP_SYNTAX;
  int i = 0, neg = 0;
  if (s[0] == '-') neg = 1, i = 1;
  if (i == n) return PR_DROP_SYNTAX;
  int64_t x = 0;
  for (; i < n; ++i) {
    if (s[i] < '0' || s[i] > '9') return PR_DROP_SYNTAX;
    x = x * 10 + (s[i] - '0'); /* ≤ 11 digits: no overflow */
  }
  *v = neg ? -x : x;
  return PASS;
}

/* Decodes a percent-encoded field into out (max + 1 bytes: at most max decoded bytes and a NUL);
 * *len the decoded length. Syntax faults anywhere in the field win over range faults. */
static int decode_text(const char *s, int n, char *out, int max, int *len) {
  int k = 0, range = 0;
  for (int i = 0; i < n; ++i) {
    unsigned char c = (unsigned char)s[i];
    if (c == '%') {
      if (i + 2 >= n) return PR_DROP_SYNTAX;
      int hi = hex_value(s[i + 1]), lo = hex_value(s[i + 2]);
      if (hi < 0 || lo < 0) return PR_DROP_SYNTAX;
      c = (unsigned char)(hi * 16 + lo);
      i += 2;
      if (c == 0) range = 1;
    } else if (needs_escape(c)) {
      return PR_DROP_SYNTAX;
    }
    if (k < max)
      out[k] = (char)c;
    else
      range = 1;
    ++k;
  }
  if (k <= max) out[k] = 0;
  *len = k;
  return range ? PR_DROP_RANGE : PASS;
}

static int parse_field(const fspec *f, const char *s, int n, pr_msg *m) {
  int64_t v = 0;
  int r, len;
  switch (f->kind) {
  case F_INT:
  case F_U32:
  case F_BITS:
    if ((r = parse_int(s, n, &v)) != PASS) return r;
    if (v < f->lo || v > f->hi) return PR_DROP_RANGE;
    if (f->kind == F_BITS && v != 8 && v != 10) return PR_DROP_RANGE;
    if (f->kind == F_U32 && v > INT32_MAX) v -= 4294967296LL;
    m->ints[m->nints++] = (int32_t)v;
    return PASS;
  case F_HEX2: {
    if (n != 2) return PR_DROP_SYNTAX;
    int hi = hex_value(s[0]), lo = hex_value(s[1]);
    if (hi < 0 || lo < 0) return PR_DROP_SYNTAX;
    m->ints[m->nints++] = hi * 16 + lo;
    return PASS;
  }
  case F_TEXT:
    return decode_text(s, n, m->text, (int)f->hi, &len);
  case F_KEY: {
    char key[2];
    if ((r = decode_text(s, n, key, 1, &len)) != PASS) return r;
    if (len != 1 || !is_key((unsigned char)key[0])) return PR_DROP_RANGE;
    m->ints[m->nints++] = (unsigned char)key[0];
    return PASS;
  }
  case F_SOURCE:
    if (n != 1 || (s[0] != 'L' && s[0] != 'R')) return PR_DROP_RANGE;
    m->ints[m->nints++] = s[0];
    return PASS;
  case F_MODE:
    if ((r = token_index(s, n, MODE_NAMES, 3)) < 0) return PR_DROP_RANGE;
    m->ints[m->nints++] = r;
    return PASS;
  case F_SCREEN:
    if ((r = token_index(s, n, SCREEN_NAMES, 2)) < 0) return PR_DROP_RANGE;
    m->ints[m->nints++] = r;
    return PASS;
  }
  return PR_DROP_SYNTAX;
}

/* ---- Parsing one line ------------------------------------------------------ */

static int parse(const char *line, int len, int accept, pr_msg *m, int *framing) {
  if (!line || len < 1) return PR_DROP_SYNTAX;
  if (len > PR_LINE_MAX - 2) return PR_DROP_TOO_LONG;
  /* Frame: '$', printable body, the first '*', exactly two checksum bytes. */
  if (line[0] != '$') return PR_DROP_SYNTAX;
  int star = -1;
  for (int i = 1; i < len; ++i) {
    unsigned char c = (unsigned char)line[i];
    if (c == '*') {
      star = i;
      break;
    }
    if (c < 0x20 || c > 0x7E) return PR_DROP_SYNTAX;
  }
  if (star < 0) return PR_DROP_SYNTAX;
  const int frame = len - star == 3 ? PR_FRAME_EB1 : len - star == 7 ? PR_FRAME_EB2 : 0;
  /* An EB1-only receiver sees an EB2 check as the wrong length, as EB1 always did. */
  if (!frame || (frame == PR_FRAME_EB2 && !(accept & PR_FRAME_EB2))) return PR_DROP_SYNTAX;
  if (!(accept & frame)) return PR_DROP_CHECKSUM; /* the XOR alone where the CRC is required */
  const unsigned ck = xor8(line + 1, star - 1);
  if (line[star + 1] != HEX[ck >> 4] || line[star + 2] != HEX[ck & 15]) return PR_DROP_CHECKSUM;
  if (frame == PR_FRAME_EB2) {
    const unsigned crc = pr_crc16((const uint8_t *)line + 1, star - 1);
    for (int k = 0; k < 4; ++k)
      if (line[star + 3 + k] != HEX[(crc >> (12 - 4 * k)) & 15]) return PR_DROP_CHECKSUM;
  }
  /* Header: "EB", the type letter, then ',' or the '*'. */
  if (star < 4 || line[1] != 'E' || line[2] != 'B' || line[3] < 'A' || line[3] > 'Z') return PR_DROP_SYNTAX;
  if (star > 4 && line[4] != ',') return PR_DROP_SYNTAX;
  const tspec *t = find_type(line[3]);
  if (!t) return PR_DROP_UNKNOWN_TYPE;
  int nfields = 0;
  for (int i = 4; i < star; ++i) nfields += line[i] == ',';
  if (nfields < t->nmin || nfields > t->nmax) return PR_DROP_FIELD_COUNT;
  memset(m, 0, sizeof *m);
  m->type = t->type;
  int pos = 5; /* first byte of the field */
  for (int k = 0; k < nfields; ++k) {
    int end = pos;
    while (end < star && line[end] != ',') ++end;
    int r = parse_field(&t->f[k], line + pos, end - pos, m);
    if (r != PASS) return r;
    pos = end + 1;
  }
  if (t->type == 'K' && m->nints == 1) m->ints[m->nints++] = 0; /* no source */
  *framing = frame;
  return PASS;
}

int pr_parse_frame(const char *line, int len, int accept, pr_msg *m, pr_drop *why, int *framing) {
  pr_msg tmp;
  int frame = 0;
  int r = parse(line, len, accept, &tmp, &frame);
  if (r != PASS) {
    if (why) *why = (pr_drop)r;
    return 0;
  }
  if (m) memcpy(m, &tmp, sizeof tmp);
  if (framing) *framing = frame;
  return 1;
}

int pr_parse_line(const char *line, int len, pr_msg *m, pr_drop *why) {
  return pr_parse_frame(line, len, PR_FRAME_ANY, m, why, NULL);
}

/* ---- Receiver ---------------------------------------------------------------- */

static void bump(uint32_t *c) {
  if (*c < UINT32_MAX) ++*c;
}

void pr_rx_init(pr_rx *rx) {
  memset(rx, 0, sizeof *rx);
  rx->accept = PR_FRAME_ANY;
}

void pr_rx_refuse(pr_rx *rx, pr_drop why) {
  if ((int)why >= 0 && why < PR_NDROP) bump(&rx->drops[why]);
}

int pr_rx_byte(pr_rx *rx, uint8_t byte, pr_msg *m) {
  if (byte == '$') {
    if (rx->open) bump(&rx->drops[rx->overflow ? PR_DROP_TOO_LONG : PR_DROP_SYNTAX]);
    rx->open = 1;
    rx->overflow = 0;
    rx->buf[0] = '$';
    rx->n = 1;
    return 0;
  }
  if (!rx->open) return 0;
  if (byte == '\n') {
    int n = rx->n, overflow = rx->overflow;
    rx->open = 0;
    rx->overflow = 0;
    rx->n = 0;
    if (overflow) {
      bump(&rx->drops[PR_DROP_TOO_LONG]);
      return 0;
    }
    if (n > 0 && rx->buf[n - 1] == '\r') --n;
    pr_msg tmp;
    pr_drop why = PR_DROP_SYNTAX;
    int frame = 0;
    if (!pr_parse_frame((const char *)rx->buf, n, rx->accept, &tmp, &why, &frame)) {
      bump(&rx->drops[why]);
      return 0;
    }
    rx->framing = frame;
    bump(&rx->lines_ok);
    if (m) memcpy(m, &tmp, sizeof tmp);
    return 1;
  }
  if (rx->overflow) return 0;
  if (rx->n < PR_LINE_MAX)
    rx->buf[rx->n++] = byte;
  else
    rx->overflow = 1;
  return 0;
}

uint32_t pr_rx_bad(const pr_rx *rx) {
  uint64_t sum = 0;
  for (int i = 0; i < PR_NDROP; ++i) sum += rx->drops[i];
  return sum > 65535 ? 65535u : (uint32_t)sum;
}

const char *pr_drop_name(int why) {
  static const char *const NAMES[PR_NDROP] = {"checksum", "unknown-type", "field-count",
                                              "range",    "syntax",       "too-long"};
  return why >= 0 && why < PR_NDROP ? NAMES[why] : "invalid";
}

/* ---- Formatter ------------------------------------------------------------- */

typedef struct {
  char b[PR_LINE_MAX];
  int n, over;
} sink;

static void put(sink *s, char c) {
  if (s->n < PR_LINE_MAX)
    s->b[s->n++] = c;
  else
    s->over = 1;
}

static void put_str(sink *s, const char *str) {
  while (*str) put(s, *str++);
}

static void put_int(sink *s, int64_t v) {
  char d[24];
  int k = 0;
  uint64_t u = v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
  if (v < 0) put(s, '-');
  do {
    d[k++] = (char)('0' + (int)(u % 10));
    u /= 10;
  } while (u);
  while (k) put(s, d[--k]);
}

static void put_text_byte(sink *s, unsigned char c) {
  if (needs_escape(c)) {
    put(s, '%');
    put(s, HEX[c >> 4]);
    put(s, HEX[c & 15]);
  } else {
    put(s, (char)c);
  }
}

/* strlen bounded by PR_TEXT_MAX + 1 (the array); −1 when no NUL is within it. */
static int text_len(const pr_msg *m) {
  for (int i = 0; i <= PR_TEXT_MAX; ++i)
    if (m->text[i] == 0) return i;
  return -1;
}

int pr_format(const pr_msg *m, char *out, int cap) { return pr_format_frame(m, PR_FRAME_EB1, out, cap); }

int pr_format_frame(const pr_msg *m, int framing, char *out, int cap) {
  if (!m || !out || cap < 1 || (framing != PR_FRAME_EB1 && framing != PR_FRAME_EB2)) return -1;
  const tspec *t = find_type(m->type);
  if (!t) return -1;
  int nf = t->nmax;
  if (m->nints != t->nints) {
    if (!(t->type == 'K' && m->nints == 1)) return -1;
  }
  if (t->type == 'K' && (m->nints == 1 || m->ints[1] == 0)) nf = 1;
  sink s = {{0}, 0, 0};
  put_str(&s, "$EB");
  put(&s, t->type);
  int ii = 0;
  for (int k = 0; k < nf; ++k) {
    const fspec *f = &t->f[k];
    put(&s, ',');
    if (f->kind == F_TEXT) {
      int len = text_len(m);
      if (len < 0 || len > f->hi) return -1;
      for (int i = 0; i < len; ++i) put_text_byte(&s, (unsigned char)m->text[i]);
      continue;
    }
    int32_t v = m->ints[ii++];
    switch (f->kind) {
    case F_INT:
    case F_BITS:
      if (v < f->lo || v > f->hi || (f->kind == F_BITS && v != 8 && v != 10)) return -1;
      put_int(&s, v);
      break;
    case F_U32:
      put_int(&s, (int64_t)(uint32_t)v);
      break;
    case F_HEX2:
      if (v < 0 || v > 255) return -1;
      put(&s, HEX[v >> 4]);
      put(&s, HEX[v & 15]);
      break;
    case F_KEY:
      if (v < 0 || v > 255 || !is_key(v)) return -1;
      put_text_byte(&s, (unsigned char)v);
      break;
    case F_SOURCE:
      if (v != 'L' && v != 'R') return -1;
      put(&s, (char)v);
      break;
    case F_MODE:
      if (v < 0 || v > 2) return -1;
      put_str(&s, MODE_NAMES[v]);
      break;
    case F_SCREEN:
      if (v < 0 || v > 1) return -1;
      put_str(&s, SCREEN_NAMES[v]);
      break;
    case F_TEXT:
      break;
    }
  }
  const int body = s.n > PR_LINE_MAX ? PR_LINE_MAX : s.n;
  const unsigned ck = xor8(s.b + 1, body - 1);
  const unsigned crc = pr_crc16((const uint8_t *)s.b + 1, body - 1);
  put(&s, '*');
  put(&s, HEX[ck >> 4]);
  put(&s, HEX[ck & 15]);
  if (framing == PR_FRAME_EB2)
    for (int k = 0; k < 4; ++k) put(&s, HEX[(crc >> (12 - 4 * k)) & 15]);
  put(&s, '\r');
  put(&s, '\n');
  if (s.over || s.n + 1 > cap) return -1;
  memcpy(out, s.b, (size_t)s.n);
  out[s.n] = 0;
  return s.n;
}
