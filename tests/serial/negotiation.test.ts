/**
 * The EB1/EB2 matrix of docs/serial-protocol.md ("Versions and negotiation"), each page
 * against the board's own C core (wasm) or an EB1-only board, on a hand-moved clock: which
 * protocol the link settles on, what framing each side then sends, and that keys work.
 */
import { afterEach, describe, expect, it } from 'vitest';
import { encodeMessage, parseLine } from '../../src/serial/codec.ts';
import { Connection, type ConnectionOptions } from '../../src/serial/connection.ts';
import { Board } from '../../src/sim/board.ts';
import { core } from '../helpers.ts';
import { BoardBehindPort, FakeTransport, ManualClock } from './fakes.ts';

const cleanups: (() => Promise<void> | void)[] = [];
afterEach(async () => {
  for (const c of cleanups.splice(0)) await c();
});

const framingOf = (line: string) => (line.length - line.indexOf('*') - 1 === 6 ? 2 : 1);

function eb2Board(options: ConnectionOptions = {}) {
  const clock = new ManualClock();
  const port = new FakeTransport();
  const board = new Board(core);
  const behind = new BoardBehindPort(board, port, clock);
  const received: string[] = [];
  const conn = new Connection(port, { clock, ...options });
  conn.on('message', (m) => received.push(m.raw));
  cleanups.push(async () => {
    await conn.close();
    behind.stop();
    board.dispose();
  });
  return { clock, port, board, behind, conn, received };
}

/** An EB1 board as an EB1 page knows it: answers only an EB1 Q, echoes EB1 keys, drops the rest. */
function eb1Board(options: ConnectionOptions = {}) {
  const clock = new ManualClock();
  const port = new FakeTransport();
  const hello = encodeMessage({ type: 'hello', version: 1, board: 'old board', adc_bits: 8, period_ms: 50 });
  port.board = (line) => {
    const r = parseLine(line, 1);
    if (!r.ok) return undefined; // an EB1 receiver: EB2 lines are syntax drops
    if (r.message.type === 'query') return hello;
    if (r.message.type === 'key') return encodeMessage({ ...r.message, source: 'R' });
    return undefined;
  };
  const conn = new Connection(port, { clock, ...options });
  cleanups.push(() => conn.close());
  return { clock, port, conn };
}

