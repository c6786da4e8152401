/** The serial log: persistence through a store, CSV round trip, raw captures, bad files. */
import { describe, expect, it } from 'vitest';
import { encodeMessage } from '../../src/serial/codec.ts';
import { CSV_COLUMNS, LogFormatError, LogStoreError, MemoryLogStore, TelemetryLog, fromCsv, fromLines, toCsv, type LogRecord } from '../../src/serial/telemetryLog.ts';
import { Connection } from '../../src/serial/connection.ts';
import { logConnection } from '../../src/serial/logConnection.ts';
import { ReplayTransport } from '../../src/serial/replayTransport.ts';
import { FakeTransport, ManualClock } from './fakes.ts';

const line = (m: Parameters<typeof encodeMessage>[0]) => encodeMessage(m).slice(0, -2);
const T = (seq: number, t_ms: number) => line({ type: 'telemetry', seq, t_ms, vbat_adc: 853, ibat_adc: 640, hall_period_us: 250_000, pot_adc: 100, rx_bad: 0 });

const sample: LogRecord[] = [
  { time_ms: 12.5, direction: 'out', raw: '$EBQ*56' },
  { time_ms: 20.125, direction: 'in', raw: '$EBH,1,PIC16F877A ebike,8,50*61' },
  { time_ms: 21, direction: 'in', raw: '$EBL,1,OFF   G3 y 100  *29' },
  { time_ms: 22, direction: 'in', raw: line({ type: 'lcd', row: 0, text: 'a,"b" <c>' }) },
  { time_ms: 23, direction: 'in', raw: line({ type: 'lcd', row: 1, text: '=HYPERLINK(1)' }) },
  { time_ms: 24, direction: 'in', raw: line({ type: 'lcd', row: 1, text: 'x\ny' }) },
  { time_ms: 120, direction: 'in', raw: T(1, 1700) },
  { time_ms: 130, direction: 'out', raw: '$EBK,2*52' },
];

