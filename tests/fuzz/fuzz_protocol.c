/*
 * libFuzzer target for native/protocol.c (serial protocol EB1): the input is a byte
 * stream fed to the receiver one byte at a time, and also one line for pr_parse_line.
 * Every decoded message must format, and the formatted line must parse back to the same
 * message; the receiver's buffer must never pass PR_LINE_MAX. Any violation aborts.
 * Each input is run twice: as given, and with the two bytes after every '*' replaced by
 * the checksum of the bytes since the last '$', so the fuzzer reaches the field parsers
 * without having to solve the XOR.
 * Built and run by tests/fuzz/run-fuzz.sh.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "protocol.h"

static int same(const pr_msg *a, const pr_msg *b) {
  return a->type == b->type && a->nints == b->nints && memcmp(a->ints, b->ints, sizeof a->ints) == 0 &&
         memcmp(a->text, b->text, sizeof a->text) == 0;
}

/* m decoded from a line: it formats, within PR_LINE_MAX, as printable ASCII + CR LF,
 * and reads back identically through both pr_parse_line and the receiver. */
static void check_roundtrip(const pr_msg *m) {
  char out[PR_LINE_MAX + 1];
  int len = pr_format(m, out, (int)sizeof out);
  if (len < 4 || len > PR_LINE_MAX || out[len] != 0 || out[len - 2] != '\r' || out[len - 1] != '\n') abort();
  for (int i = 0; i < len - 2; ++i)
    if ((unsigned char)out[i] < 0x20 || (unsigned char)out[i] > 0x7E) abort();
  pr_msg back;
  pr_drop why;
  if (!pr_parse_line(out, len - 2, &back, &why) || !same(&back, m)) abort();
  pr_rx rx;
  pr_rx_init(&rx);
  int got = 0;
  for (int i = 0; i < len; ++i) {
    pr_msg r;
    if (pr_rx_byte(&rx, (uint8_t)out[i], &r)) {
      if (!same(&r, m)) abort();
      ++got;
    }
  }
  if (got != 1 || pr_rx_bad(&rx) != 0) abort();
}

static void run(const uint8_t *data, size_t size) {
  pr_rx rx;
  pr_rx_init(&rx);
  uint64_t dollars = 0, read = 0;
  for (size_t i = 0; i < size; ++i) {
    pr_msg m;
    dollars += data[i] == '$';
    if (pr_rx_byte(&rx, data[i], &m)) {
      ++read;
      check_roundtrip(&m);
    }
    if (rx.n < 0 || rx.n > PR_LINE_MAX || (!rx.open && rx.n != 0)) abort();
  }
  /* Every '$' opened one line; each closed line was read or dropped exactly once. */
  uint64_t drops = 0;
  for (int r = 0; r < PR_NDROP; ++r) drops += rx.drops[r];
  if (rx.lines_ok != read || read + drops != dollars - (rx.open ? 1u : 0u)) abort();
  if (pr_rx_bad(&rx) != (drops > 65535 ? 65535u : drops)) abort();

  /* The whole input as one line (without its "\r\n" if it has one). */
  if (size <= 1024) {
    int len = (int)size;
    if (len >= 2 && data[len - 2] == '\r' && data[len - 1] == '\n') len -= 2;
    pr_msg m;
    pr_drop why = PR_NDROP;
    if (pr_parse_line((const char *)data, len, &m, &why))
      check_roundtrip(&m);
    else if ((int)why < 0 || why >= PR_NDROP)
      abort();
  }
}

enum { FIX_MAX = 1 << 16 };
static uint8_t fixed[FIX_MAX]; /* scratch for one input; libFuzzer runs one input at a time */

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  run(data, size);
  if (size > FIX_MAX) return 0;
  memcpy(fixed, data, size);
  unsigned ck = 0;
  int open = 0;
  for (size_t i = 0; i < size; ++i) {
    if (fixed[i] == '$') {
      open = 1, ck = 0;
    } else if (open && fixed[i] == '*' && i + 2 < size) {
      static const char hex[] = "0123456789ABCDEF";
      fixed[i + 1] = (uint8_t)hex[ck >> 4];
      fixed[i + 2] = (uint8_t)hex[ck & 15];
      open = 0;
      i += 2;
    } else if (open) {
      ck ^= fixed[i];
    }
  }
  run(fixed, size);
  return 0;
}
