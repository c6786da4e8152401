/**
 * Protocol EB2 through the TypeScript codec, against tests/fixtures/serial/eb2-golden.txt (the C
 * tests read the same file): the CRC-16/CCITT-FALSE check values, every golden line decoded and
 * re-encoded byte for byte, the drop reasons of a receiver that takes EB2 only, and mutants of
 * the golden lines — 100,000 adjacent swaps and 100,000 replacements of 1–3 bytes — of which
 * EB2 must accept none, while the XOR alone (the same messages in EB1 framing) lets many through.
 */
import { describe as suite, expect, it } from 'vitest';
import { LineDecoder, crc16, encodeMessage, parseLine, type Accept } from '../../src/serial/codec.ts';
import { ascii, describe, readGolden, seeded } from './helpers.ts';

const golden = readGolden('eb2-golden.txt');
const framingOf = (line: string): 1 | 2 => (line.length - line.indexOf('*') - 1 === 6 ? 2 : 1);

suite('EB2 golden lines', () => {
  it('CRC-16/CCITT-FALSE: the catalogue check value and the fixture values', () => {
    expect(crc16('123456789')).toBe(0x29b1);
    expect(golden.crc.length).toBeGreaterThanOrEqual(3);
    for (const { text, crc } of golden.crc) expect(crc16(text), text).toBe(crc);
  });

  it('the fixture holds at least 20 ok lines and 10 bad ones', () => {
    expect(golden.ok.length).toBeGreaterThanOrEqual(20);
    expect(golden.bad.length).toBeGreaterThanOrEqual(10);
  });

  it.each(golden.ok)('ok $line', ({ line, decoded }) => {
    const framing = framingOf(line);
    const r = parseLine(line, framing);
    if (!r.ok) throw new Error(`${line}: ${r.reason}: ${r.detail}`);
    expect(r.framing).toBe(framing);
    expect(describe(r.message)).toBe(decoded);
    expect(encodeMessage(r.message, framing)).toBe(line + '\r\n');
    const dec = new LineDecoder();
    dec.accept = framing;
    const lines = dec.pushLines(ascii(line + '\r\n'));
    expect(lines.map((l) => [describe(l.message), l.framing, l.raw])).toEqual([[decoded, framing, line]]);
    if (framing === 2) {
      // What an EB1 receiver (an EB1 board or page) makes of it: the wrong check length, a syntax drop.
      expect(parseLine(line, 1)).toMatchObject({ ok: false, reason: 'syntax' });
    }
  });

  it.each(golden.bad)('bad $reason $line', ({ reason, line }) => {
    const r = parseLine(line, 2);
    expect(r).toMatchObject({ ok: false, reason });
    if (r.ok) return;
    expect(r.detail.length).toBeGreaterThan(10);
    const dec = new LineDecoder();
    dec.accept = 2;
    expect(dec.push(ascii(line + '\r\n'))).toEqual([]);
    expect(dec.drops[reason]).toBe(1);
    expect(dec.dropTotal).toBe(1);
  });

  it('an intact EB1 line refused by an EB2-only receiver says what it was (a board that restarted)', () => {
    const drops: unknown[] = [];
    const dec = new LineDecoder({ onDrop: (d) => drops.push(d.refusedEb1) });
    dec.accept = 2;
    dec.push(ascii('$EBH,1,PIC16F877A ebike,8,50*61\r\n$EBG,3,100,100*5E\r\n'));
    expect(drops).toEqual([{ type: 'hello', version: 1, board: 'PIC16F877A ebike', adc_bits: 8, period_ms: 50 }, undefined]);
    expect(dec.drops.checksum).toBe(2);
    // Taking both framings, the same hello is read.
    dec.accept = 'any';
    expect(dec.pushLines(ascii('$EBH,1,PIC16F877A ebike,8,50*61\r\n')).map((l) => l.framing)).toEqual([1]);
  });
});

/** The C test's mutants (tests/native/test_protocol.c): swaps of two different adjacent bytes; 1–3 bytes replaced. */
function mutate(line: string, kind: 'swap' | 'replace', rand: () => number): string {
  const b = Array.from(line, (c) => c.charCodeAt(0));
  const pick = (n: number) => Math.floor(rand() * n);
  if (kind === 'swap') {
    for (let tries = 0; tries < 64; ++tries) {
      const i = pick(b.length - 1);
      if (b[i] === b[i + 1]) continue;
      [b[i], b[i + 1]] = [b[i + 1], b[i]];
      break;
    }
  } else {
    const k = 1 + pick(3);
    const r = pick(10);
    const style = r === 0 ? 'any' : r < 3 ? 'printable' : 'class'; // the same class keeps fields plausible: the hard case
    for (let j = 0; j < k; ++j) {
      const i = pick(b.length);
      const digit = b[i] >= 0x30 && b[i] <= 0x39;
      const upper = b[i] >= 0x41 && b[i] <= 0x5a;
      let c = style === 'any' ? pick(256) : style === 'printable' || !(digit || upper) ? 0x20 + pick(95) : digit ? 0x30 + pick(10) : 0x41 + pick(26);
      if (c === b[i]) c = b[i] === 0x39 ? 0x30 : b[i] === 0x5a ? 0x41 : b[i] + 1;
      b[i] = c;
    }
  }
  return String.fromCharCode(...b);
}

suite('EB2 against mutants of valid lines', () => {
  const eb2 = golden.ok.filter((g) => framingOf(g.line) === 2).map((g) => g.line);
  // The same messages in EB1 framing, for comparison.
  const eb1 = eb2.map((line) => {
    const r = parseLine(line, 2);
    if (!r.ok) throw new Error(line);
    return encodeMessage(r.message, 1).slice(0, -2);
  });

  for (const kind of ['swap', 'replace'] as const) {
    it(`0 of 100,000 ${kind === 'swap' ? 'adjacent swaps' : '1-3-byte replacements'} accepted (EB1's XOR passes many of the same)`, () => {
      const N = 100_000;
      const rand = seeded(kind === 'swap' ? 2026 : 2027);
      let changed = 0;
      const acceptedEb2: string[] = [];
      let acceptedEb1 = 0;
      for (let t = 0; t < N; ++t) {
        const k = Math.floor(rand() * eb2.length);
        const state = rand(); // one draw seeds both framings' mutants alike
        for (const [lines, accept] of [[eb2, 2], [eb1, 1]] as [string[], Accept][]) {
          const m = mutate(lines[k], kind, seeded(Math.floor(state * 2 ** 32)));
          if (m === lines[k]) continue;
          const ok = parseLine(m, accept).ok;
          if (accept === 2) {
            ++changed;
            if (ok) acceptedEb2.push(m);
          } else if (ok) ++acceptedEb1;
        }
      }
      console.log(`EB2 ${kind}: ${acceptedEb2.length} of ${changed} changed lines accepted; EB1 framing of the same: ${acceptedEb1} (${((100 * acceptedEb1) / N).toFixed(1)} %)`);
      expect(changed).toBeGreaterThanOrEqual(N * 0.99);
      expect(acceptedEb2).toEqual([]);
      expect(acceptedEb1).toBeGreaterThan(kind === 'swap' ? N / 5 : N / 1000);
    });
  }
});
