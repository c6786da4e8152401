/**
 * tests/fixtures/serial/golden.txt through the TypeScript codec: the C tests read the same
 * file, so board and page agree on every line, checksum and drop reason.
 */
import { describe as suite, expect, it } from 'vitest';
import { LineDecoder, encodeMessage, parseLine } from '../../src/serial/codec.ts';
import { ascii, describe, readGolden } from './helpers.ts';

const golden = readGolden();

suite('golden lines', () => {
  it('the fixture holds ok lines and a bad line for every drop reason', () => {
    expect(golden.ok.length).toBeGreaterThanOrEqual(13);
    expect(new Set(golden.bad.map((b) => b.reason))).toEqual(new Set(['checksum', 'unknown-type', 'field-count', 'range', 'syntax', 'too-long']));
  });

  it.each(golden.ok)('ok $line', ({ line, decoded }) => {
    const r = parseLine(line);
    if (!r.ok) throw new Error(`${line}: ${r.reason}: ${r.detail}`);
    expect(describe(r.message)).toBe(decoded);
    expect(encodeMessage(r.message)).toBe(line + '\r\n');
    // Through the streaming receiver, with and without the optional '\r'.
    for (const end of ['\r\n', '\n']) {
      const lines = new LineDecoder().pushLines(ascii(line + end));
      expect(lines.map((l) => describe(l.message))).toEqual([decoded]);
      expect(lines[0].raw).toBe(line);
    }
  });

  it.each(golden.bad)('bad $reason $line', ({ reason, line }) => {
    const r = parseLine(line);
    expect(r.ok).toBe(false);
    if (r.ok) return;
    expect(r.reason).toBe(reason);
    expect(r.detail.length).toBeGreaterThan(10);
    const d = new LineDecoder();
    const drops: string[] = [];
    const dec = new LineDecoder({ onDrop: (x) => drops.push(x.reason) });
    expect(d.push(ascii(line + '\r\n'))).toEqual([]);
    expect(d.drops[reason]).toBe(1);
    expect(d.dropTotal).toBe(1);
    dec.push(ascii(line + '\n'));
    expect(drops).toEqual([reason]);
  });
});
