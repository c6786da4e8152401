import { describe, expect, it } from 'vitest';
import { encodeMessage } from '../../src/serial/codec.ts';
import { logFileSizeProblem, MAX_LOG_FILE_BYTES, PACK_CHUNK, packRecords, readLogFile, unpackRecords } from '../../src/serial/logFileRead.ts';
import { toCsv } from '../../src/serial/telemetryLog.ts';

const T = (seq: number, t_ms: number) => encodeMessage({ type: 'telemetry', seq, t_ms, vbat_adc: 853, ibat_adc: 640, hall_period_us: 250_000, pot_adc: 100, rx_bad: 0 }).slice(0, -2);
const bytes = (s: string) => new TextEncoder().encode(s);
const HELLO = '$EBH,1,PIC16F877A ebike,8,50*61';

describe('a replay file, from bytes to records', () => {
  it('refuses a file over the limit by its size, naming both', () => {
    expect(logFileSizeProblem('ride.txt', MAX_LOG_FILE_BYTES)).toBeUndefined();
    expect(logFileSizeProblem('ride.txt', 50 * 1024 * 1024)).toBeUndefined();
    expect(logFileSizeProblem('huge.txt', MAX_LOG_FILE_BYTES + 1)).toMatch(/^huge\.txt is 64\.0 MiB; a replay reads at most 64\.0 MiB/);
  });

  it('reads a capture with a partial first line, saying what it skipped', () => {
    const r = readLogFile('cap.txt', bytes(['4F', HELLO, T(0, 100), T(1, 200)].join('\r\n')));
    expect(r.ok && r.records.map((x) => x.raw)).toEqual([HELLO, T(0, 100), T(1, 200)]);
    expect(r.ok && r.note).toMatch(/^cap\.txt: 1 line is not valid EB1\/EB2 and skipped, as the receiver drops them \(line 1: "4F" /);
  });

  it('refuses a capture with no board line, quoting its first line; and a CSV strictly, by its bad row', () => {
    expect(readLogFile('notes.txt', bytes('hello there\nsecond\n'))).toEqual({ ok: false, message: expect.stringMatching(/^notes\.txt holds no lines from a board \(line 1: "hello there" is not valid/) });
    const csv = toCsv([{ time_ms: 1, direction: 'in', raw: HELLO }]) + '2,in,telemetry,$EBT,1*00,,,,,,\r\n';
    expect(readLogFile('log.csv', bytes(csv))).toEqual({ ok: false, message: expect.stringMatching(/^log\.csv, line 3: /) });
    expect(readLogFile('img.bin', new Uint8Array([36, 0, 1, 2]))).toEqual({ ok: false, message: 'img.bin, this is not a text log (binary data at byte 1)' });
  });

  it('packs records into columns and back unchanged', async () => {
    const r = readLogFile('cap.txt', bytes([HELLO, '$EBQ*56', T(0, 100), T(1, 250)].join('\n')));
    if (!r.ok) throw new Error(r.message);
    expect(r.records.map((x) => x.direction)).toEqual(['in', 'out', 'in', 'in']);
    expect(await unpackRecords(packRecords(r.records).packed)).toEqual(r.records);
    expect(await unpackRecords(packRecords([]).packed)).toEqual([]);
    // Across chunks: PACK_CHUNK + 1 records come back in order.
    const many = Array.from({ length: PACK_CHUNK + 1 }, (_, i) => ({ time_ms: i * 100, direction: 'in' as const, raw: T(i % 65536, i * 100) }));
    const packed = packRecords(many).packed;
    expect(packed.raw.length).toBe(2);
    expect(await unpackRecords(packed)).toEqual(many);
  });
});
