/** The EB1 codec on synthetic bytes: framing, noise, overlong lines, round trips, text safety. */
import { describe as suite, expect, it } from 'vitest';
import {
  LINE_CONTENT_MAX_BYTES,
  LineDecoder,
  WHEEL_CIRCUMFERENCE_M,
  checksumHex,
  encodeMessage,
  encodeMessageBytes,
  parseLine,
  telemetryToSample,
} from '../../src/serial/codec.ts';
import type { BoardKey, BoardMessage } from '../../src/serial/messages.ts';
import { ascii, describe, randomBytes, readGolden, seeded } from './helpers.ts';

const golden = readGolden();
const stream = ascii(golden.ok.map((g) => g.line + '\r\n').join(''));
const expected = golden.ok.map((g) => g.decoded);

/** A line with a correct checksum around any body. */
const frame = (body: string) => `$${body}*${checksumHex(body)}`;

suite('framing', () => {
  it('a stream split at every byte boundary decodes the same', () => {
    for (let cut = 0; cut <= stream.length; ++cut) {
      const d = new LineDecoder();
      const got = [...d.push(stream.subarray(0, cut)), ...d.push(stream.subarray(cut))];
      expect(got.map(describe), `cut at ${cut}`).toEqual(expected);
      expect(d.dropTotal).toBe(0);
    }
  });

  it('byte by byte decodes the same', () => {
    const d = new LineDecoder();
    const got: BoardMessage[] = [];
    for (const b of stream) got.push(...d.push(Uint8Array.of(b)));
    expect(got.map(describe)).toEqual(expected);
  });

  it('reads a valid line after 1 MB of seeded random noise, and never holds more than a line', () => {
    const noise = randomBytes(1 << 20, 1234);
    const d = new LineDecoder();
    const fromNoise = d.push(noise);
    // Random bytes may, with checksum odds of 1/256 and a valid body, form a line; none did for this seed.
    expect(fromNoise).toEqual([]);
    expect(d.dropTotal).toBeGreaterThan(1000); // noise holds ~4096 '$'
    const got = d.pushLines(ascii('$EBG,3,100,100*5F\r\n'));
    expect(got.map((l) => describe(l.message))).toEqual(['gear gear=3 setpoint_adc=100 position_adc=100']);
    expect(got[0].raw).toBe('$EBG,3,100,100*5F');
  });

  it("a '$' inside noise opens a line that the next '$' discards", () => {
    const d = new LineDecoder();
    const drops: string[] = [];
    const d2 = new LineDecoder({ onDrop: (x) => drops.push(x.reason) });
    const bytes = ascii('xx$EBG,3,1\x00\xff$EB$$EBT,1$EBG,3,100,100*5F\r\n');
    expect(d.push(bytes).map(describe)).toEqual(['gear gear=3 setpoint_adc=100 position_adc=100']);
    expect(d.drops.syntax).toBe(4); // the four cut lines; 'xx' before any '$' is not a line
    d2.push(bytes);
    expect(drops).toEqual(['syntax', 'syntax', 'syntax', 'syntax']);
    // A line whose '\n' never came is cut by the '$' of a line that ends mid-noise.
    expect(d.push(ascii('$EBK,2,R*2C\r\n\x01\x02$EBK,2,R*2C\n'))).toHaveLength(2);
  });

  it('drops an overlong line whole, once, up to its newline', () => {
    const d = new LineDecoder();
    const long = '$EBL,0,' + 'A'.repeat(5000) + '*00\r\n';
    expect(d.push(ascii(long + '$EBQ*56\r\n')).map(describe)).toEqual(['query']);
    expect(d.drops['too-long']).toBe(1);
    // An overlong line cut by '$' counts as too-long, once.
    expect(d.push(ascii('$' + 'B'.repeat(200) + '$EBQ*56\n')).map(describe)).toEqual(['query']);
    expect(d.drops['too-long']).toBe(2);
    expect(d.dropTotal).toBe(2);
  });

  it('takes a line of exactly 94 bytes before its terminator, and drops 95', () => {
    const hello94 = frame('EBH,1,' + '%3C'.repeat(26) + ',10,50');
    expect(hello94.length).toBe(LINE_CONTENT_MAX_BYTES);
    const d = new LineDecoder();
    expect(d.push(ascii(hello94 + '\r\n')).map(describe)).toEqual([`hello version=1 board='${'<'.repeat(26)}' adc_bits=10 period_ms=50`]);
    const hello95 = frame('EBH,1,' + '%3C'.repeat(25) + 'AAAA,10,50');
    expect(hello95.length).toBe(95);
    expect(d.push(ascii(hello95 + '\r\n'))).toEqual([]);
    expect(d.push(ascii(hello95 + '\n'))).toEqual([]);
    expect(d.drops['too-long']).toBe(2);
  });

  it('strips one \\r only, and a bare \\r inside a line is a syntax fault', () => {
    const d = new LineDecoder();
    expect(d.push(ascii('$EBQ*56\r\r\n$EBQ\r*56\n'))).toEqual([]);
    expect(d.drops.syntax).toBe(2);
  });

  it('reset() forgets a half line without counting it', () => {
    const d = new LineDecoder();
    d.push(ascii('$EBG,3,1'));
    d.reset();
    expect(d.push(ascii('00,100*5F\r\n'))).toEqual([]);
    expect(d.dropTotal).toBe(0);
  });
});

