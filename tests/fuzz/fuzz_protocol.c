/*
 * libFuzzer target for native/protocol.c (serial protocols EB1 and EB2): the input is a byte
 * stream fed to receivers one byte at a time (one taking both framings, one EB2 only, one EB1
 * only), and also one line for pr_parse_frame. Every decoded message must format in the
 * framing it came in, and the formatted line must parse back to the same message in that
 * framing; an EB2-only receiver never reads an EB1 line nor an EB1-only one an EB2 line; the
 * receivers' buffers never pass PR_LINE_MAX. Any violation aborts.
 * Each input is run three times: as given; with the two bytes after every '*' replaced by the
 * XOR of the bytes since the last '$' (EB1); and with the six bytes after it replaced by the
 * XOR and the CRC-16 (EB2), so the fuzzer reaches the field parsers without solving either.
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
static void check_roundtrip(const pr_msg *m, int framing) {
  char out[PR_LINE_MAX + 1];
  if (framing != PR_FRAME_EB1 && framing != PR_FRAME_EB2) abort();
  int len = pr_format_frame(m, framing, out, (int)sizeof out);
  if (len < 4 || len > PR_LINE_MAX || out[len] != 0 || out[len - 2] != '\r' || out[len - 1] != '\n') abort();
  for (int i = 0; i < len - 2; ++i)
    if ((unsigned char)out[i] < 0x20 || (unsigned char)out[i] > 0x7E) abort();
  pr_msg back;
  pr_drop why;
  int got_framing = 0;
  if (!pr_parse_frame(out, len - 2, framing, &back, &why, &got_framing) || got_framing != framing || !same(&back, m)) abort();
  pr_rx rx;
  pr_rx_init(&rx);
  rx.accept = framing;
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

static void run_rx(const uint8_t *data, size_t size, int accept) {
  pr_rx rx;
  pr_rx_init(&rx);
  rx.accept = accept;
  uint64_t dollars = 0, read = 0;
  for (size_t i = 0; i < size; ++i) {
    pr_msg m;
    dollars += data[i] == '$';
    if (pr_rx_byte(&rx, data[i], &m)) {
      ++read;
      if (!(rx.framing & accept)) abort();
      check_roundtrip(&m, rx.framing);
    }
    if (rx.n < 0 || rx.n > PR_LINE_MAX || (!rx.open && rx.n != 0)) abort();
  }
  /* Every '$' opened one line; each closed line was read or dropped exactly once. */
  uint64_t drops = 0;
  for (int r = 0; r < PR_NDROP; ++r) drops += rx.drops[r];
  if (rx.lines_ok != read || read + drops != dollars - (rx.open ? 1u : 0u)) abort();
  if (pr_rx_bad(&rx) != (drops > 65535 ? 65535u : drops)) abort();

}

static void run(const uint8_t *data, size_t size) {
  run_rx(data, size, PR_FRAME_ANY);
  run_rx(data, size, PR_FRAME_EB2);
  run_rx(data, size, PR_FRAME_EB1);
  /* The whole input as one line (without its "\r\n" if it has one), in each acceptance. */
  if (size <= 1024) {
    int len = (int)size;
    if (len >= 2 && data[len - 2] == '\r' && data[len - 1] == '\n') len -= 2;
    int framing_any = 0;
    for (int accept = 1; accept <= 3; ++accept) {
      pr_msg m;
      pr_drop why = PR_NDROP;
      int framing = 0;
      if (pr_parse_frame((const char *)data, len, accept, &m, &why, &framing)) {
        if (!(framing & accept)) abort();
        if (accept == PR_FRAME_ANY) framing_any = framing;
        check_roundtrip(&m, framing);
      } else if ((int)why < 0 || why >= PR_NDROP) {
        abort();
      }
    }
    /* A line read in one framing is read by the receiver that takes only that one. */
    if (framing_any && !pr_parse_frame((const char *)data, len, framing_any, NULL, NULL, NULL)) abort();
  }
}

enum { FIX_MAX = 1 << 16 };
static uint8_t fixed[FIX_MAX]; /* scratch for one input; libFuzzer runs one input at a time */

/* Writes the check after every '*' of a line: the XOR (EB1), or the XOR and the CRC (EB2). */
static void fix_checks(uint8_t *buf, size_t size, int framing) {
  static const char hex[] = "0123456789ABCDEF";
  const size_t nck = framing == PR_FRAME_EB2 ? 6 : 2;
  size_t start = 0;
  int open = 0;
  for (size_t i = 0; i < size; ++i) {
    if (buf[i] == '$') {
      open = 1, start = i + 1;
    } else if (open && buf[i] == '*' && i + nck < size) {
      unsigned ck = 0;
      for (size_t k = start; k < i; ++k) ck ^= buf[k];
      buf[i + 1] = (uint8_t)hex[ck >> 4];
      buf[i + 2] = (uint8_t)hex[ck & 15];
      if (framing == PR_FRAME_EB2) {
        const unsigned crc = pr_crc16(buf + start, (int)(i - start));
        for (int k = 0; k < 4; ++k) buf[i + 3 + k] = (uint8_t)hex[(crc >> (12 - 4 * k)) & 15];
      }
      open = 0;
      i += nck;
    }
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  run(data, size);
  if (size > FIX_MAX) return 0;
  for (int framing = PR_FRAME_EB1; framing <= PR_FRAME_EB2; ++framing) {
    memcpy(fixed, data, size);
    fix_checks(fixed, size, framing);
    run(fixed, size);
  }
  return 0;
}
