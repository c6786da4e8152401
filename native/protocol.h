/*
 * protocol.h — the board side of serial protocol EB1 (docs/serial-protocol.md):
 *   $EB<T>,<f1>,<f2>,...*<CK>\r\n    CK = XOR of the bytes between $ and *, two upper-case hex digits
 * A receiver that takes any byte stream, never stops, and holds at most PR_LINE_MAX bytes;
 * and a formatter for the board's messages. Text fields are percent-encoded on the wire
 * and decoded here to plain bytes. Pure C, no I/O, no allocation.
 */
#ifndef EBIKE_PROTOCOL_H
#define EBIKE_PROTOCOL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { PR_VERSION = 1, PR_LINE_MAX = 96, PR_TEXT_MAX = 32, PR_MAX_INTS = 8 };

/* Why the receiver dropped a line (counted per reason). */
typedef enum {
  PR_DROP_CHECKSUM = 0,
  PR_DROP_UNKNOWN_TYPE,
  PR_DROP_FIELD_COUNT,
  PR_DROP_RANGE,
  PR_DROP_SYNTAX,
  PR_DROP_TOO_LONG,
  PR_NDROP
} pr_drop;

/* One decoded message. type is the letter ('H','L','K','M','G','T','Q','P');
 * ints hold the numeric fields in the order of the protocol table (hex fields as values,
 * MODE and SCREEN as fw_mode / fw_screen numbers, K's key char and source char as ints);
 * text holds the decoded text field (L's row text, H's board name), NUL-terminated. */
typedef struct {
  char type;
  int nints;
  int32_t ints[PR_MAX_INTS];
  char text[PR_TEXT_MAX + 1];
} pr_msg;

typedef struct {
  uint8_t buf[PR_LINE_MAX];
  int n;           /* bytes buffered of the open line */
  int open;        /* a '$' has been seen */
  int overflow;    /* the open line passed PR_LINE_MAX: drop it at its '\n' */
  uint32_t drops[PR_NDROP];
  uint32_t lines_ok;
} pr_rx;

void pr_rx_init(pr_rx *rx);
/* Feeds one byte. Returns 1 when it completed a valid line, now decoded in *m; else 0. */
int pr_rx_byte(pr_rx *rx, uint8_t byte, pr_msg *m);
/* Decodes one line without framing bytes: the text from '$' up to (not incl.) "\r\n".
 * Returns 1 and fills *m, or 0 and sets *why. */
int pr_parse_line(const char *line, int len, pr_msg *m, pr_drop *why);
uint32_t pr_rx_bad(const pr_rx *rx); /* sum of drops, saturating at 65535 */
const char *pr_drop_name(int why);    /* "checksum", "unknown-type", ... as in tests/fixtures/serial/golden.txt */

/* Formats m as one full line with "\r\n" into out (NUL-terminated).
 * Returns its length without the NUL, or −1 when m is invalid or cap is too small. */
int pr_format(const pr_msg *m, char *out, int cap);

#ifdef __cplusplus
}
#endif
#endif