describe('negotiation', () => {
  it('EB2 page, EB2 board: EB1 Q, the offer, an EB2 Q, connected at protocol 2; both sides send EB2 from then on', async () => {
    const { clock, port, board, conn, received } = eb2Board();
    const states: string[] = [];
    conn.on('state', (s) => states.push(`${s.state}: ${s.reason}`));
    await conn.connect();
    await clock.advance(300);
    expect(conn.state).toBe('connected');
    expect(conn.protocol).toBe(2);
    expect(board.protocolVersion).toBe(2);
    expect(port.writes.slice(0, 2)).toEqual(['$EBQ*56', '$EBQ*561BBB']);
    // Connected once, straight at protocol 2: the EB1 hello in between was held, not shown.
    expect(states.filter((s) => s.startsWith('connected'))).toEqual(['connected: PIC16F877A ebike (protocol 2, CRC-16, 8-bit ADC, 50 ms pass) on fake port']);
    const after = received.slice(received.findIndex((r) => r.startsWith('$EBH,2,')));
    expect(after.length).toBeGreaterThan(5);
    expect(after.every((r) => framingOf(r) === 2)).toBe(true);
    await conn.sendKey('2');
    await clock.advance(100);
    expect(port.writes.at(-1)).toBe(encodeMessage({ type: 'key', key: '2' }, 2).slice(0, -2));
    expect(framingOf(port.writes.at(-1)!)).toBe(2);
    expect(received).toContain(encodeMessage({ type: 'key', key: '2', source: 'R' }, 2).slice(0, -2));
    expect(board.modeName).toBe('POWER');
  });

  it('EB1 page (maxProtocol 1), EB2 board: protocol 1, the board stays EB1, keys work', async () => {
    const { clock, port, board, conn, received } = eb2Board({ maxProtocol: 1 });
    await conn.connect();
    await clock.advance(300);
    expect(conn.protocol).toBe(1);
    expect(board.protocolVersion).toBe(1);
    expect(port.writes.every((w) => framingOf(w) === 1)).toBe(true);
    expect(received.every((r) => framingOf(r) === 1)).toBe(true);
    await conn.sendKey('2');
    await clock.advance(100);
    expect(board.modeName).toBe('POWER');
  });

  it('EB2 page, EB1 board (no offer): protocol 1, the page never sends an EB2 line', async () => {
    const { clock, port, conn } = eb1Board();
    await conn.connect();
    await clock.advance(300);
    expect(conn.state).toBe('connected');
    expect(conn.protocol).toBe(1);
    await conn.sendKey('7');
    await clock.advance(10);
    expect(port.writes).toEqual(['$EBQ*56', '$EBK,7*57']);
  });

  it('a new page on a board another page left in EB2: renegotiated to 2; an EB1 page after it gets EB1', async () => {
    const first = eb2Board();
    await first.conn.connect();
    await first.clock.advance(300);
    expect(first.board.protocolVersion).toBe(2);
    await first.conn.close();
    // The board keeps streaming EB2 telemetry; a second EB2 page starts with an EB1 Q.
    const second = new Connection(first.port, { clock: first.clock });
    cleanups.push(() => second.close());
    await second.connect();
    await first.clock.advance(300);
    expect(second.protocol).toBe(2);
    await second.close();
    const third = new Connection(first.port, { clock: first.clock, maxProtocol: 1 });
    cleanups.push(() => third.close());
    await third.connect();
    await first.clock.advance(300);
    expect(third.protocol).toBe(1);
    expect(first.board.protocolVersion).toBe(1);
  });

  it('a board that offers EB2 but never answers in it: connected at protocol 1 2 s after its last offer, named', async () => {
    const clock = new ManualClock();
    const port = new FakeTransport();
    const answer = encodeMessage({ type: 'versions', max_version: 2 }) + encodeMessage({ type: 'hello', version: 1, board: 'boaster', adc_bits: 8, period_ms: 50 });
    port.board = (line) => (line === '$EBQ*56' ? answer : undefined);
    const conn = new Connection(port, { clock });
    cleanups.push(() => conn.close());
    const notices: string[] = [];
    conn.on('notice', (n) => notices.push(n.text));
    await conn.connect();
    await clock.advance(1999);
    expect(conn.state).toBe('connecting');
    // Meanwhile every Q went out in EB2 framing, which this board ignores: no new offer.
    expect(port.writes.slice(1).every((w) => w === '$EBQ*561BBB')).toBe(true);
    await clock.advance(1);
    expect(conn.state).toBe('connected');
    expect(conn.protocol).toBe(1);
    expect(notices).toContain('the board offered protocol 2 but did not answer in it; staying at protocol 1');
    await conn.sendKey('1');
    expect(port.writes.at(-1)).toBe(encodeMessage({ type: 'key', key: '1' }, 1).slice(0, -2));
  });

  it('a hello whose version disagrees with its framing is ignored, with a notice', async () => {
    const clock = new ManualClock();
    const port = new FakeTransport();
    port.board = (line) => (line === '$EBQ*56' ? encodeMessage({ type: 'hello', version: 2, board: 'x', adc_bits: 8, period_ms: 50 }, 1) : undefined);
    const conn = new Connection(port, { clock });
    cleanups.push(() => conn.close());
    const notices: string[] = [];
    conn.on('notice', (n) => notices.push(n.text));
    await conn.connect();
    await clock.advance(100);
    expect(conn.state).toBe('connecting');
    expect(notices).toContain("ignored a hello of protocol 2 that came in protocol 1's framing");
  });
});
