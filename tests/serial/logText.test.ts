import { describe, expect, it } from 'vitest';
import { fromCsv, fromLines, LogFormatError } from '../../src/serial/logCsv.ts';
import { BINARY_SHARE, BinaryLogError, binaryOffset, EXCERPT_CHARS, logFileText, readableExcerpt, TEXT_SNIFF_BYTES } from '../../src/serial/logText.ts';

const bytes = (...parts: (string | number[])[]) =>
  new Uint8Array(parts.flatMap((p) => (typeof p === 'string' ? Array.from(new TextEncoder().encode(p)) : p)));

/** A seeded LCG's bytes: noise with every byte value, like a compressed or firmware file. */
function noise(n: number, seed = 7): Uint8Array {
  const out = new Uint8Array(n);
  let x = seed;
  for (let i = 0; i < n; i++) {
    x = (Math.imul(x, 1103515245) + 12345) >>> 0;
    out[i] = x >>> 24;
  }
  return out;
}

describe('binary files', () => {
  it('refuses noise, naming its first byte that is neither printable nor UTF-8', () => {
    const b = noise(20000);
    // The expected offset, found independently: the first byte that a fatal decoder rejects
    // as the start of a sequence, or a control byte.
    let first = -1;
    for (let i = 0; i < b.length && first < 0; i++) {
      const c = b[i];
      if ((c < 0x20 && c !== 9 && c !== 10 && c !== 12 && c !== 13) || c === 0x7f) first = i;
      else if (c >= 0x80) {
        const len = c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : 2;
        try {
          new TextDecoder('utf-8', { fatal: true }).decode(b.subarray(i, i + len));
          i += len - 1;
        } catch {
          first = i;
        }
      }
    }
    expect(binaryOffset(b)).toBe(first);
    expect(() => logFileText(b)).toThrow(BinaryLogError);
    expect(() => logFileText(b)).toThrow(`this is not a text log (binary data at byte ${first})`);
  });

  it('refuses a text start followed by a NUL (a text log never holds one)', () => {
    const b = bytes('$EBQ*56\n', [0, 1, 2], 'more');
    expect(binaryOffset(b)).toBe(8);
  });

  it('reads a text log with a few bad bytes as text (its lines then fail one by one)', () => {
    const good = '$EBQ*56\r\n'.repeat(100);
    const b = bytes(good, [0xff, 0x07], '\n', good);
    // 2 bad bytes in ~1800 is far below the share that makes a file binary.
    expect(2 / b.length).toBeLessThan(BINARY_SHARE);
    expect(binaryOffset(b)).toBeUndefined();
    expect(() => fromLines(logFileText(b))).toThrow('line 101: "\\uFFFD\\x07" is not valid EB1/EB2');
  });

  it('takes UTF-8 text, a BOM and line breaks as text', () => {
    const b = bytes([0xef, 0xbb, 0xbf], 'time_ms,direction,raw\r\n# Größe 5 °C\tok\n');
    expect(binaryOffset(b)).toBeUndefined();
    expect(logFileText(b).startsWith('\uFEFFtime_ms,')).toBe(true);
  });

  it('judges the first TEXT_SNIFF_BYTES bytes: binary after a long text head is read as text', () => {
    const b = bytes('#'.repeat(TEXT_SNIFF_BYTES), Array.from(noise(4000)));
    expect(binaryOffset(b)).toBeUndefined();
  });

  it('counts overlong forms and surrogates as not UTF-8', () => {
    // C0 80 (overlong NUL), ED A0 80 (a surrogate), F4 90 80 80 (past U+10FFFF): 9 bad bytes in 12.
    const b = bytes([0xc0, 0x80, 0xed, 0xa0, 0x80, 0xf4, 0x90, 0x80, 0x80], 'abc');
    expect(binaryOffset(b)).toBe(0);
  });
});

describe('readable excerpts', () => {
  it('escapes controls as \\xNN and U+FFFD by name, and caps the length', () => {
    expect(readableExcerpt('7\uFFFDq\u000f\u0000\u007f\u0085ok')).toBe('"7\\uFFFDq\\x0F\\x00\\x7F\\x85ok"');
    expect(readableExcerpt('a"b\\c')).toBe('"a\\"b\\\\c"');
    const long = 'x'.repeat(EXCERPT_CHARS + 5);
    expect(readableExcerpt(long)).toBe(`"${'x'.repeat(EXCERPT_CHARS)}…"`);
    expect(readableExcerpt('😀'.repeat(3), 2)).toBe('"😀😀…"'); // code points, not UTF-16 halves
  });

  it('is what the CSV import quotes', () => {
    const csv = 'time_ms,direction,raw\r\n1,in,$EB\u0001\uFFFDQ\r\n';
    expect(() => fromCsv(csv)).toThrow(LogFormatError);
    expect(() => fromCsv(csv)).toThrow(/^line 2: raw line "\$EB\\x01\\uFFFDQ" is not valid EB1\/EB2/);
  });
});