suite('parse details', () => {
  it.each([
    ['$EBG,10,100,100*6D', 'range', 'field 1 (gear): 10 is out of range 1..9'],
    ['$EBG,3,100*42', 'field-count', 'G takes 3 fields (gear, setpoint_adc, position_adc), got 2'],
    ['$EBZ,1*40', 'unknown-type', "unknown message type 'Z'"],
    ['$EBG,3,100,100*5E', 'checksum', "checksum '5E' does not match the line's 5F"],
    ['$EBG,3,100,100', 'syntax', "no '*'"],
    ['$EBL,0,bad%zzescape*38', 'syntax', "field 2 (text): '%zz'"],
  ])('%s → %s naming the problem', (line, reason, words) => {
    const r = parseLine(line);
    expect(r).toMatchObject({ ok: false, reason });
    if (!r.ok) expect(r.detail).toContain(words);
  });

  it('follows the order of native/protocol.h when a line has several faults', () => {
    // Non-printable before '*' is frame syntax, ahead of the (wrong) checksum.
    expect(parseLine('$EBG,3\x01,100*00')).toMatchObject({ reason: 'syntax' });
    // A wrong checksum wins over an unknown type.
    expect(parseLine('$EBZ,1*41')).toMatchObject({ reason: 'checksum' });
    // Field count before field contents; the first bad field names the drop.
    expect(parseLine(frame('EBG,x,y'))).toMatchObject({ reason: 'field-count' });
    expect(parseLine(frame('EBG,10,1x0,100'))).toMatchObject({ reason: 'range' });
    expect(parseLine(frame('EBG,1x,2000,100'))).toMatchObject({ reason: 'syntax' });
    // Syntax anywhere in a text field wins over its length.
    expect(parseLine(frame('EBL,0,' + 'A'.repeat(20) + '%zz'))).toMatchObject({ reason: 'syntax' });
    expect(parseLine(frame('EBL,0,' + 'A'.repeat(33)))).toMatchObject({ reason: 'range' });
  });

  it('rejects header, integer, hex and name faults', () => {
    expect(parseLine(frame('EBGG,1'))).toMatchObject({ reason: 'syntax' });
    expect(parseLine(frame('EBg,1'))).toMatchObject({ reason: 'syntax' });
    expect(parseLine(frame('EB'))).toMatchObject({ reason: 'syntax' });
    expect(parseLine(frame('EBQ,'))).toMatchObject({ reason: 'field-count' });
    expect(parseLine(frame('EBG,+3,100,100'))).toMatchObject({ reason: 'syntax' });
    expect(parseLine(frame('EBG,-,100,100'))).toMatchObject({ reason: 'syntax' });
    expect(parseLine(frame('EBP,-000000000001,0,0'))).toMatchObject({ reason: 'syntax' }); // 13 characters
    expect(parseLine(frame('EBG,003,0100,100'))).toMatchObject({ ok: true, message: { gear: 3, setpoint_adc: 100 } });
    expect(parseLine(frame('EBM,OFF,ff,MAIN,0'))).toMatchObject({ reason: 'syntax' });
    expect(parseLine(frame('EBM,off,FF,MAIN,0'))).toMatchObject({ reason: 'range' });
    expect(parseLine(frame('EBM,OFF,FF,MAIN,2'))).toMatchObject({ reason: 'range' });
    expect(parseLine(frame('EBK,2,X'))).toMatchObject({ reason: 'range' });
    expect(parseLine(frame('EBK,%32,R'))).toMatchObject({ ok: true, message: { key: '2' } }); // an escape that needs none
    expect(parseLine(frame('EBK,*'))).toMatchObject({ reason: 'syntax' }); // two '*'
    expect(parseLine(frame('EBK,22'))).toMatchObject({ reason: 'range' });
    expect(parseLine(frame('EBH,0,x,8,50'))).toMatchObject({ reason: 'range' });
    expect(parseLine(frame('EBH,1,x,9,50'))).toMatchObject({ reason: 'range' });
    expect(parseLine(frame('EBT,0,4294967295,0,0,2147483647,0,65535'))).toMatchObject({ ok: true, message: { t_ms: 4294967295 } });
    expect(parseLine(frame('EBT,0,4294967296,0,0,0,0,0'))).toMatchObject({ reason: 'range' });
    expect(parseLine(frame('EBT,65536,0,0,0,0,0,0'))).toMatchObject({ reason: 'range' });
    expect(parseLine(frame('EBL,0,%00'))).toMatchObject({ reason: 'range' });
  });

  it('reports the version of a hello it does not know, whatever its fields', () => {
    expect(parseLine(frame('EBH,3,future,8,50'))).toMatchObject({ ok: true, message: { type: 'hello', version: 3 } });
    expect(parseLine(frame('EBH,3,future,8,50,new'))).toMatchObject({ ok: false, reason: 'field-count', helloVersion: 3 });
    // Versions 1 and 2 (EB2) are known: a malformed one is an ordinary drop.
    expect(parseLine(frame('EBH,2,future,8,50,new'))).toEqual({ ok: false, reason: 'field-count', detail: expect.any(String) });
    expect(parseLine(frame('EBH,7,x,12,50'))).toMatchObject({ ok: false, reason: 'range', helloVersion: 7 });
    const versions: (number | undefined)[] = [];
    new LineDecoder({ onDrop: (d) => versions.push(d.helloVersion) }).push(ascii(frame('EBH,3') + '\r\n' + '$EBG,1*00\r\n'));
    expect(versions).toEqual([3, undefined]);
  });
});

