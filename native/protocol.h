/*
 * protocol.h — the board side of serial protocols EB1 and EB2 (docs/serial-protocol.md):
 *   EB1  $EB<T>,<f1>,<f2>,...*<XX>\r\n       XX = XOR of the bytes between $ and *, 2 upper-case hex digits
 *   EB2  $EB<T>,<f1>,<f2>,...*<XX><CCCC>\r\n  the same XOR, then CCCC = CRC-16/CCITT-FALSE of the same
 *        bytes (poly 0x1021, init 0xFFFF, not reflected, xorout 0; "123456789" → 0x29B1), 4 hex digits
 * The fields are the same in both; only the check differs. A receiver can take either framing
 * (pr_rx.accept); which one a line came in is reported (pr_rx.framing, pr_parse_frame).
 * A receiver that takes any byte stream, never stops, and holds at most PR_LINE_MAX bytes;
 * and a formatter for the board's messages. Text fields are percent-encoded on the wire
 * and decoded here to plain bytes. Pure C, no I/O, no allocation, no mutable globals.
 */
#ifndef EBIKE_PROTOCOL_H
#define EBIKE_PROTOCOL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* PR_LINE_MAX: a line, '$' through "\r\n", as sent. On receive the limit is applied to the
 * line without its terminator ("\r\n" or a bare "\n"): at most PR_LINE_MAX − 2 bytes.
 * PR_TEXT_MAX: decoded bytes of any text field (H's board name); PR_LCD_TEXT_MAX: L's row. */
/* PR_VERSION: the version an EB1 board's H announces; PR_VERSION_MAX: the highest this code speaks
 * (an EB2 line's H says 2). The framings double as bit masks of what a receiver accepts. */
enum { PR_VERSION = 1, PR_VERSION_EB2 = 2, PR_VERSION_MAX = 2 };
enum { PR_FRAME_EB1 = 1, PR_FRAME_EB2 = 2, PR_FRAME_ANY = 3 };
enum { PR_LINE_MAX = 96, PR_TEXT_MAX = 32, PR_MAX_INTS = 8, PR_LCD_TEXT_MAX = 32 };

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

/* One decoded message. type is the letter ('H','L','K','M','G','T','Q','P','V');
 * ints hold the numeric fields in the order of the protocol table (hex fields as values,
 * MODE and SCREEN as fw_mode / fw_screen numbers, K's key char and source char as ints);
 * text holds the decoded text field (L's row text, H's board name), NUL-terminated.
 *
 * ints layout per type (nints as pr_parse_line sets it; ranges checked on parse and format):
 *   'H' hello     3  [version ≥ 1, adc_bits 8|10, period_ms 1..65535]    text = board (≤ PR_TEXT_MAX)
 *   'L' lcd       1  [row 0|1]                                           text = row text (≤ PR_LCD_TEXT_MAX)
 *   'K' key       2  [key '0'..'9' '*' '#', source 'L' | 'R' | 0 (no source field: page → board)]
 *   'M' mode      4  [mode 0 OFF 1 POWER 2 REGEN (fw_mode), portb 0..255, screen 0 MAIN 1 GEAR (fw_screen),
 *                     wait 0|1]
 *   'G' gear      3  [gear 1..9, setpoint_adc 0..1023, position_adc 0..1023]
 *   'T' telemetry 7  [seq 0..65535, t_ms, vbat_adc 0..1023, ibat_adc 0..1023, hall_period_us 0..2^31−1,
 *                     pot_adc 0..1023, rx_bad 0..65535]
 *                     t_ms is the board clock 0..2^32−1 (wraps): its uint32_t value is held in the
 *                     int32_t's bits, i.e. read it as (uint32_t)ints[1], store it as
 *                     (int32_t)(v <= INT32_MAX ? v : v − 2^32); every int32 is a valid t_ms.
 *   'Q' query     0
 *   'P' pid       3  [kp, ki_milli, kd], each −32768..32767
 *   'V' versions  1  [max_version 1..2^31−1]: an EB2 board's offer, sent (EB1-framed) just before its H
 * pr_parse_line zeroes the whole struct first (unused ints and text bytes are 0), so two decoded
 * messages carry the same values exactly when type, nints, all of ints and all of text are equal.
 * pr_format takes K with nints 1 (no source) or 2; every other type needs exactly the nints above.
 *
 * When a line has several faults, the first check that fails names the drop:
 *   too-long (more than PR_LINE_MAX − 2 bytes) → syntax of the frame ('$' first, the first '*'
 *   followed by exactly two bytes (EB1) or six (EB2), only 0x20–0x7E between '$' and '*'; a
 *   framing the receiver does not accept: six bytes where only EB1 is taken is syntax, as for an
 *   EB1-only receiver; two where only EB2 is taken is checksum) → checksum (the two bytes must be
 *   the upper-case hex of the XOR, the four after them that of the CRC; "5f" is a checksum drop)
 *   → syntax of the header
 *   ("EB", one upper-case letter, then ',' or '*') → unknown-type → field-count → each field in
 *   order: its syntax, then its range.
 * Field syntax: integers are '-'? digit+, at most 11 characters (leading zeros are accepted);
 * portb is exactly two upper-case hex digits; text and key fields take raw bytes except
 * $ * , % < > and %XX escapes with upper-case hex (an escape of a byte that needs none is
 * accepted). Range: integer limits above; a decoded text longer than its limit or holding a NUL
 * byte (%00); a key other than one decoded byte of 0-9 * #; a source other than L or R; mode and
 * screen names other than the exact upper-case names.
 */
typedef struct {
  char type;
  int nints;
  int32_t ints[PR_MAX_INTS];
  char text[PR_TEXT_MAX + 1];
} pr_msg;

/* Receiver: '$' opens a line (a line still open is dropped and counted: too-long if it had
 * overflowed, else syntax); '\n' closes it (one '\r' before it is stripped); a byte with no
 * line open is dropped uncounted; a line longer than the buffer is dropped whole at its '\n'
 * (or at the next '$') and counted once as too-long. n never exceeds PR_LINE_MAX.
 * Counters saturate at UINT32_MAX. */
typedef struct {
  uint8_t buf[PR_LINE_MAX];
  int n;           /* bytes buffered of the open line */
  int open;        /* a '$' has been seen */
  int overflow;    /* the open line passed PR_LINE_MAX: drop it at its '\n' */
  uint32_t drops[PR_NDROP];
  uint32_t lines_ok;
  int accept;  /* framings taken: PR_FRAME_* mask, PR_FRAME_ANY after pr_rx_init */
  int framing; /* of the last valid line: PR_FRAME_EB1 or PR_FRAME_EB2 (0 before the first) */
} pr_rx;

void pr_rx_init(pr_rx *rx);
/* Feeds one byte. Returns 1 when it completed a valid line, now decoded in *m; else 0
 * (and *m is untouched). m may be NULL. */
int pr_rx_byte(pr_rx *rx, uint8_t byte, pr_msg *m);
/* Decodes one line without framing bytes: the text from '$' up to (not incl.) "\r\n".
 * Returns 1 and fills *m, or 0 and sets *why (*m is then untouched). m and why may be NULL. */
int pr_parse_line(const char *line, int len, pr_msg *m, pr_drop *why); /* either framing */
/* The same, taking only the framings in accept (PR_FRAME_* mask); *framing (may be NULL) gets
 * the framing of an accepted line. */
int pr_parse_frame(const char *line, int len, int accept, pr_msg *m, pr_drop *why, int *framing);
/* CRC-16/CCITT-FALSE of n bytes (EB2's check). */
uint16_t pr_crc16(const uint8_t *bytes, int n);
/* Counts a line the caller refused after the receiver read it (a board's policy: e.g. an EB1
 * key while it speaks EB2), so pr_rx_bad stays the one count of dropped lines. */
void pr_rx_refuse(pr_rx *rx, pr_drop why);
uint32_t pr_rx_bad(const pr_rx *rx); /* sum of drops, saturating at 65535 */
const char *pr_drop_name(int why);    /* "checksum", "unknown-type", ... as in tests/fixtures/serial/golden.txt */

/* Formats m as one full line with "\r\n" into out (NUL-terminated).
 * Returns its length without the NUL, or −1 when m is invalid or cap is too small
 * (out is then untouched), or when the line would exceed PR_LINE_MAX (an H whose board
 * name needs many escapes). Text bytes outside 0x20–0x7E and $ * , % < > are written %XX;
 * integers in plain decimal, portb as two upper-case hex digits, '*' as key %2A.
 * Every message pr_parse_line decodes formats, and parses back to the same message. */
int pr_format(const pr_msg *m, char *out, int cap); /* EB1 framing */
/* The same in framing PR_FRAME_EB1 or PR_FRAME_EB2 (−1 for another value). */
int pr_format_frame(const pr_msg *m, int framing, char *out, int cap);

#ifdef __cplusplus
}
#endif
#endif
