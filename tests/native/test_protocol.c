/*
 * C unit tests of native/protocol.c (serial protocol EB1, docs/serial-protocol.md):
 * the golden lines of tests/fixtures/serial/golden.txt (decoded form, drop reason, and
 * pr_format reproducing every ok line byte for byte), the receiver on split, noisy and
 * overlong streams, drop counters, the field rules protocol.h documents, and a seeded
 * format → parse round trip. Run from native/ (the Makefile does) or pass the fixture
 * path as argv[1]. Prints "N passed, N failed" and exits non-zero on any failure.
 */
#include "protocol.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

/* ---- Helpers ----------------------------------------------------------------- */

static uint64_t rng_state;
static uint64_t rnd(void) { /* splitmix64 */
  uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
static int64_t rnd_in(int64_t lo, int64_t hi) { /* lo..hi, the ends often */
  uint64_t r = rnd();
  if (r % 8 == 0) return lo;
  if (r % 8 == 1) return hi;
  return lo + (int64_t)((rnd() % (uint64_t)(hi - lo + 1)));
}

/* "$" body "*" CK, NUL-terminated, into out. */
static const char *mkline(const char *body, char *out) {
  unsigned ck = 0;
  for (const char *p = body; *p; ++p) ck ^= (unsigned char)*p;
  sprintf(out, "$%s*%02X", body, ck);
  return out;
}

/* Field by field (struct padding is not a value). */
static int msg_equal(const pr_msg *a, const pr_msg *b) {
  return a->type == b->type && a->nints == b->nints && memcmp(a->ints, b->ints, sizeof a->ints) == 0 &&
         memcmp(a->text, b->text, sizeof a->text) == 0;
}

/* The fixture's decoded form. */
static void render(const pr_msg *m, char *out, size_t cap) {
  static const char *const modes[] = {"OFF", "POWER", "REGEN"}, *const screens[] = {"MAIN", "GEAR"};
  const int32_t *v = m->ints;
  switch (m->type) {
  case 'H':
    snprintf(out, cap, "hello version=%d board='%s' adc_bits=%d period_ms=%d", (int)v[0], m->text, (int)v[1],
             (int)v[2]);
    break;
  case 'L':
    snprintf(out, cap, "lcd row=%d text='%s'", (int)v[0], m->text);
    break;
  case 'K':
    if (v[1])
      snprintf(out, cap, "key key='%c' source=%c", (char)v[0], (char)v[1]);
    else
      snprintf(out, cap, "key key='%c'", (char)v[0]);
    break;
  case 'M':
    snprintf(out, cap, "mode mode=%s portb=0x%02X screen=%s wait=%d", v[0] >= 0 && v[0] < 3 ? modes[v[0]] : "?",
             (unsigned)v[1], v[2] >= 0 && v[2] < 2 ? screens[v[2]] : "?", (int)v[3]);
    break;
  case 'G':
    snprintf(out, cap, "gear gear=%d setpoint_adc=%d position_adc=%d", (int)v[0], (int)v[1], (int)v[2]);
    break;
  case 'T':
    snprintf(out, cap, "telemetry seq=%d t_ms=%lu vbat_adc=%d ibat_adc=%d hall_period_us=%d pot_adc=%d rx_bad=%d",
             (int)v[0], (unsigned long)(uint32_t)v[1], (int)v[2], (int)v[3], (int)v[4], (int)v[5], (int)v[6]);
    break;
  case 'Q':
    snprintf(out, cap, "query");
    break;
  case 'P':
    snprintf(out, cap, "pid kp=%d ki_milli=%d kd=%d", (int)v[0], (int)v[1], (int)v[2]);
    break;
  case 'V':
    snprintf(out, cap, "versions max_version=%d", (int)v[0]);
    break;
  default:
    snprintf(out, cap, "type %c?", m->type);
  }
}

/* Feeds n bytes; keeps up to max decoded messages; returns how many lines were read. */
static int feed(pr_rx *rx, const void *bytes, size_t n, pr_msg *msgs, int max) {
  const uint8_t *p = bytes;
  int got = 0;
  for (size_t i = 0; i < n; ++i) {
    pr_msg m;
    if (pr_rx_byte(rx, p[i], &m)) {
      if (got < max) msgs[got] = m;
      ++got;
    }
  }
  return got;
}
static int feed_str(pr_rx *rx, const char *s, pr_msg *msgs, int max) { return feed(rx, s, strlen(s), msgs, max); }

static int reason_by_name(const char *name) {
  for (int i = 0; i < PR_NDROP; ++i)
    if (strcmp(pr_drop_name(i), name) == 0) return i;
  return -1;
}

/* ---- The golden fixture ------------------------------------------------------- */

enum { MAX_GOLDEN = 64, GLEN = 256 };
typedef struct {
  char line[GLEN];
  char decoded[GLEN];
  int reason; /* −1 for an ok line */
} golden;
static golden G[MAX_GOLDEN];
static int ngolden;

static int load_golden(const char *path) {
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  char buf[1024];
  while (fgets(buf, sizeof buf, f)) {
    size_t n = strlen(buf);
    while (n && (buf[n - 1] == '\n' || buf[n - 1] == '\r')) buf[--n] = 0;
    if (!n || buf[0] == '#') continue;
    if (ngolden == MAX_GOLDEN) break;
    golden *g = &G[ngolden];
    memset(g, 0, sizeof *g);
    if (strncmp(buf, "ok ", 3) == 0) {
      const char *line = buf + 3, *star = strchr(line, '*'), *bar = strstr(star ? star : line, " | ");
      CHECK(bar != NULL, "fixture ok line without ' | ': %s", buf);
      if (!bar) continue;
      g->reason = -1;
      snprintf(g->line, GLEN, "%.*s", (int)(bar - line), line);
      snprintf(g->decoded, GLEN, "%s", bar + 3);
    } else if (strncmp(buf, "bad ", 4) == 0) {
      const char *reason = buf + 4, *sp = strchr(reason, ' ');
      CHECK(sp != NULL, "fixture bad line without a line: %s", buf);
      if (!sp) continue;
      char name[32];
      snprintf(name, sizeof name, "%.*s", (int)(sp - reason), reason);
      g->reason = reason_by_name(name);
      CHECK(g->reason >= 0, "fixture names an unknown reason '%s'", name);
      snprintf(g->line, GLEN, "%s", sp + 1);
    } else {
      CHECK(0, "fixture line neither ok nor bad: %s", buf);
      continue;
    }
    ++ngolden;
  }
  fclose(f);
  return 1;
}

static void test_golden(void) {
  int nok = 0, nbad = 0, seen[PR_NDROP] = {0};
  for (int i = 0; i < ngolden; ++i) {
    const golden *g = &G[i];
    int len = (int)strlen(g->line);
    pr_msg m;
    pr_drop why = PR_NDROP;
    int ok = pr_parse_line(g->line, len, &m, &why);
    /* The receiver, with "\r\n" and with a bare "\n". */
    for (int crlf = 0; crlf < 2; ++crlf) {
      char wire[GLEN + 4];
      snprintf(wire, sizeof wire, "%s%s", g->line, crlf ? "\r\n" : "\n");
      pr_rx rx;
      pr_rx_init(&rx);
      pr_msg got[2];
      int n = feed_str(&rx, wire, got, 2);
      if (g->reason < 0) {
        CHECK(n == 1 && ok && msg_equal(&got[0], &m) && pr_rx_bad(&rx) == 0, "receiver reads '%s' (crlf %d): %d",
              g->line, crlf, n);
      } else {
        CHECK(n == 0 && rx.drops[g->reason] == 1 && pr_rx_bad(&rx) == 1 && rx.lines_ok == 0,
              "receiver drops '%s' as %s (crlf %d): n %d, bad %u", g->line, pr_drop_name(g->reason), crlf, n,
              (unsigned)pr_rx_bad(&rx));
      }
    }
    if (g->reason < 0) {
      ++nok;
      CHECK(ok, "ok line parses: %s (dropped: %s)", g->line, ok ? "" : pr_drop_name((int)why));
      if (!ok) continue;
      char r[GLEN];
      render(&m, r, sizeof r);
      CHECK(strcmp(r, g->decoded) == 0, "decoded form of %s\n  got  %s\n  want %s", g->line, r, g->decoded);
      char out[PR_LINE_MAX + 1], want[GLEN + 4];
      int fl = pr_format(&m, out, sizeof out);
      snprintf(want, sizeof want, "%s\r\n", g->line);
      CHECK(fl == (int)strlen(want) && strcmp(out, want) == 0, "pr_format reproduces %s: got '%s' (%d)", g->line,
            fl > 0 ? out : "", fl);
    } else {
      ++nbad;
      ++seen[g->reason];
      CHECK(!ok && why == (pr_drop)g->reason, "bad line %s dropped as %s, got %s", g->line,
            pr_drop_name(g->reason), ok ? "accepted" : pr_drop_name((int)why));
    }
  }
  CHECK(nok >= 13 && nbad >= 13, "fixture read: %d ok, %d bad lines", nok, nbad);
  for (int r = 0; r < PR_NDROP; ++r) CHECK(seen[r] > 0, "fixture covers reason %s", pr_drop_name(r));
}

/* ---- Streams ------------------------------------------------------------------ */

/* All golden lines as one stream, split at every byte boundary: the same lines read, the same drops. */
static void test_split_everywhere(void) {
  static char stream[8192];
  size_t n = 0;
  int want_ok = 0;
  uint32_t want_drops[PR_NDROP] = {0};
  pr_msg want[MAX_GOLDEN];
  for (int i = 0; i < ngolden; ++i) {
    n += (size_t)snprintf(stream + n, sizeof stream - n, "%s\r\n", G[i].line);
    if (G[i].reason < 0) {
      pr_parse_line(G[i].line, (int)strlen(G[i].line), &want[want_ok], NULL);
      ++want_ok;
    } else {
      ++want_drops[G[i].reason];
    }
  }
  int bad = 0;
  for (size_t k = 0; k <= n; ++k) {
    pr_rx rx;
    pr_rx_init(&rx);
    pr_msg got[MAX_GOLDEN];
    int a = feed(&rx, stream, k, got, MAX_GOLDEN);
    int b = feed(&rx, stream + k, n - k, got + (a < MAX_GOLDEN ? a : MAX_GOLDEN), MAX_GOLDEN - a);
    int same = a + b == want_ok && memcmp(rx.drops, want_drops, sizeof want_drops) == 0;
    for (int i = 0; same && i < want_ok; ++i) same = msg_equal(&got[i], &want[i]);
    bad += !same;
  }
  CHECK(bad == 0, "golden stream split at each of %zu boundaries reads %d lines and the same drops: %d splits differ",
        n + 1, want_ok, bad);
  /* Each ok line split at each of its boundaries, fed in two chunks. */
  int lines = 0;
  bad = 0;
  for (int i = 0; i < ngolden; ++i) {
    if (G[i].reason >= 0) continue;
    char wire[GLEN + 4];
    int len = snprintf(wire, sizeof wire, "%s\r\n", G[i].line);
    for (int k = 0; k <= len; ++k) {
      pr_rx rx;
      pr_rx_init(&rx);
      pr_msg m[2];
      int a = feed(&rx, wire, (size_t)k, m, 2);
      int b = feed(&rx, wire + k, (size_t)(len - k), m + a, 2 - a);
      bad += !(a + b == 1 && pr_rx_bad(&rx) == 0);
      ++lines;
    }
  }
  CHECK(bad == 0, "every ok line split at every byte (%d splits) reads once: %d differ", lines, bad);
}

static const char *const VALID = "$EBG,3,100,100*5F\r\n";

static void test_garbage(void) {
  pr_rx rx;
  pr_msg m[4];
  pr_rx_init(&rx);
  int n = feed_str(&rx, "hello\r\n\n**,,%%zz*5F\x01\xff", m, 4);
  n += feed_str(&rx, VALID, m + n, 4 - n);
  CHECK(n == 1 && m[0].type == 'G' && m[0].ints[0] == 3 && pr_rx_bad(&rx) == 0,
        "garbage with no '$' before a line is ignored uncounted: %d lines, bad %u", n, (unsigned)pr_rx_bad(&rx));
  n = feed_str(&rx, "\r\nnoise between\n lines *00\n", m, 4);
  n += feed_str(&rx, "$EBQ*56\r\n", m + n, 4 - n);
  CHECK(n == 1 && m[0].type == 'Q' && rx.lines_ok == 2 && pr_rx_bad(&rx) == 0, "garbage between lines: %d", n);

  /* A '$' inside garbage opens a line the next '$' discards (counted as syntax). */
  pr_rx_init(&rx);
  n = feed_str(&rx, "xx$EBG,3,1", m, 4);
  n += feed_str(&rx, VALID, m + n, 4 - n);
  CHECK(n == 1 && m[0].type == 'G' && rx.drops[PR_DROP_SYNTAX] == 1 && pr_rx_bad(&rx) == 1,
        "a '$' in garbage: the next line is read, the fragment counted as syntax: %d lines, syntax %u", n,
        (unsigned)rx.drops[PR_DROP_SYNTAX]);
  pr_rx_init(&rx);
  n = feed_str(&rx, "$$$$", m, 4);
  n += feed_str(&rx, "$EBK,2,R*2C\n", m + n, 4 - n);
  CHECK(n == 1 && m[0].type == 'K' && rx.drops[PR_DROP_SYNTAX] == 4, "runs of '$': %d, syntax %u", n,
        (unsigned)rx.drops[PR_DROP_SYNTAX]);
  /* A '$' in the middle of a valid line restarts it. */
  pr_rx_init(&rx);
  n = feed_str(&rx, "$EBG,3,$EBG,3,100,100*5F\r\n", m, 4);
  CHECK(n == 1 && rx.drops[PR_DROP_SYNTAX] == 1, "'$' restarts a line: %d", n);
  /* Garbage after a line's '*CK' before its '\n' drops it; the next line is still read. */
  pr_rx_init(&rx);
  n = feed_str(&rx, "$EBG,3,100,100*5Fxyz\r\n$EBG,3,100,100*5F\r\n", m, 4);
  CHECK(n == 1 && rx.drops[PR_DROP_SYNTAX] == 1, "trailing bytes after CK: %d", n);
}

static void test_overlong(void) {
  pr_rx rx;
  pr_msg m[4];
  char big[400];
  memset(big, 'A', sizeof big);
  big[0] = '$';
  big[sizeof big - 1] = 0;
  pr_rx_init(&rx);
  int n = feed_str(&rx, big, m, 4);
  CHECK(rx.n <= PR_LINE_MAX && rx.overflow, "an overlong line overflows without passing PR_LINE_MAX: n %d", rx.n);
  n += feed_str(&rx, "\r\n", m + n, 4 - n);
  n += feed_str(&rx, VALID, m + n, 4 - n);
  CHECK(n == 1 && m[0].type == 'G' && rx.drops[PR_DROP_TOO_LONG] == 1 && pr_rx_bad(&rx) == 1,
        "overlong line dropped whole, then a valid one read: %d lines, too-long %u", n,
        (unsigned)rx.drops[PR_DROP_TOO_LONG]);
  /* Overlong with no '\n': the valid line's own '$' ends it. */
  pr_rx_init(&rx);
  n = feed_str(&rx, big, m, 4);
  n += feed_str(&rx, VALID, m + n, 4 - n);
  CHECK(n == 1 && rx.drops[PR_DROP_TOO_LONG] == 1 && pr_rx_bad(&rx) == 1,
        "overlong line ended by the next '$': %d, too-long %u", n, (unsigned)rx.drops[PR_DROP_TOO_LONG]);
  /* An overlong line whose tail looks like a line: still one drop, the tail is not read. */
  pr_rx_init(&rx);
  char tail[600];
  snprintf(tail, sizeof tail, "%sEBG,3,100,100*5F\r\n%s", big, VALID);
  n = feed_str(&rx, tail, m, 4);
  CHECK(n == 1 && rx.drops[PR_DROP_TOO_LONG] == 1, "overlong line dropped up to its own newline: %d", n);

  /* The limit: 96 bytes with "\r\n" is read, 97 is not; a bare '\n' does not change the limit.
   * H with a 32-byte board name of which 23 bytes are escaped: 7 + 78 + 11 = 96. */
  pr_msg h;
  memset(&h, 0, sizeof h);
  h.type = 'H';
  h.nints = 3;
  h.ints[0] = 1, h.ints[1] = 10, h.ints[2] = 50;
  for (int i = 0; i < 32; ++i) h.text[i] = i < 23 ? '<' : 'b';
  char out[PR_LINE_MAX + 1];
  int len = pr_format(&h, out, sizeof out);
  CHECK(len == PR_LINE_MAX, "a 96-byte H formats: %d", len);
  for (int crlf = 0; crlf < 2 && len == PR_LINE_MAX; ++crlf) {
    pr_rx_init(&rx);
    n = feed(&rx, out, (size_t)(crlf ? len : len - 2), m, 4);
    if (!crlf) n += feed_str(&rx, "\n", m + n, 4 - n);
    CHECK(n == 1 && msg_equal(&m[0], &h) && pr_rx_bad(&rx) == 0, "a 96-byte line is read (crlf %d): %d", crlf, n);
  }
  h.ints[2] = 500; /* one more byte */
  CHECK(pr_format(&h, out, sizeof out) == -1, "a 97-byte H does not format");
  char line97[128];
  snprintf(line97, sizeof line97, "EBH,1,%s,10,500", "%3C%3C%3C%3C%3C%3C%3C%3C%3C%3C%3C%3C%3C%3C%3C%3C%3C%3C%3C%3C%3C%3C%3Cbbbbbbbbb");
  char wire[160];
  mkline(line97, wire);
  CHECK(strlen(wire) == 95, "constructed line is 95 bytes before CRLF: %zu", strlen(wire));
  pr_drop why = PR_NDROP;
  CHECK(!pr_parse_line(wire, (int)strlen(wire), NULL, &why) && why == PR_DROP_TOO_LONG, "97 bytes: too-long (%s)",
        pr_drop_name((int)why));
  for (int crlf = 0; crlf < 2; ++crlf) {
    pr_rx_init(&rx);
    n = feed_str(&rx, wire, m, 4);
    n += feed_str(&rx, crlf ? "\r\n" : "\n", m + n, 4 - n);
    CHECK(n == 0 && rx.drops[PR_DROP_TOO_LONG] == 1, "a 95-byte line is too long with or without CR (crlf %d)", crlf);
  }
}

static void test_cr_optional(void) {
  pr_rx rx;
  pr_msg m[4];
  pr_rx_init(&rx);
  int n = feed_str(&rx, "$EBG,3,100,100*5F\n$EBQ*56\r\n$EBK,#*43\n", m, 4);
  CHECK(n == 3 && m[0].type == 'G' && m[1].type == 'Q' && m[2].type == 'K' && pr_rx_bad(&rx) == 0,
        "CR optional: %d lines", n);
  pr_rx_init(&rx);
  n = feed_str(&rx, "$EBG,3,100,100*5F\r\r\n$EBG,3,100,\r100*5F\n$EBQ*56\r\n", m, 4);
  CHECK(n == 1 && m[0].type == 'Q' && rx.drops[PR_DROP_SYNTAX] == 2, "only one CR right before LF: %d, syntax %u",
        n, (unsigned)rx.drops[PR_DROP_SYNTAX]);
}

/* 1 MB of seeded noise, then a valid line. Every '$' opens a line that ends exactly once,
 * read or dropped, so lines read + drops = the '$' closed so far. */
enum { NOISE = 1 << 20 };
static uint8_t noise[NOISE];

/* kind 0: uniform bytes; 1: bytes from alphabet; 2: golden lines with random bytes changed. */
static void make_noise(int kind, const char *alphabet) {
  size_t na = alphabet ? strlen(alphabet) : 0;
  for (size_t i = 0; i < NOISE;) {
    uint64_t r = rnd();
    if (kind == 0) {
      noise[i++] = (uint8_t)r;
    } else if (kind == 1) {
      noise[i++] = (uint8_t)alphabet[r % na];
    } else {
      char wire[GLEN + 4];
      int len = snprintf(wire, sizeof wire, "%s\r\n", G[r % (uint64_t)ngolden].line);
      int flips = (int)(rnd() % 3);
      for (int k = 0; k < flips; ++k) wire[rnd() % (uint64_t)len] = alphabet[rnd() % na];
      for (int k = 0; k < len && i < NOISE; ++k) noise[i++] = (uint8_t)wire[k];
    }
  }
}

static void noise_then_valid(const char *what) {
  uint32_t dollars = 0;
  for (size_t i = 0; i < NOISE; ++i) dollars += noise[i] == '$';
  pr_rx rx;
  pr_rx_init(&rx);
  int maxn = 0, read = 0, unstable = 0;
  for (size_t i = 0; i < NOISE; ++i) {
    pr_msg m, back;
    if (pr_rx_byte(&rx, noise[i], &m)) {
      ++read;
      char out[PR_LINE_MAX + 1];
      int len = pr_format(&m, out, sizeof out);
      unstable += !(len > 2 && pr_parse_line(out, len - 2, &back, NULL) && msg_equal(&back, &m));
    }
    if (rx.n > maxn) maxn = rx.n;
  }
  CHECK(unstable == 0, "%s: every line read formats and parses back to itself (%d not)", what, unstable);
  uint64_t drops = 0;
  for (int r = 0; r < PR_NDROP; ++r) drops += rx.drops[r];
  CHECK(maxn <= PR_LINE_MAX, "%s: buffer stays within PR_LINE_MAX: %d", what, maxn);
  CHECK((uint64_t)rx.lines_ok == (uint64_t)read && (uint64_t)read + drops == (uint64_t)dollars - (rx.open ? 1 : 0),
        "%s: %u '$', %d read + %llu dropped (open %d)", what, (unsigned)dollars, read, (unsigned long long)drops,
        rx.open);
  pr_msg m[2];
  int n = feed_str(&rx, VALID, m, 2);
  CHECK(n == 1 && m[0].type == 'G' && m[0].ints[1] == 100, "%s: the valid line after 1 MB is read: %d", what, n);
  printf("  %s: 1 MB, %u '$': read %d, dropped", what, (unsigned)dollars, read);
  for (int r = 0; r < PR_NDROP; ++r) printf(" %s %u", pr_drop_name(r), (unsigned)rx.drops[r]);
  printf("\n");
}

static void test_noise(void) {
  const char *alphabet = "$$EB,,,**\r\n\n0123456789ABCDEF%%HLKMGTQPZ-<>a #";
  rng_state = 20240601;
  make_noise(0, NULL);
  noise_then_valid("random bytes");
  rng_state = 7;
  make_noise(1, alphabet);
  noise_then_valid("protocol-alphabet bytes");
  rng_state = 99;
  make_noise(2, alphabet);
  noise_then_valid("mutated golden lines");
}

/* Each bad golden line i repeated i + 1 times between ok lines: counters per reason exact. */
static void test_counters(void) {
  pr_rx rx;
  pr_rx_init(&rx);
  uint32_t want[PR_NDROP] = {0}, want_ok = 0;
  for (int i = 0; i < ngolden; ++i) {
    char wire[GLEN + 4];
    snprintf(wire, sizeof wire, "%s\r\n", G[i].line);
    int reps = G[i].reason < 0 ? 1 : i + 1;
    for (int k = 0; k < reps; ++k) feed_str(&rx, wire, NULL, 0);
    feed_str(&rx, VALID, NULL, 0);
    if (G[i].reason < 0)
      want_ok += 2;
    else
      want[G[i].reason] += (uint32_t)reps, want_ok += 1;
  }
  uint32_t sum = 0;
  for (int r = 0; r < PR_NDROP; ++r) {
    CHECK(rx.drops[r] == want[r], "drops %s: %u, want %u", pr_drop_name(r), (unsigned)rx.drops[r], (unsigned)want[r]);
    sum += want[r];
  }
  CHECK(rx.lines_ok == want_ok && pr_rx_bad(&rx) == sum, "lines_ok %u (want %u), rx_bad %u (want %u)",
        (unsigned)rx.lines_ok, (unsigned)want_ok, (unsigned)pr_rx_bad(&rx), (unsigned)sum);

  /* pr_rx_bad saturates at 65535; the counters themselves at UINT32_MAX. */
  pr_rx_init(&rx);
  for (int k = 0; k < 70000; ++k) feed_str(&rx, "$EBZ,1*40\n", NULL, 0);
  CHECK(rx.drops[PR_DROP_UNKNOWN_TYPE] == 70000 && pr_rx_bad(&rx) == 65535, "rx_bad saturates: %u, %u",
        (unsigned)rx.drops[PR_DROP_UNKNOWN_TYPE], (unsigned)pr_rx_bad(&rx));
  for (int r = 0; r < PR_NDROP; ++r) rx.drops[r] = UINT32_MAX;
  feed_str(&rx, "$EBG,3,100,100*5E\n", NULL, 0);
  CHECK(rx.drops[PR_DROP_CHECKSUM] == UINT32_MAX && pr_rx_bad(&rx) == 65535, "counters saturate, sum does not wrap");
  pr_msg m[1];
  CHECK(feed_str(&rx, VALID, m, 1) == 1, "saturated counters do not stop the receiver");
}

/* ---- The field rules of protocol.h ----------------------------------------------- */

typedef struct {
  const char *body; /* between '$' and '*' */
  int reason;       /* −1: accepted */
  int idx;          /* for accepted: ints[idx] == value (idx −1: text == str) */
  int64_t value;
  const char *str;
} rule_case;

#define OK(b, i, v) {b, -1, i, v, NULL}
#define OKT(b, s) {b, -1, -1, 0, s}
#define BAD(b, r) {b, r, 0, 0, NULL}

static const rule_case RULES[] = {
    /* integers */
    OK("EBG,03,0100,00100", 0, 3),
    OK("EBG,3,-0,100", 1, 0),
    OK("EBG,9,1023,0", 1, 1023),
    BAD("EBG,0,100,100", PR_DROP_RANGE),
    BAD("EBG,-1,100,100", PR_DROP_RANGE),
    BAD("EBG,3,1024,100", PR_DROP_RANGE),
    BAD("EBG,3,100,-1", PR_DROP_RANGE),
    BAD("EBG,+3,100,100", PR_DROP_SYNTAX),
    BAD("EBG,,100,100", PR_DROP_SYNTAX),
    BAD("EBG,-,100,100", PR_DROP_SYNTAX),
    BAD("EBG,3 ,100,100", PR_DROP_SYNTAX),
    BAD("EBG,3,100,000000000100", PR_DROP_SYNTAX), /* 12 characters */
    BAD("EBG,3,100,99999999999", PR_DROP_RANGE),   /* 11: syntax fine */
    BAD("EBG,3,100,", PR_DROP_SYNTAX),
    BAD("EBG,x,1000,100", PR_DROP_SYNTAX), /* first faulty field decides */
    BAD("EBG,10,1x0,100", PR_DROP_RANGE),
    /* T */
    OK("EBT,65535,4294967295,0,1023,2147483647,512,65535", 1, -1),
    OK("EBT,0,2147483648,0,0,0,0,0", 1, INT32_MIN),
    OK("EBT,0,2147483647,0,0,0,0,0", 1, INT32_MAX),
    OK("EBT,0,0,0,0,2147483647,0,0", 4, INT32_MAX),
    BAD("EBT,65536,0,0,0,0,0,0", PR_DROP_RANGE),
    BAD("EBT,0,4294967296,0,0,0,0,0", PR_DROP_RANGE),
    BAD("EBT,0,-1,0,0,0,0,0", PR_DROP_RANGE),
    BAD("EBT,0,0,0,0,2147483648,0,0", PR_DROP_RANGE),
    BAD("EBT,0,0,0,0,0,0,65536", PR_DROP_RANGE),
    BAD("EBT,0,0,0,0,0,0", PR_DROP_FIELD_COUNT),
    /* H */
    OK("EBH,2,x,10,50", 0, 2),
    OK("EBH,1,,10,50", 1, 10),
    OKT("EBH,1,%41%7E,8,50", "A~"),
    OKT("EBH,1,12345678901234567890123456789012,8,50", "12345678901234567890123456789012"),
    BAD("EBH,1,123456789012345678901234567890123,8,50", PR_DROP_RANGE),
    BAD("EBH,0,x,8,50", PR_DROP_RANGE),
    BAD("EBH,1,x,9,50", PR_DROP_RANGE),
    BAD("EBH,1,x,8,0", PR_DROP_RANGE),
    BAD("EBH,1,x,8,65536", PR_DROP_RANGE),
    /* L and text */
    OKT("EBL,0,", ""),
    OKT("EBL,1,1234567890123456", "1234567890123456"),
    OKT("EBL,1,12345678901234567890123456789012", "12345678901234567890123456789012"),
    OKT("EBL,1,%25%2C%2A%24%3C%3E", "%,*$<>"),
    OKT("EBL,1,%C3%A9%7F%01", "\xc3\xa9\x7f\x01"),
    BAD("EBL,1,123456789012345678901234567890123", PR_DROP_RANGE),
    BAD("EBL,1,a%00b", PR_DROP_RANGE),
    BAD("EBL,1,<b>", PR_DROP_SYNTAX),
    BAD("EBL,1,a>", PR_DROP_SYNTAX),
    BAD("EBL,1,a%2a", PR_DROP_SYNTAX),
    BAD("EBL,1,a%2", PR_DROP_SYNTAX),
    BAD("EBL,1,a%", PR_DROP_SYNTAX),
    BAD("EBL,1,$a", PR_DROP_SYNTAX),
    BAD("EBL,1,12345678901234567%zz", PR_DROP_SYNTAX), /* syntax wins over range within a field */
    BAD("EBL,1", PR_DROP_FIELD_COUNT),
    BAD("EBL,1,a,b", PR_DROP_FIELD_COUNT),
    /* K */
    OK("EBK,0", 1, 0),
    OK("EBK,9,L", 1, 'L'),
    OK("EBK,%23", 0, '#'),
    OK("EBK,%2A", 0, '*'),
    BAD("EBK,%2A,X", PR_DROP_RANGE),
    BAD("EBK,12", PR_DROP_RANGE),
    BAD("EBK,", PR_DROP_RANGE),
    BAD("EBK,1,", PR_DROP_RANGE),
    BAD("EBK,1,LR", PR_DROP_RANGE),
    BAD("EBK,%2a", PR_DROP_SYNTAX),
    BAD("EBK,1,R,x", PR_DROP_FIELD_COUNT),
    BAD("EBK", PR_DROP_FIELD_COUNT),
    /* M */
    OK("EBM,REGEN,1F,GEAR,1", 0, 2),
    OK("EBM,REGEN,1F,GEAR,1", 1, 0x1F),
    OK("EBM,REGEN,1F,GEAR,1", 2, 1),
    OK("EBM,OFF,00,MAIN,0", 1, 0),
    BAD("EBM,off,FF,MAIN,0", PR_DROP_RANGE),
    BAD("EBM,OFFF,FF,MAIN,0", PR_DROP_RANGE),
    BAD("EBM,OFF,ff,MAIN,0", PR_DROP_SYNTAX),
    BAD("EBM,OFF,F,MAIN,0", PR_DROP_SYNTAX),
    BAD("EBM,OFF,0FF,MAIN,0", PR_DROP_SYNTAX),
    BAD("EBM,OFF,FF,Main,0", PR_DROP_RANGE),
    BAD("EBM,OFF,FF,MAIN,2", PR_DROP_RANGE),
    /* P */
    OK("EBP,-32768,32767,-1", 0, -32768),
    BAD("EBP,-32769,0,0", PR_DROP_RANGE),
    BAD("EBP,0,32768,0", PR_DROP_RANGE),
    /* Q and headers */
    BAD("EBQ,", PR_DROP_FIELD_COUNT),
    BAD("EBQ,1", PR_DROP_FIELD_COUNT),
    BAD("EBq", PR_DROP_SYNTAX),
    BAD("EBGG,3,100,100", PR_DROP_SYNTAX),
    BAD("EB", PR_DROP_SYNTAX),
    BAD("EB,G", PR_DROP_SYNTAX),
    BAD("eBG,3,100,100", PR_DROP_SYNTAX),
    BAD("EBA", PR_DROP_UNKNOWN_TYPE),
    BAD("EBZ,%zz", PR_DROP_UNKNOWN_TYPE),
    BAD("EBG,3,100,100\t", PR_DROP_SYNTAX),
};

static void test_rules(void) {
  int nrules = (int)(sizeof RULES / sizeof RULES[0]);
  for (int i = 0; i < nrules; ++i) {
    const rule_case *c = &RULES[i];
    char line[256];
    mkline(c->body, line);
    pr_msg m;
    memset(&m, 0x5A, sizeof m);
    pr_drop why = PR_NDROP;
    int ok = pr_parse_line(line, (int)strlen(line), &m, &why);
    if (c->reason >= 0) {
      CHECK(!ok && why == (pr_drop)c->reason, "%s: want %s, got %s", line, pr_drop_name(c->reason),
            ok ? "accepted" : pr_drop_name((int)why));
      pr_msg before;
      memset(&before, 0x5A, sizeof before);
      CHECK(msg_equal(&m, &before), "%s: a dropped line leaves *m untouched", line);
      continue;
    }
    CHECK(ok, "%s accepted (got %s)", line, ok ? "" : pr_drop_name((int)why));
    if (!ok) continue;
    if (c->idx >= 0)
      CHECK(c->idx < m.nints && m.ints[c->idx] == c->value, "%s: ints[%d] = %ld, want %lld", line, c->idx,
            (long)m.ints[c->idx], (long long)c->value);
    else
      CHECK(strcmp(m.text, c->str) == 0, "%s: text '%s', want '%s'", line, m.text, c->str);
    /* Accepted lines format (canonically) and parse back to the same message. */
    char out[PR_LINE_MAX + 1];
    int len = pr_format(&m, out, sizeof out);
    pr_msg back;
    CHECK(len > 2 && pr_parse_line(out, len - 2, &back, NULL) && msg_equal(&back, &m), "%s: reformat round trip",
          line);
  }
  /* Frame faults. */
  static const struct {
    const char *line;
    int reason;
  } FRAMES[] = {
      {"EBG,3,100,100*5F", PR_DROP_SYNTAX},   {"$EBG,3,100,100*5", PR_DROP_SYNTAX},
      {"$EBG,3,100,100*5F0", PR_DROP_SYNTAX}, {"$EBG,3,100,100**5F", PR_DROP_SYNTAX},
      {"$EBG,3,100,100*ZZ", PR_DROP_CHECKSUM}, {"$EBG,3,100,100* 5", PR_DROP_CHECKSUM},
      {"$", PR_DROP_SYNTAX},                   {"$*00", PR_DROP_SYNTAX},
      {"$*01", PR_DROP_CHECKSUM},
      {"$EBL,0,a\x01*00", PR_DROP_SYNTAX},    {"", PR_DROP_SYNTAX},
  };
  for (size_t i = 0; i < sizeof FRAMES / sizeof FRAMES[0]; ++i) {
    pr_drop why = PR_NDROP;
    int ok = pr_parse_line(FRAMES[i].line, (int)strlen(FRAMES[i].line), NULL, &why);
    CHECK(!ok && why == (pr_drop)FRAMES[i].reason, "frame '%s': want %s, got %s", FRAMES[i].line,
          pr_drop_name(FRAMES[i].reason), ok ? "accepted" : pr_drop_name((int)why));
  }
  pr_drop why = PR_NDROP;
  CHECK(!pr_parse_line(NULL, 0, NULL, &why) && why == PR_DROP_SYNTAX, "NULL line: syntax");
  CHECK(pr_parse_line("$EBQ*56", 7, NULL, NULL) == 1, "m and why may be NULL");
  CHECK(!pr_parse_line("$EBQ*56", 6, NULL, &why) && why == PR_DROP_SYNTAX, "len is honoured");
  /* A NUL in the line is a non-printable byte. */
  CHECK(!pr_parse_line("$EBL,0,a\0b*00", 13, NULL, &why) && why == PR_DROP_SYNTAX, "embedded NUL: syntax");
  /* Names. */
  static const char *const names[PR_NDROP] = {"checksum", "unknown-type", "field-count", "range", "syntax",
                                              "too-long"};
  for (int r = 0; r < PR_NDROP; ++r) CHECK(strcmp(pr_drop_name(r), names[r]) == 0, "pr_drop_name(%d)", r);
  CHECK(strcmp(pr_drop_name(-1), "invalid") == 0 && strcmp(pr_drop_name(PR_NDROP), "invalid") == 0,
        "pr_drop_name out of range");
}

/* ---- pr_format on invalid messages ----------------------------------------------- */

static pr_msg mk(char type, int nints, int32_t a, int32_t b, int32_t c, int32_t d, const char *text) {
  pr_msg m;
  memset(&m, 0, sizeof m);
  m.type = type;
  m.nints = nints;
  m.ints[0] = a, m.ints[1] = b, m.ints[2] = c, m.ints[3] = d;
  if (text) snprintf(m.text, sizeof m.text, "%s", text);
  return m;
}

static void test_format_invalid(void) {
  char out[PR_LINE_MAX + 1];
  struct {
    pr_msg m;
    const char *what;
  } bad[] = {
      {mk('G', 3, 0, 100, 100, 0, NULL), "gear 0"},
      {mk('G', 3, 10, 100, 100, 0, NULL), "gear 10"},
      {mk('G', 3, 3, 1024, 100, 0, NULL), "setpoint 1024"},
      {mk('G', 2, 3, 100, 100, 0, NULL), "G with 2 ints"},
      {mk('L', 1, 2, 0, 0, 0, "x"), "row 2"},
      {mk('L', 1, 0, 0, 0, 0, "%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%"), "a 32-byte row that needs 96 escaped bytes"},
      {mk('M', 4, 3, 0xFF, 0, 0, NULL), "mode 3"},
      {mk('M', 4, 0, 256, 0, 0, NULL), "portb 256"},
      {mk('M', 4, 0, -1, 0, 0, NULL), "portb -1"},
      {mk('M', 4, 0, 0xFF, 2, 0, NULL), "screen 2"},
      {mk('M', 4, 0, 0xFF, 0, 2, NULL), "wait 2"},
      {mk('K', 2, 'A', 'L', 0, 0, NULL), "key A"},
      {mk('K', 2, 0, 'L', 0, 0, NULL), "key 0 byte"},
      {mk('K', 2, '1', 'X', 0, 0, NULL), "source X"},
      {mk('K', 3, '1', 'L', 0, 0, NULL), "K with 3 ints"},
      {mk('K', 0, '1', 'L', 0, 0, NULL), "K with 0 ints"},
      {mk('H', 3, 0, 8, 50, 0, "b"), "version 0"},
      {mk('H', 3, 1, 9, 50, 0, "b"), "adc_bits 9"},
      {mk('H', 3, 1, 8, 0, 0, "b"), "period 0"},
      {mk('P', 3, 32768, 0, 0, 0, NULL), "kp 32768"},
      {mk('Q', 1, 0, 0, 0, 0, NULL), "Q with an int"},
      {mk('Z', 0, 0, 0, 0, 0, NULL), "type Z"},
      {mk('q', 0, 0, 0, 0, 0, NULL), "type q"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    memset(out, '#', sizeof out);
    int len = pr_format(&bad[i].m, out, sizeof out);
    CHECK(len == -1 && out[0] == '#', "pr_format refuses %s: %d", bad[i].what, len);
  }
  pr_msg h = mk('H', 3, 1, 8, 50, 0, NULL);
  memset(h.text, 'x', sizeof h.text); /* no NUL */
  CHECK(pr_format(&h, out, sizeof out) == -1, "pr_format refuses an unterminated text");
  CHECK(pr_format(NULL, out, sizeof out) == -1 && pr_format(&h, NULL, 10) == -1, "NULL arguments");
  /* cap: the line needs len + 1. */
  pr_msg q = mk('Q', 0, 0, 0, 0, 0, NULL);
  CHECK(pr_format(&q, out, 10) == 9 && strcmp(out, "$EBQ*56\r\n") == 0, "Q in exactly 10 bytes");
  CHECK(pr_format(&q, out, 9) == -1 && pr_format(&q, out, 0) == -1, "cap too small");
  /* K with nints 1 is the page's key; with source 0 likewise. */
  char want[64];
  mkline("EBK,%2A", want);
  strcat(want, "\r\n");
  pr_msg k = mk('K', 1, '*', 0, 0, 0, NULL);
  CHECK(pr_format(&k, out, sizeof out) > 0 && strcmp(out, want) == 0, "K with nints 1: %s", out);
  k.nints = 2;
  CHECK(pr_format(&k, out, sizeof out) > 0 && strcmp(out, want) == 0, "K with source 0: %s", out);
  /* t_ms wraps: every int32 formats as its uint32. */
  pr_msg t = mk('T', 7, 5, -1, 0, 0, NULL);
  CHECK(pr_format(&t, out, sizeof out) > 0 && strncmp(out, "$EBT,5,4294967295,0,0,0,0,0*", strlen("$EBT,5,4294967295,0,0,0,0,0*")) == 0, "t_ms -1: %s",
        out);
  t.ints[1] = INT32_MIN;
  CHECK(pr_format(&t, out, sizeof out) > 0 && strncmp(out, "$EBT,5,2147483648,", strlen("$EBT,5,2147483648,")) == 0, "t_ms INT32_MIN: %s", out);
  /* Escapes on format. */
  pr_msg l = mk('L', 1, 0, 0, 0, 0, "$*,%<>~ \x7f\x1f\xff");
  CHECK(pr_format(&l, out, sizeof out) > 0 && strncmp(out, "$EBL,0,%24%2A%2C%25%3C%3E~ %7F%1F%FF*", strlen("$EBL,0,%24%2A%2C%25%3C%3E~ %7F%1F%FF*")) == 0,
        "text escapes: %s", out);
}

/* ---- Round trip of random valid messages ---------------------------------------- */

static void random_text(char *t, int max) {
  int len = (int)rnd_in(0, max);
  int style = (int)(rnd() % 3); /* printable, protocol specials, any byte */
  for (int i = 0; i < len; ++i) {
    uint64_t r = rnd();
    if (style == 0)
      t[i] = (char)(0x20 + r % 95);
    else if (style == 1)
      t[i] = "$*,%<> aZ~"[r % 10];
    else
      t[i] = (char)(1 + r % 255);
  }
  t[len] = 0;
}

static pr_msg random_msg(void) {
  static const char types[] = "HLKMGTQPV";
  pr_msg m;
  memset(&m, 0, sizeof m);
  m.type = types[rnd() % 9];
  int32_t *v = m.ints;
  switch (m.type) {
  case 'H':
    m.nints = 3;
    v[0] = (int32_t)rnd_in(1, INT32_MAX), v[1] = rnd() % 2 ? 8 : 10, v[2] = (int32_t)rnd_in(1, 65535);
    random_text(m.text, PR_TEXT_MAX);
    break;
  case 'L':
    m.nints = 1;
    v[0] = (int32_t)rnd_in(0, 1);
    random_text(m.text, PR_LCD_TEXT_MAX);
    break;
  case 'K':
    m.nints = 2;
    v[0] = "0123456789*#"[rnd() % 12], v[1] = "\0LR"[rnd() % 3];
    break;
  case 'M':
    m.nints = 4;
    v[0] = (int32_t)rnd_in(0, 2), v[1] = (int32_t)rnd_in(0, 255), v[2] = (int32_t)rnd_in(0, 1),
    v[3] = (int32_t)rnd_in(0, 1);
    break;
  case 'G':
    m.nints = 3;
    v[0] = (int32_t)rnd_in(1, 9), v[1] = (int32_t)rnd_in(0, 1023), v[2] = (int32_t)rnd_in(0, 1023);
    break;
  case 'T':
    m.nints = 7;
    v[0] = (int32_t)rnd_in(0, 65535), v[1] = (int32_t)((int64_t)(rnd() & 0xFFFFFFFFu) - 2147483648LL), v[2] = (int32_t)rnd_in(0, 1023),
    v[3] = (int32_t)rnd_in(0, 1023), v[4] = (int32_t)rnd_in(0, INT32_MAX), v[5] = (int32_t)rnd_in(0, 1023),
    v[6] = (int32_t)rnd_in(0, 65535);
    if (rnd() % 8 == 0) v[1] = rnd() % 2 ? INT32_MIN : -1;
    break;
  case 'Q':
    break;
  case 'P':
    m.nints = 3;
    for (int i = 0; i < 3; ++i) v[i] = (int32_t)rnd_in(-32768, 32767);
    break;
  case 'V':
    m.nints = 1;
    v[0] = (int32_t)rnd_in(1, INT32_MAX);
    break;
  }
  return m;
}

/* The encoded length of an H or L line, counted independently of pr_format. */
static int text_wire_len(const pr_msg *m) {
  char digits[64];
  int n = m->type == 'H' ? snprintf(digits, sizeof digits, "$EBH,%d,,%d,%d*CK\r\n", (int)m->ints[0], (int)m->ints[1], (int)m->ints[2])
                         : snprintf(digits, sizeof digits, "$EBL,%d,*CK\r\n", (int)m->ints[0]);
  for (const unsigned char *p = (const unsigned char *)m->text; *p; ++p)
    n += (*p < 0x20 || *p > 0x7E || strchr("$*,%<>", *p)) ? 3 : 1;
  return n;
}

static void test_roundtrip(void) {
  rng_state = 12345;
  enum { N = 200000 };
  int bad = 0, refused = 0, wrong_refusal = 0, nonprint = 0, eb2_ok = 0, eb2_bad = 0, eb2_wrong_refusal = 0;
  int by_type[256] = {0};
  for (int i = 0; i < N; ++i) {
    pr_msg m = random_msg(), back;
    char out[PR_LINE_MAX + 1];
    int len = pr_format(&m, out, sizeof out);
    if (len < 0) {
      ++refused;
      wrong_refusal += !((m.type == 'H' || m.type == 'L') && text_wire_len(&m) > PR_LINE_MAX);
      continue;
    }
    ++by_type[(unsigned char)m.type];
    for (int k = 0; k < len - 2; ++k) nonprint += (unsigned char)out[k] < 0x20 || (unsigned char)out[k] > 0x7E;
    pr_drop why = PR_NDROP;
    int ok = len >= 4 && out[len - 2] == '\r' && out[len - 1] == '\n' && len <= PR_LINE_MAX &&
             pr_parse_line(out, len - 2, &back, &why) && msg_equal(&back, &m);
    if (ok && i % 16 == 0) { /* and through the receiver */
      pr_rx rx;
      pr_rx_init(&rx);
      pr_msg got[2];
      ok = feed(&rx, out, (size_t)len, got, 2) == 1 && msg_equal(&got[0], &m);
    }
    if (!ok && bad++ < 5) printf("  round trip failed: %s", out);
    /* EB2: four check bytes more; parsed by a receiver that takes EB2 only. */
    len = pr_format_frame(&m, PR_FRAME_EB2, out, sizeof out);
    if (len < 0) {
      eb2_wrong_refusal += !((m.type == 'H' || m.type == 'L') && text_wire_len(&m) + 4 > PR_LINE_MAX);
      continue;
    }
    int framing = 0;
    ++eb2_ok;
    eb2_bad += !(len <= PR_LINE_MAX && out[len - 9] == '*' && pr_parse_frame(out, len - 2, PR_FRAME_EB2, &back, &why, &framing) &&
                 framing == PR_FRAME_EB2 && msg_equal(&back, &m));
  }
  CHECK(eb2_bad == 0 && eb2_wrong_refusal == 0 && eb2_ok > N * 9 / 10,
        "EB2 round trip: %d formatted, %d failed, %d refused wrongly", eb2_ok, eb2_bad, eb2_wrong_refusal);
  CHECK(bad == 0, "%d random valid messages: format → parse gives the same message (%d failed)", N, bad);
  CHECK(wrong_refusal == 0, "pr_format refuses only H and L lines longer than 96 bytes (%d refused, %d wrongly)", refused,
        wrong_refusal);
  CHECK(nonprint == 0, "formatted lines are printable ASCII up to CR LF (%d bytes not)", nonprint);
  const char *types = "HLKMGTQPV";
  for (const char *t = types; *t; ++t)
    CHECK(by_type[(unsigned char)*t] > N / 16, "round trip covered %c: %d", *t, by_type[(unsigned char)*t]);
}

/* ---- EB2 (tests/fixtures/serial/eb2-golden.txt) --------------------------------------- */

enum { MAX_EB2 = 64 };
typedef struct {
  char line[GLEN];
  char decoded[GLEN];
  int reason; /* −1 ok */
  int framing;
} eb2_line;
static eb2_line E[MAX_EB2];
static int neb2, ncrc, crc_bad;

static int load_eb2(const char *path) {
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  char buf[1024];
  while (fgets(buf, sizeof buf, f)) {
    size_t n = strlen(buf);
    while (n && (buf[n - 1] == '\n' || buf[n - 1] == '\r')) buf[--n] = 0;
    if (!n || buf[0] == '#') continue;
    if (strncmp(buf, "crc ", 4) == 0) {
      char text[256];
      unsigned want;
      CHECK(sscanf(buf + 4, "%255s %x", text, &want) == 2, "crc line: %s", buf);
      const unsigned got = pr_crc16((const uint8_t *)text, (int)strlen(text));
      crc_bad += got != want;
      CHECK(got == want, "CRC-16/CCITT-FALSE of '%s': %04X, want %04X", text, got, want);
      ++ncrc;
      continue;
    }
    if (neb2 == MAX_EB2) break;
    eb2_line *e = &E[neb2];
    memset(e, 0, sizeof *e);
    if (strncmp(buf, "ok ", 3) == 0) {
      const char *line = buf + 3, *bar = strstr(line, " | ");
      CHECK(bar != NULL, "eb2 fixture ok line without ' | ': %s", buf);
      if (!bar) continue;
      e->reason = -1;
      snprintf(e->line, GLEN, "%.*s", (int)(bar - line), line);
      snprintf(e->decoded, GLEN, "%s", bar + 3);
      const char *star = strchr(e->line, '*');
      e->framing = star && strlen(star) == 7 ? PR_FRAME_EB2 : PR_FRAME_EB1;
    } else if (strncmp(buf, "bad ", 4) == 0) {
      const char *reason = buf + 4, *sp = strchr(reason, ' ');
      if (!sp) continue;
      char name[32];
      snprintf(name, sizeof name, "%.*s", (int)(sp - reason), reason);
      e->reason = reason_by_name(name);
      CHECK(e->reason >= 0, "eb2 fixture names an unknown reason '%s'", name);
      snprintf(e->line, GLEN, "%s", sp + 1);
    } else {
      CHECK(0, "eb2 fixture line neither crc, ok nor bad: %s", buf);
      continue;
    }
    ++neb2;
  }
  fclose(f);
  return 1;
}

static void test_eb2_golden(void) {
  CHECK(ncrc >= 1 && crc_bad == 0, "%d CRC check values (123456789 → 29B1 among them)", ncrc);
  int nok = 0, nbad = 0;
  for (int i = 0; i < neb2; ++i) {
    const eb2_line *e = &E[i];
    const int len = (int)strlen(e->line);
    pr_msg m;
    pr_drop why = PR_NDROP;
    int framing = 0;
    if (e->reason < 0) {
      ++nok;
      int ok = pr_parse_frame(e->line, len, PR_FRAME_ANY, &m, &why, &framing);
      CHECK(ok && framing == e->framing, "EB2 fixture ok line parses in framing %d: %s (%s)", e->framing, e->line,
            ok ? "" : pr_drop_name((int)why));
      if (!ok) continue;
      char r[GLEN];
      render(&m, r, sizeof r);
      CHECK(strcmp(r, e->decoded) == 0, "decoded form of %s\n  got  %s\n  want %s", e->line, r, e->decoded);
      char out[PR_LINE_MAX + 1], want[GLEN + 4];
      snprintf(want, sizeof want, "%s\r\n", e->line);
      const int fl = pr_format_frame(&m, e->framing, out, sizeof out);
      CHECK(fl == (int)strlen(want) && strcmp(out, want) == 0, "pr_format_frame reproduces %s: '%s'", e->line, fl > 0 ? out : "");
      /* The receiver that takes only this framing reads it; an EB1-only one drops an EB2 line as syntax. */
      pr_rx rx;
      pr_rx_init(&rx);
      rx.accept = e->framing;
      pr_msg got[2];
      CHECK(feed_str(&rx, want, got, 2) == 1 && msg_equal(&got[0], &m) && rx.framing == e->framing,
            "receiver (framing %d only) reads %s", e->framing, e->line);
      if (e->framing == PR_FRAME_EB2) {
        pr_rx_init(&rx);
        rx.accept = PR_FRAME_EB1;
        CHECK(feed_str(&rx, want, got, 2) == 0 && rx.drops[PR_DROP_SYNTAX] == 1, "an EB1-only receiver drops %s as syntax", e->line);
        CHECK(!pr_parse_frame(e->line, len, PR_FRAME_EB1, NULL, &why, NULL) && why == PR_DROP_SYNTAX, "EB1 parse of %s: syntax", e->line);
      }
    } else {
      ++nbad;
      const int ok = pr_parse_frame(e->line, len, PR_FRAME_EB2, &m, &why, &framing);
      CHECK(!ok && why == (pr_drop)e->reason, "EB2 bad line %s dropped as %s, got %s", e->line, pr_drop_name(e->reason),
            ok ? "accepted" : pr_drop_name((int)why));
      char wire[GLEN + 4];
      snprintf(wire, sizeof wire, "%s\r\n", e->line);
      pr_rx rx;
      pr_rx_init(&rx);
      rx.accept = PR_FRAME_EB2;
      pr_msg got[2];
      CHECK(feed_str(&rx, wire, got, 2) == 0 && rx.drops[e->reason] == 1 && pr_rx_bad(&rx) == 1, "EB2 receiver drops %s as %s",
            e->line, pr_drop_name(e->reason));
    }
  }
  CHECK(nok >= 20 && nbad >= 10, "EB2 fixture read: %d ok, %d bad", nok, nbad);
  /* pr_format_frame refuses an unknown framing. */
  char out[PR_LINE_MAX + 1];
  pr_msg q;
  memset(&q, 0, sizeof q);
  q.type = 'Q';
  CHECK(pr_format_frame(&q, 0, out, sizeof out) == -1 && pr_format_frame(&q, 3, out, sizeof out) == -1, "framing 0 and 3 refused");
}

/* Mutants of valid lines: adjacent swaps, and 1–3 bytes replaced (10 % by any byte, 20 % by
 * printable ones, 70 % by a byte of the same class — digit for digit, upper-case letter for
 * letter — which keeps the fields plausible and is the hard case for a checksum). The EB1 versions of the same lines
 * get the same treatment, so the test shows the mutants are ones a weak check lets through. */
static void mutate(char *s, int len, int kind) {
  if (kind == 0) { /* adjacent swap of two different bytes */
    for (int tries = 0; tries < 64; ++tries) {
      const int i = (int)(rnd() % (uint64_t)(len - 1));
      if (s[i] == s[i + 1]) continue;
      const char c = s[i];
      s[i] = s[i + 1], s[i + 1] = c;
      return;
    }
    return;
  }
  const int k = 1 + (int)(rnd() % 3);
  const uint64_t r = rnd() % 10;
  const int style = r == 0 ? 0 : r < 3 ? 1 : 2; /* 10 % any byte, 20 % printable, 70 % same class */
  for (int j = 0; j < k; ++j) {
    const int i = (int)(rnd() % (uint64_t)len);
    char c;
    if (style == 0)
      c = (char)(rnd() % 256);
    else if (style == 1 || !((s[i] >= '0' && s[i] <= '9') || (s[i] >= 'A' && s[i] <= 'Z')))
      c = (char)(0x20 + rnd() % 95);
    else if (s[i] <= '9')
      c = (char)('0' + rnd() % 10);
    else
      c = (char)('A' + rnd() % 26);
    if (c == s[i]) c = (char)(s[i] == '9' ? '0' : s[i] == 'Z' ? 'A' : s[i] + 1); /* always a change */
    s[i] = c;
  }
}

static void test_eb2_mutants(void) {
  enum { N = 100000 };
  const char *base[MAX_EB2], *eb1base[MAX_EB2];
  static char eb1lines[MAX_EB2][GLEN];
  int nb = 0;
  for (int i = 0; i < neb2; ++i) {
    if (E[i].reason >= 0 || E[i].framing != PR_FRAME_EB2) continue;
    base[nb] = E[i].line;
    /* The same message in EB1 framing. */
    pr_msg m;
    pr_parse_line(E[i].line, (int)strlen(E[i].line), &m, NULL);
    int n = pr_format(&m, eb1lines[nb], GLEN);
    eb1lines[nb][n - 2] = 0;
    eb1base[nb] = eb1lines[nb];
    ++nb;
  }
  CHECK(nb >= 20, "%d EB2 lines to mutate", nb);
  for (int kind = 0; kind < 2; ++kind) {
    rng_state = 777 + (uint64_t)kind;
    int accepted2 = 0, accepted1 = 0, changed = 0;
    for (int t = 0; t < N; ++t) {
      const int b = (int)(rnd() % (uint64_t)nb);
      const uint64_t seed = rng_state;
      for (int framing = 2; framing >= 1; --framing) {
        const char *src = framing == 2 ? base[b] : eb1base[b];
        char s[GLEN];
        const int len = (int)strlen(src);
        memcpy(s, src, (size_t)len + 1);
        rng_state = seed; /* the same positions and bytes for both framings */
        mutate(s, len, kind);
        if (memcmp(s, src, (size_t)len) == 0) continue;
        if (framing == 2) ++changed;
        const int ok = pr_parse_frame(s, len, framing == 2 ? PR_FRAME_EB2 : PR_FRAME_EB1, NULL, NULL, NULL);
        if (framing == 2) accepted2 += ok;
        else accepted1 += ok;
        if (framing == 2 && ok) printf("  EB2 accepted a mutant of %s: %s\n", src, s);
      }
    }
    const char *what = kind == 0 ? "adjacent swaps" : "1-3-byte replacements";
    printf("  EB2 mutants, %s: %d of %d changed lines accepted (EB1 framing of the same lines: %d, %.1f %%)\n", what,
           accepted2, changed, accepted1, 100.0 * accepted1 / N);
    CHECK(changed >= N * 99 / 100 && accepted2 == 0, "EB2: 0 of %d %s accepted (got %d)", changed, what, accepted2);
    CHECK(accepted1 > (kind == 0 ? N / 5 : N / 1000), "the same %s get through EB1's XOR (%d): the mutants are hard ones", what,
          accepted1);
  }
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "../tests/fixtures/serial/golden.txt";
  int loaded = load_golden(path);
  if (!loaded && argc <= 1) loaded = load_golden(path = "tests/fixtures/serial/golden.txt");
  CHECK(loaded, "golden fixture read from %s", path);
  const char *path2 = argc > 2 ? argv[2] : "../tests/fixtures/serial/eb2-golden.txt";
  int loaded2 = load_eb2(path2);
  if (!loaded2 && argc <= 2) loaded2 = load_eb2(path2 = "tests/fixtures/serial/eb2-golden.txt");
  CHECK(loaded2, "EB2 fixture read from %s", path2);
  test_eb2_golden();
  test_eb2_mutants();
  test_golden();
  test_split_everywhere();
  test_garbage();
  test_overlong();
  test_cr_optional();
  test_noise();
  test_counters();
  test_rules();
  test_format_invalid();
  test_roundtrip();
  return check_summary("native protocol");
}