suite('text is plain text', () => {
  const xss = '<img src=x onerror=alert(1)>';

  it('an HTML-looking board name decodes to that literal text and encodes with %3C/%3E', () => {
    const line = encodeMessage({ type: 'hello', version: 1, board: xss, adc_bits: 8, period_ms: 50 });
    expect(line).toBe('$EBH,1,%3Cimg src=x onerror=alert(1)%3E,8,50*' + checksumHex('EBH,1,%3Cimg src=x onerror=alert(1)%3E,8,50') + '\r\n');
    expect(line).not.toMatch(/[<>]/);
    const back = parseLine(line);
    expect(back).toMatchObject({ ok: true, message: { board: xss } });
    const lines = new LineDecoder().pushLines(ascii(line));
    expect(lines[0].raw).not.toMatch(/[<>]/); // the log's raw text stays inert
  });

  it('the same text on an LCD row decodes to the literal text; a row longer than 32 characters is a range drop', () => {
    expect(parseLine('$EBL,1,%3Cimg src=x onerror=alert(1)%3E*22')).toMatchObject({ ok: true, message: { type: 'lcd', row: 1, text: xss } });
    expect(encodeMessage({ type: 'lcd', row: 1, text: xss })).toBe('$EBL,1,%3Cimg src=x onerror=alert(1)%3E*22\r\n');
    expect(() => encodeMessage({ type: 'lcd', row: 1, text: xss + 'abcde' })).toThrow(/lcd\.text: 33 characters, at most 32/);
  });

  it('raw < > $ , % in a text field are syntax faults: the board must escape them', () => {
    for (const c of ['<', '>', '%']) expect(parseLine(frame(`EBL,0,a${c}b`)), c).toMatchObject({ reason: 'syntax' });
  });

  it('every byte 0x01–0xFF survives a round trip, one character per byte', () => {
    for (let b = 1; b < 256; ++b) {
      const text = 'a' + String.fromCharCode(b);
      const line = encodeMessage({ type: 'lcd', row: 0, text });
      expect(parseLine(line), `byte ${b}`).toEqual({ ok: true, message: { type: 'lcd', row: 0, text }, framing: 1 });
    }
    expect(() => encodeMessage({ type: 'lcd', row: 0, text: 'é€' })).toThrow(/U\+20AC/);
    expect(() => encodeMessage({ type: 'lcd', row: 0, text: 'a\0' })).toThrow(/NUL/);
  });
});