describe('CSV', () => {
  it('writes a header and decoded columns as plain, CSV-escaped text', () => {
    const csv = toCsv(sample);
    const rows = csv.split('\r\n');
    expect(rows[0]).toBe(CSV_COLUMNS.join(','));
    expect(rows[0]).toBe('time_ms,direction,type,raw,battery_v,battery_a,wheel_speed_mps,pot_adc,lcd_row,lcd_text');
    expect(rows[1]).toBe('12.5,out,query,$EBQ*56,,,,,,');
    expect(rows[3]).toBe('21,in,lcd,"$EBL,1,OFF   G3 y 100  *29",,,,,1,"OFF   G3 y 100  "');
    expect(rows[4]).toContain(',0,"a,""b"" <c>"');
    expect(rows[5]).toContain(",1,'=HYPERLINK(1)"); // not a formula in a spreadsheet
    expect(csv).toContain('"x\ny"');
    const t = rows.find((r) => r.includes('telemetry'))!;
    expect(t).toBe('120,in,telemetry,"$EBT,1,1700,853,640,250000,100,0*' + T(1, 1700).slice(-2) + '",50.029,5.000,8.407,100,,');
    expect(csv.endsWith('\r\n')).toBe(true);
  });

  it('round trips exactly', () => {
    expect(fromCsv(toCsv(sample))).toEqual(sample);
    expect(fromCsv('\ufeff' + toCsv(sample).replace(/\r\n/g, '\n'))).toEqual(sample); // BOM, bare newlines
    expect(fromCsv(toCsv([]))).toEqual([]);
  });

  it.each([
    ['', /line 1: the file is empty/],
    ['a,b\r\n', /line 1: the header needs the columns time_ms, direction and raw/],
    ['time_ms,direction,raw\r\n1,in,$EBQ*56\r\nx,in,$EBQ*56\r\n', /^line 3: time_ms "x" is not a number/],
    ['time_ms,direction,raw\r\n1,in,$EBQ*56\r\n2,sideways,$EBQ*56\r\n', /^line 3: direction "sideways"/],
    ['time_ms,direction,raw\r\n1,in,$EBQ*57\r\n', /^line 2: raw line "\$EBQ\*57" is not valid EB1\/EB2 \(checksum/],
    ['time_ms,direction,raw\r\n1,in\r\n', /^line 2: 2 fields, the header has 3/],
    ['time_ms,direction,raw\r\n5,in,$EBQ*56\r\n4,in,$EBQ*56\r\n', /^line 3: time_ms 4 is before/],
    ['time_ms,direction,type,raw\r\n1,in,gear,$EBQ*56\r\n', /^line 2: type "gear" does not match the raw line, which is query/],
    ['time_ms,direction,raw\r\n1,in,"$EBQ*56\r\n', /^line 2: a quoted field is never closed/],
    ['time_ms,direction,raw\r\n1,in,"$EBQ*56"x\r\n', /^line 2: unexpected "x" after a quoted field/],
  ])('a malformed file names the line: %j', (text, message) => {
    expect(() => fromCsv(text)).toThrow(LogFormatError);
    expect(() => fromCsv(text)).toThrow(message);
  });

  it('counts lines inside quoted fields for the line number', () => {
    const csv = toCsv(sample) + '999,in,$EBQ*55\r\n';
    expect(() => fromCsv(csv)).toThrow(/^line 11: /); // 1 header + 8 records + the quoted newline
  });
});

describe('raw captures', () => {
  it('takes times from the board clock (across the 2³² wrap) and directions from the types', () => {
    const capture = [
      '# captured with a terminal',
      '$EBQ*56',
      '$EBH,1,PIC16F877A ebike,8,50*61',
      T(1, 2 ** 32 - 50),
      '$EBK,2,R*2C',
      '',
      T(2, 50),
      T(3, 150) + '\r',
    ].join('\n');
    expect(fromLines(capture)).toEqual([
      { time_ms: 0, direction: 'out', raw: '$EBQ*56' },
      { time_ms: 0, direction: 'in', raw: '$EBH,1,PIC16F877A ebike,8,50*61' },
      { time_ms: 0, direction: 'in', raw: T(1, 2 ** 32 - 50) },
      { time_ms: 0, direction: 'in', raw: '$EBK,2,R*2C' },
      { time_ms: 100, direction: 'in', raw: T(2, 50) },
      { time_ms: 200, direction: 'in', raw: T(3, 150) },
    ]);
  });

  it('names the first bad line', () => {
    expect(() => fromLines('$EBQ*56\n\n$EBG,10,100,100*6D\n')).toThrow(/^line 3: "\$EBG,10,100,100\*6D" is not valid EB1\/EB2 \(range: G field 1 \(gear\): 10 is out of range 1..9\)/);
  });
});

describe('log and store', () => {
  it('keeps records in memory at once and writes them to the store in batches', async () => {
    const clock = new ManualClock();
    const store = new MemoryLogStore();
    const log = new TelemetryLog({ store, clock, flushDelay_ms: 250, flushRecords: 500 });
    for (let i = 0; i < 10; ++i) log.record('in', i * 10 + 0.0004, T(i, i * 100));
    expect(log.size).toBe(10);
    expect(log.records[0].time_ms).toBe(0); // rounded to 1 µs
    expect(store.records.length).toBe(0);
    await clock.advance(250);
    expect(store.appendCalls).toBe(1);
    expect(store.records).toEqual(log.records);
    for (let i = 0; i < 500; ++i) log.record('in', 1000 + i, '$EBQ*56');
    await clock.advance(0); // 500 pending: written without waiting
    expect(store.appendCalls).toBe(2);
    expect(log.unsaved).toBe(0);
    const again = await TelemetryLog.restore({ store, clock });
    expect(again.records).toEqual(log.records);
  });

  it('a full store loses nothing: records stay in memory, the error is reported once, retry writes them in order', async () => {
    const clock = new ManualClock();
    const store = new MemoryLogStore();
    const errors: LogStoreError[] = [];
    const log = new TelemetryLog({ store, clock, onStorageError: (e) => errors.push(e) });
    log.record('in', 1, '$EBQ*56');
    store.failNext = new LogStoreError('full', 'browser storage is full');
    await clock.advance(250);
    for (let i = 2; i < 6; ++i) log.record('in', i, '$EBQ*56');
    await clock.advance(5000);
    expect(errors.map((e) => [e.kind, e.message])).toEqual([['full', 'browser storage is full']]);
    expect(log.storageError?.kind).toBe('full');
    expect(store.appendCalls).toBe(1); // paused after the failure
    expect(log.size).toBe(5);
    expect(log.unsaved).toBe(5);
    expect(await log.retryStorage()).toBeUndefined();
    expect(store.records.map((r) => r.time_ms)).toEqual([1, 2, 3, 4, 5]);
    expect(log.toCsv()).toBe(toCsv(log.records));
  });

  it('a store that throws something else is reported as failed, in words', async () => {
    const store = new MemoryLogStore();
    const log = new TelemetryLog({ store, clock: new ManualClock() });
    store.append = () => Promise.reject(new Error('disk on fire'));
    log.record('in', 1, '$EBQ*56');
    const e = await log.flush();
    expect(e?.kind).toBe('failed');
    expect(e?.message).toBe('could not store the serial log (disk on fire); it is kept in memory');
    expect(log.size).toBe(1);
  });

  it('is bounded: the oldest records go first, in memory and in the store', async () => {
    const store = new MemoryLogStore(1000);
    const log = new TelemetryLog({ store, clock: new ManualClock(), maxRecords: 1000 });
    for (let i = 0; i < 5000; ++i) log.record('in', i, '$EBQ*56');
    await log.flush();
    expect(log.size).toBeLessThanOrEqual(1010);
    expect(log.records.at(-1)?.time_ms).toBe(4999);
    expect(log.droppedOldest + log.size).toBe(5000);
    expect(store.records.length).toBe(1000);
    expect(store.records[0].time_ms).toBe(4000);
    await log.clear();
    expect(log.size).toBe(0);
    expect(store.records.length).toBe(0);
  });
});

describe('recording a connection', () => {
  it('logs lines in and out with page times, and replays them', async () => {
    const clock = new ManualClock();
    const port = new FakeTransport();
    port.board = (l) => (l === '$EBQ*56' ? '$EBH,1,PIC16F877A ebike,8,50*61\r\n' : undefined);
    const conn = new Connection(port, { clock });
    const log = new TelemetryLog({ clock });
    const stop = logConnection(conn, log);
    await clock.advance(1000);
    await conn.connect();
    await clock.advance(100);
    port.receive(T(0, 100) + '\r\n');
    await conn.sendKey('2');
    stop();
    port.receive(T(1, 200) + '\r\n');
    expect(log.records).toEqual([
      { time_ms: 1000, direction: 'out', raw: '$EBQ*56' },
      { time_ms: 1000, direction: 'in', raw: '$EBH,1,PIC16F877A ebike,8,50*61' },
      { time_ms: 1100, direction: 'in', raw: T(0, 100) },
      { time_ms: 1100, direction: 'out', raw: '$EBK,2*52' },
    ]);
    await conn.close();
    // The recording drives a second connection through a replay.
    const replay = new ReplayTransport(fromCsv(log.toCsv()), { clock });
    const again = new Connection(replay, { clock });
    const seen: string[] = [];
    again.on('message', (m) => seen.push(m.message.type));
    await again.connect();
    await clock.advance(200);
    expect(seen).toEqual(['hello', 'telemetry']);
    expect(again.state).toBe('disconnected'); // the end of the recording
  });
});
