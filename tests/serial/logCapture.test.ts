import { describe, expect, it } from 'vitest';
import { encodeMessage } from '../../src/serial/codec.ts';
import { captureNote, fromLines, readCapture, SKIPPED_LISTED } from '../../src/serial/logCapture.ts';

const line = (m: Parameters<typeof encodeMessage>[0]) => encodeMessage(m).slice(0, -2);
const T = (seq: number, t_ms: number) => line({ type: 'telemetry', seq, t_ms, vbat_adc: 853, ibat_adc: 640, hall_period_us: 250_000, pot_adc: 100, rx_bad: 0 });
const HELLO = '$EBH,1,PIC16F877A ebike,8,50*61';

/** A capture as `cat` saves a board's session: CRLF lines, the board's clock every 100 ms. */
const session = (from_ms: number, n: number) => [HELLO, ...Array.from({ length: n }, (_, i) => T(i, from_ms + i * 100))];

describe('raw captures as they come off a real line', () => {
  it('skips a partial first line and a last line cut mid-frame, lists them, and reads everything between', () => {
    const lines = session(100, 5);
    // `cat` started two characters into the hello; the capture stopped inside the last telemetry line.
    const text = [lines[0].slice(2), ...lines.slice(1), T(5, 600).slice(0, 14)].join('\r\n');
    expect(() => fromLines(text)).toThrow(/^line 1: /); // the strict reader still refuses it
    const read = readCapture(text);
    expect(read.records.map((r) => r.raw)).toEqual(lines.slice(1));
    expect(read.records.map((r) => r.time_ms)).toEqual([0, 100, 200, 300, 400]);
    expect(read.skippedCount).toBe(2);
    expect(read.skipped.map((s) => s.line)).toEqual([1, 7]);
    expect(read.skipped[0].text).toMatch(/^"BH,1,PIC16F877A ebike,8,50\*61" is not valid EB1\/EB2 \(syntax: /);
    expect(read.skipped[1].text).toContain("no '*' before the checksum");
    expect(captureNote('cap.txt', read)).toMatch(/^cap\.txt: 2 lines are not valid EB1\/EB2 and skipped, as the receiver drops them \(line 1: .*; line 7: .*\)\.$/);
  });

  it('reads a valid line after noise on the same text line from its own $, as the receiver does', () => {
    const text = [HELLO, T(0, 100), '\u00ff\u00fe~\x1c garbage at the wrong baud ' + T(1, 200), T(2, 300)].join('\n');
    const read = readCapture(text);
    expect(read.records.map((r) => r.raw)).toEqual([HELLO, T(0, 100), T(1, 200), T(2, 300)]);
    expect(read.skippedCount).toBe(0);
  });

  it('takes CRLF and LF alike', () => {
    const lines = session(100, 3);
    expect(readCapture(lines.join('\r\n') + '\r\n')).toEqual(readCapture(lines.join('\n') + '\n'));
  });

  it('a board that restarts mid-capture goes straight on, not 49.7 days later (a wrap only goes from near 2³² to near 0)', () => {
    // 70 s of one session, the board power-cycled, a second session from its clock's start.
    const text = [...session(100, 700), ...session(100, 3)].join('\n');
    const records = fromLines(text);
    const gaps = records.slice(1).map((r, i) => r.time_ms - records[i].time_ms);
    expect(Math.max(...gaps)).toBe(100);
    expect(records.at(-1)!.time_ms).toBe(699 * 100 + 200);
    const read = readCapture(text);
    expect(read.restarts).toEqual([702 + 1]); // the new session's first telemetry line
    expect(captureNote('two.txt', read)).toBe("two.txt: the board's clock went back at line 703 (the board restarted): the replay goes straight on there.");
    // A true wrap is still a wrap: 2³² − 50 → 50 is 100 ms.
    expect(fromLines([T(0, 2 ** 32 - 50), T(1, 50)].join('\n')).map((r) => r.time_ms)).toEqual([0, 100]);
  });

  it('a file of nothing but noise has no records, and names its first line', () => {
    const noise = Array.from({ length: 20 }, (_, i) => `#${i}`.padStart(4, 'x') + ' not a line');
    const read = readCapture(noise.join('\n'));
    expect(read.records).toEqual([]);
    expect(read.skippedCount).toBe(20);
    expect(read.skipped.length).toBe(SKIPPED_LISTED);
    expect(read.skipped[0]).toEqual({ line: 1, text: expect.stringMatching(/^"xx#0 not a line" is not valid/) });
    expect(captureNote('n.txt', read)).toContain('; and 15 more).');
  });
});
