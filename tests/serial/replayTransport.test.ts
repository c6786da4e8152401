/** Replay of a recorded log: original spacing over a speed factor, or as fast as possible. */
import { describe, expect, it } from 'vitest';
import { encodeMessage, LineDecoder } from '../../src/serial/codec.ts';
import { Connection } from '../../src/serial/connection.ts';
import { ReplayTransport } from '../../src/serial/replayTransport.ts';
import { fromCsv, toCsv, type LogRecord } from '../../src/serial/telemetryLog.ts';
import { ManualClock } from './fakes.ts';

const records: LogRecord[] = [
  { time_ms: 1000, direction: 'out', raw: '$EBQ*56' },
  { time_ms: 1010, direction: 'in', raw: '$EBH,1,PIC16F877A ebike,8,50*61' },
  { time_ms: 1010, direction: 'in', raw: '$EBG,3,100,100*5F' },
  { time_ms: 1110, direction: 'in', raw: '$EBT,17,1700,853,512,0,100,0*46' },
  { time_ms: 2010, direction: 'out', raw: '$EBK,2*52' },
  { time_ms: 3010, direction: 'in', raw: '$EBK,2,R*2C' },
];

function play(speed: number | 'max', clock = new ManualClock()) {
  const t = new ReplayTransport(fromCsv(toCsv(records)), { clock, speed });
  const got: { at: number; raws: string[] }[] = [];
  const decoder = new LineDecoder();
  const closes: string[] = [];
  const notices: string[] = [];
  t.onData = (bytes) => got.push({ at: clock.now(), raws: decoder.pushLines(bytes).map((l) => l.raw) });
  t.onClose = (reason, detail) => closes.push(`${reason}: ${detail}`);
  t.onNotice = (text) => notices.push(text);
  return { t, clock, got, closes, notices };
}

describe('replay', () => {
  it('keeps the recorded spacing of the board → page lines at speed 1', async () => {
    const { t, clock, got, closes } = play(1);
    await t.open();
    await clock.advance(5000);
    expect(got).toEqual([
      { at: 0, raws: ['$EBH,1,PIC16F877A ebike,8,50*61', '$EBG,3,100,100*5F'] },
      { at: 100, raws: ['$EBT,17,1700,853,512,0,100,0*46'] },
      { at: 2000, raws: ['$EBK,2,R*2C'] },
    ]);
    expect(closes).toEqual(['closed: end of the recording']);
    expect(t.isOpen).toBe(false);
  });

  it('divides the spacing by the speed factor, and can change it midway', async () => {
    const a = play(4);
    await a.t.open();
    await a.clock.advance(1000);
    expect(a.got.map((g) => g.at)).toEqual([0, 25, 500]);

    const b = play(1);
    await b.t.open();
    await b.clock.advance(1000); // log time 1000 ms after the hello
    b.t.setSpeed(10); // 1000 ms of log left → 100 ms
    await b.clock.advance(1000);
    expect(b.got.map((g) => g.at)).toEqual([0, 100, 1100]);
  });

  it("'max' hands everything over without waiting, in slices", async () => {
    const clock = new ManualClock();
    const many: LogRecord[] = Array.from({ length: 1000 }, (_, i) => ({ time_ms: i * 100, direction: 'in', raw: '$EBQ*56' }));
    const t = new ReplayTransport(many, { clock, speed: 'max', linesPerSlice: 300 });
    const chunks: number[] = [];
    t.onData = (b) => chunks.push(b.length / 9);
    await t.open();
    await clock.advance(0);
    expect(chunks).toEqual([300, 300, 300, 100]);
    expect(clock.now()).toBe(0);
    expect(t.isOpen).toBe(false);
  });

  it('accepts writes and ignores them, saying so once', async () => {
    const { t, notices, clock } = play(1);
    await t.open();
    await t.write(new Uint8Array(9));
    await t.write(new Uint8Array(9));
    expect(notices).toEqual(['replay of 4 lines: bytes written to a replay are ignored (the recording cannot answer)']);
    await t.close();
    expect(notices[1]).toBe('replay of 4 lines: 18 bytes written during the replay were ignored');
    await expect(t.write(new Uint8Array(1))).rejects.toThrow(/not open/);
    await clock.advance(10_000);
  });

  it('close() stops it; open() starts again from the first line', async () => {
    const { t, clock, got, closes } = play(1);
    await t.open();
    await clock.advance(50);
    await t.close();
    await clock.advance(5000);
    expect(got.length).toBe(1);
    expect(closes).toEqual(['closed: undefined']);
    await t.open();
    await clock.advance(5000);
    expect(got.length).toBe(4);
    expect(() => t.setSpeed(0)).toThrow(/positive factor/);
  });
});

describe('a replayed capture of an EB2 board (V before each EB1 hello)', () => {
  const V = '$EBV,2*4F';
  const H1 = '$EBH,1,PIC16F877A ebike,8,50*61';
  const T = (seq: number, t_ms: number) =>
    encodeMessage({ type: 'telemetry', seq, t_ms, vbat_adc: 853, ibat_adc: 640, hall_period_us: 250_000, pot_adc: 100, rx_bad: 0 }).slice(0, -2);

  it('connects on its recorded hello at once: a recording cannot answer the EB2 query', async () => {
    const clock = new ManualClock();
    // vboard's capture starts V, H,1, …; a long one restarted the board (and V) every 700 ms here.
    const raws = [0, 1, 2].flatMap(() => [V, H1, ...Array.from({ length: 7 }, (_, i) => T(i, 100 + i * 100))]);
    const records = raws.map((raw, i) => ({ time_ms: i * 100, direction: 'in' as const, raw }));
    const conn = new Connection(new ReplayTransport(records, { clock }), { clock });
    const states: string[] = [];
    conn.on('state', (e) => {
      if (states.at(-1) !== e.state) states.push(e.state);
    });
    await conn.connect();
    await clock.advance(150);
    expect(conn.state).toBe('connected');
    expect(conn.protocol).toBe(1);
    await clock.advance(records.length * 100);
    expect(states).toEqual(['connecting', 'connected', 'disconnected']);
    expect(conn.reason).toContain('end of the recording');
  });
});

describe('long pauses in a recording', () => {
  it('a pause of over 60 s (two sessions of the page log, hours apart) plays as 1 s, counted and said', async () => {
    const clock = new ManualClock();
    const hours3 = 3 * 3600 * 1000;
    const recs: LogRecord[] = [0, 100, hours3 + 200, hours3 + 300].map((t, i) => ({ time_ms: 1_700_000_000_000 + t, direction: 'in', raw: `$EBT,${i},${t % 1000},853,512,0,100,0*00` }));
    const replay = new ReplayTransport(recs, { clock, speed: 1 });
    const got: number[] = [];
    const notices: string[] = [];
    replay.onData = () => got.push(clock.now());
    replay.onNotice = (t) => notices.push(t);
    await replay.open();
    expect(replay.bridgedGaps).toBe(1);
    expect(notices).toEqual(['replay of 4 lines: 1 pause of over 60 s in the recording (between sessions, or the line down) plays as 1 s']);
    await clock.advance(1300);
    // 0, 100, then the pause as 1 s, then the 100 ms after it, as recorded.
    expect(got).toEqual([0, 100, 1100, 1200]);
    // A pause of exactly 60 s is kept as recorded.
    const kept = new ReplayTransport([{ ...recs[0] }, { ...recs[1], time_ms: recs[0].time_ms + 60_000 }], { clock });
    expect(kept.bridgedGaps).toBe(0);
  });
});