suite('encoding', () => {
  it('refuses out-of-range values naming the field', () => {
    expect(() => encodeMessage({ type: 'gear', gear: 10, setpoint_adc: 0, position_adc: 0 })).toThrow(/gear\.gear: 10/);
    expect(() => encodeMessage({ type: 'pid', kp: 1.5, ki_milli: 0, kd: 0 })).toThrow(/pid\.kp/);
    expect(() => encodeMessage({ type: 'key', key: 'A' as BoardKey })).toThrow(/key\.key/);
    expect(() => encodeMessage({ type: 'hello', version: 1, board: '%'.repeat(32), adc_bits: 8, period_ms: 50 })).toThrow(/would be 113 bytes, at most 96/);
  });

  it('writes K with its key escaped and no source from the page', () => {
    expect(encodeMessage({ type: 'key', key: '*' })).toBe(frame('EBK,%2A') + '\r\n');
    expect(new TextDecoder().decode(encodeMessageBytes({ type: 'query' }))).toBe('$EBQ*56\r\n');
  });
});

/** A random valid message of any type. */
function randomMessage(rand: () => number): BoardMessage {
  const int = (lo: number, hi: number) => lo + Math.floor(rand() * (hi - lo + 1));
  const pick = <T>(xs: readonly T[]): T => xs[int(0, xs.length - 1)];
  const text = (max: number) => {
    let s = '';
    const n = int(0, max);
    // Mostly printable, sometimes bytes that need escapes.
    for (let i = 0; i < n; ++i) s += String.fromCharCode(rand() < 0.8 ? int(0x20, 0x7e) : int(1, 255));
    return s;
  };
  const keys: BoardKey[] = ['0', '1', '2', '3', '4', '5', '6', '7', '8', '9', '*', '#'];
  switch (int(0, 7)) {
    case 0:
      return { type: 'hello', version: int(1, 2 ** 31 - 1), board: text(int(0, 1) ? 32 : 16), adc_bits: pick([8, 10] as const), period_ms: int(1, 65535) };
    case 1:
      return { type: 'lcd', row: pick([0, 1] as const), text: text(16) };
    case 2:
      return rand() < 0.5 ? { type: 'key', key: pick(keys) } : { type: 'key', key: pick(keys), source: pick(['L', 'R'] as const) };
    case 3:
      return { type: 'mode', mode: pick(['OFF', 'POWER', 'REGEN'] as const), portb: int(0, 255), screen: pick(['MAIN', 'GEAR'] as const), wait: rand() < 0.5 };
    case 4:
      return { type: 'gear', gear: int(1, 9), setpoint_adc: int(0, 1023), position_adc: int(0, 1023) };
    case 5:
      return { type: 'telemetry', seq: int(0, 65535), t_ms: int(0, 2 ** 32 - 1), vbat_adc: int(0, 1023), ibat_adc: int(0, 1023), hall_period_us: int(0, 2 ** 31 - 1), pot_adc: int(0, 1023), rx_bad: int(0, 65535) };
    case 6:
      return { type: 'query' };
    default:
      return { type: 'pid', kp: int(-32768, 32767), ki_milli: int(-32768, 32767), kd: int(-32768, 32767) };
  }
}

suite('property: random messages round trip', () => {
  it('5000 seeded messages encode, decode (in random chunks) and re-encode identically', () => {
    const rand = seeded(42);
    const messages: BoardMessage[] = [];
    let wire = '';
    let tooLong = 0;
    while (messages.length < 5000) {
      const m = randomMessage(rand);
      let line: string;
      try {
        line = encodeMessage(m);
      } catch (e) {
        // Only an H whose name needs many escapes may not fit in 96 bytes.
        expect(m.type).toBe('hello');
        expect(String(e)).toMatch(/at most 96/);
        ++tooLong;
        continue;
      }
      expect(line.length).toBeLessThanOrEqual(96);
      const r = parseLine(line);
      expect(r).toEqual({ ok: true, message: m, framing: 1 });
      messages.push(m);
      wire += line;
    }
    const bytes = ascii(wire);
    const d = new LineDecoder();
    const got: BoardMessage[] = [];
    for (let i = 0; i < bytes.length; ) {
      const n = 1 + Math.floor(rand() * 200);
      got.push(...d.push(bytes.subarray(i, i + n)));
      i += n;
    }
    expect(got).toEqual(messages);
    expect(got.map((m) => encodeMessage(m)).join('')).toBe(wire);
    expect(d.dropTotal).toBe(0);
    expect(tooLong).toBeLessThan(500);
  });

  it('a line with one flipped bit is never misread', () => {
    const rand = seeded(7);
    const d = new LineDecoder();
    for (let k = 0; k < 2000; ++k) {
      const m = randomMessage(rand);
      let line: string;
      try {
        line = encodeMessage(m);
      } catch {
        continue;
      }
      const bytes = ascii(line);
      const at = Math.floor(rand() * (bytes.length - 2)); // not the terminator
      bytes[at] ^= 1 << Math.floor(rand() * 8);
      // XOR catches every single-bit flip between '$' and '*' and in the checksum; a flipped
      // '$' or a new '$'/'\n' breaks the framing instead.
      expect(d.push(bytes)).toEqual([]);
    }
  });
});

suite('telemetry scaling', () => {
  it('scales by the doc: V = c·60/1023, I = (c − 512)·20/512, speed = 2π·0.3345 m / period', () => {
    const s = telemetryToSample({ type: 'telemetry', seq: 1, t_ms: 1700, vbat_adc: 853, ibat_adc: 640, hall_period_us: 250_000, pot_adc: 100, rx_bad: 0 });
    expect(s.t_ms).toBe(1700);
    expect(s.battery_v).toBeCloseTo(50.029, 3);
    expect(s.battery_a).toBe(5);
    expect(s.wheel_speed_mps).toBeCloseTo(WHEEL_CIRCUMFERENCE_M / 0.25, 12);
    expect(s.wheel_speed_mps).toBeCloseTo(8.4069, 4);
    expect(s.pot_adc).toBe(100);
    expect(telemetryToSample({ type: 'telemetry', seq: 1, t_ms: 0, vbat_adc: 0, ibat_adc: 0, hall_period_us: 0, pot_adc: 0, rx_bad: 0 })).toEqual({
      t_ms: 0,
      battery_v: 0,
      battery_a: -20,
      wheel_speed_mps: 0,
      pot_adc: 0,
    });
  });
});
