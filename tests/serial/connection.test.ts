/** The connection state machine on a fake transport and a hand-moved clock. */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { encodeMessage } from '../../src/serial/codec.ts';
import { Connection, ConnectionError, type ConnectionState, type StateEvent } from '../../src/serial/connection.ts';
import { ReplayTransport } from '../../src/serial/replayTransport.ts';
import { FakeTransport, ManualClock, settle } from './fakes.ts';

const HELLO = '$EBH,1,PIC16F877A ebike,8,50*61\r\n';
const ANSWER = HELLO + '$EBL,0,1Gear 2Pwr 3Reg *5F\r\n$EBL,1,OFF   G3 y 100  *29\r\n$EBM,OFF,FF,MAIN,0*3E\r\n$EBG,3,100,100*5F\r\n';
const telemetry = (seq: number) => encodeMessage({ type: 'telemetry', seq, t_ms: seq * 100, vbat_adc: 853, ibat_adc: 512, hall_period_us: 0, pot_adc: 100, rx_bad: 0 });

const unhandled: unknown[] = [];
const onUnhandled = (e: unknown) => unhandled.push(e);
beforeAll(() => {
  process.on('unhandledRejection', onUnhandled);
});
afterAll(() => {
  process.off('unhandledRejection', onUnhandled);
  expect(unhandled).toEqual([]);
});

function setup() {
  const clock = new ManualClock();
  const port = new FakeTransport();
  // A live board: answers Q with H, both rows, M and G.
  port.board = (line) => (line === '$EBQ*56' ? ANSWER : undefined);
  const conn = new Connection(port, { clock });
  const states: StateEvent[] = [];
  conn.on('state', (e) => states.push(e));
  // Consecutive events of one state differ in their reason only ("opening…", "waiting for the hello…").
  const trail = () => states.map((s) => s.state).filter((s, i, all) => s !== all[i - 1]);
  return { clock, port, conn, states, trail };
}

/** A board that sends telemetry every 100 ms while `alive`. */
function streamTelemetry(clock: ManualClock, port: FakeTransport, alive: () => boolean) {
  let seq = 0;
  const tick = () => {
    if (alive()) port.receive(telemetry(seq++));
    clock.setTimeout(tick, 100);
  };
  clock.setTimeout(tick, 100);
}

describe('connection', () => {
  it('idle → connecting → connected on the hello that answers Q', async () => {
    const { port, conn, states, trail } = setup();
    const messages: string[] = [];
    conn.on('message', (m) => messages.push(m.raw));
    expect(conn.state).toBe('idle');
    await conn.connect();
    await settle();
    expect(port.writes[0]).toBe('$EBQ*56');
    expect(trail()).toEqual(['connecting', 'connected']);
    expect(states.at(-1)!.reason).toContain('PIC16F877A ebike (protocol 1, XOR checksum, 8-bit ADC, 50 ms pass) on fake port');
    expect(conn.board).toMatchObject({ board: 'PIC16F877A ebike', adc_bits: 8 });
    expect(messages).toEqual(ANSWER.split('\r\n').filter(Boolean));
    await conn.close();
  });

  it('resends Q every 500 ms while connecting; no hello in 10 s → disconnected, then Q every 2 s', async () => {
    const { clock, port, conn, states, trail } = setup();
    port.board = undefined;
    await conn.connect();
    await clock.advance(2000);
    expect(port.queries()).toBe(5); // at 0, 500, 1000, 1500, 2000
    await clock.advance(7999);
    expect(conn.state).toBe('connecting');
    await clock.advance(1);
    expect(trail()).toEqual(['connecting', 'disconnected']);
    expect(states.at(-1)!.reason).toBe('no hello from the board on fake port in 10 s; still listening, and trying every 2 s — press Reconnect to retry now, Disconnect to stop');
    const sent = port.queries();
    await clock.advance(30_000);
    expect(port.queries()).toBe(sent + 15); // the slow poll: one Q every 2 s
    expect(clock.pending).toBe(1); // the next poll, nothing else
    expect(port.isOpen).toBe(true); // the port is kept: a board that powers on is still heard
    port.receive(HELLO);
    expect(conn.state).toBe('connected');
    await conn.close();
  });

  it('an open that fails is state error with its message; reconnect() opens again', async () => {
    const { port, conn, states } = setup();
    port.openError = new Error('port busy');
    await conn.connect();
    expect(conn.state).toBe('error');
    expect(states.at(-1)?.reason).toBe('port busy');
    port.openError = undefined;
    conn.reconnect();
    await settle();
    expect(conn.state).toBe('connected');
    await conn.close();
  });

  it('lost after 1.5 s without a valid line (port still open), back on the next hello', async () => {
    const { clock, port, conn, states, trail } = setup();
    let alive = true;
    streamTelemetry(clock, port, () => alive);
    await conn.connect();
    await clock.advance(5000);
    expect(conn.state).toBe('connected');
    // Garbage is not a valid line: it does not keep the board alive.
    alive = false;
    const board = port.board;
    port.board = undefined;
    const junk = setInterval(() => port.receive('$EBT,1,2*00\r\n'), 1);
    const stopAt = clock.now();
    await clock.advance(1399);
    expect(conn.state).toBe('connected');
    await clock.advance(200);
    clearInterval(junk);
    expect(conn.state).toBe('lost');
    const lost = states.find((s) => s.state === 'lost')!;
    expect(lost.reason).toBe('no valid line for 1.5 s: the board stopped answering');
    // The last telemetry came at stopAt (ticks every 100 ms): lost 1.5 s after it.
    expect(lost.at_ms).toBe(stopAt + 1500);
    const q0 = port.queries();
    await clock.advance(500);
    expect(conn.state).toBe('reconnecting');
    expect(port.queries()).toBe(q0 + 1);
    await clock.advance(1000);
    expect(port.queries()).toBe(q0 + 3);
    expect(port.reopenCalls).toBe(0); // the port stayed open: only Q again
    port.board = board;
    alive = true;
    await clock.advance(500);
    expect(trail()).toEqual(['connecting', 'connected', 'lost', 'reconnecting', 'connected']);
    await clock.advance(3000);
    expect(conn.state).toBe('connected');
    await conn.close();
  });

  it('unplug → lost → reopen attempts every 500 ms → connected, with messages after the reconnect', async () => {
    const { clock, port, conn, trail, states } = setup();
    await conn.connect();
    await settle();
    const after: string[] = [];
    port.unplug();
    expect(conn.state).toBe('lost');
    expect(states.at(-1)?.reason).toBe('fake port was unplugged (cable pulled)');
    conn.on('message', (m) => after.push(m.message.type));
    await clock.advance(2000);
    expect(conn.state).toBe('reconnecting');
    expect(port.reopenCalls).toBe(4);
    port.present = true;
    await clock.advance(500);
    expect(port.reopenCalls).toBe(5);
    expect(trail()).toEqual(['connecting', 'connected', 'lost', 'reconnecting', 'connected']);
    port.receive(telemetry(7));
    expect(after).toEqual(['hello', 'lcd', 'lcd', 'mode', 'gear', 'telemetry']);
    await conn.sendKey('2');
    expect(port.writes.at(-1)).toBe('$EBK,2*52');
    await conn.close();
  });

  it('gives up 10 s after the loss; reconnect() starts another 10 s of attempts', async () => {
    const { clock, port, conn, states } = setup();
    await conn.connect();
    await settle();
    port.unplug();
    const lostAt = clock.now();
    await clock.advance(9999);
    expect(conn.state).toBe('reconnecting');
    await clock.advance(1);
    expect(conn.state).toBe('disconnected');
    expect(states.at(-1)).toMatchObject({
      reason: 'no answer for 10 s (fake port was unplugged (cable pulled)); still listening, and trying every 2 s — press Reconnect to retry now, Disconnect to stop',
      at_ms: lostAt + 10_000,
    });
    const calls = port.reopenCalls;
    expect(calls).toBe(19); // at 0.5 s … 9.5 s
    await clock.advance(60_000);
    expect(port.reopenCalls).toBe(calls + 30); // then every 2 s
    expect(clock.pending).toBe(1);
    await expect(conn.sendKey('1')).rejects.toThrow(ConnectionError);
    conn.reconnect();
    expect(conn.state).toBe('reconnecting');
    await settle();
    expect(port.reopenCalls).toBe(calls + 31); // at once, on request
    await clock.advance(3000);
    port.present = true;
    await clock.advance(500);
    expect(conn.state).toBe('connected');
    await conn.close();
  });

  it('a hello of another version is unsupported, named; only Q may go out', async () => {
    const { clock, port, conn, states } = setup();
    port.board = (line) => (line === '$EBQ*56' ? encodeMessage({ type: 'hello', version: 4, board: 'future', adc_bits: 10, period_ms: 50 }) : undefined);
    await conn.connect();
    await settle();
    expect(conn.state).toBe('unsupported');
    expect(states.at(-1)?.reason).toBe('unsupported protocol version 4');
    await expect(conn.sendKey('2')).rejects.toThrow('cannot send key: unsupported protocol version 4');
    await expect(conn.send({ type: 'query' })).resolves.toBeUndefined();
    await clock.advance(20_000);
    expect(conn.state).toBe('unsupported'); // no watchdog, no give-up: it is not a loss
    // A version-3 hello laid out differently is still recognised.
    port.receive('$EBH,3,x*' + '00\r\n');
    port.receive(`$EBH,3,a,b,c,d*${checksum('EBH,3,a,b,c,d')}\r\n`);
    expect(states.at(-1)?.reason).toBe('unsupported protocol version 3');
    port.receive(HELLO);
    expect(conn.state).toBe('connected');
    await conn.close();
  });

  it('close() releases everything once: transport closed once, no timers, no events after', async () => {
    const { clock, port, conn, trail } = setup();
    streamTelemetry(clock, port, () => true);
    await conn.connect();
    await clock.advance(1000);
    const events: string[] = [];
    conn.on('message', () => events.push('message'));
    await Promise.all([conn.close(), conn.close()]);
    await conn.close();
    expect(port.closeCalls).toBe(1);
    expect(port.isOpen).toBe(false);
    expect(trail().at(-1)).toBe('idle');
    port.isOpen = true; // even if the port kept talking, nobody listens
    port.receive(telemetry(1));
    port.isOpen = false;
    expect(events).toEqual([]);
    const stateCount = trail().length;
    await clock.advance(30_000);
    expect(trail().length).toBe(stateCount);
  });

  it('close() while lost stops the attempts and leaves nothing running', async () => {
    const { clock, port, conn, trail } = setup();
    await conn.connect();
    await settle();
    port.unplug();
    await clock.advance(1200);
    await conn.close();
    expect(trail().at(-1)).toBe('idle');
    const calls = port.reopenCalls;
    port.present = true;
    await clock.advance(20_000);
    expect(port.reopenCalls).toBe(calls);
    expect(clock.pending).toBe(0);
    expect(port.isOpen).toBe(false);
  });

  it('close() during a pending open or reopen closes what they opened', async () => {
    const a = setup();
    a.port.holdOpen = true;
    const connecting = a.conn.connect();
    await settle();
    const closing = a.conn.close();
    a.port.releaseHeld();
    await Promise.all([connecting, closing]);
    await settle();
    expect(a.port.isOpen).toBe(false);
    expect(a.trail()).toEqual(['connecting', 'idle']);

    const b = setup();
    await b.conn.connect();
    await settle();
    b.port.unplug();
    b.port.present = true;
    b.port.holdOpen = true;
    await b.clock.advance(500); // the reopen is now pending
    expect(b.port.reopenCalls).toBe(1);
    await b.clock.advance(1000); // no second reopen while one is in flight
    expect(b.port.reopenCalls).toBe(1);
    const closing2 = b.conn.close();
    b.port.releaseHeld();
    await closing2;
    await settle();
    expect(b.port.isOpen).toBe(false);
    expect(b.trail().at(-1)).toBe('idle');
    expect(b.port.queries()).toBe(1); // only the first, from connect
  });

  it('failing writes during attempts are reported as notices, never as unhandled rejections', async () => {
    const { clock, port, conn } = setup();
    const notices: string[] = [];
    conn.on('notice', (n) => notices.push(n.text));
    await conn.connect();
    await settle();
    port.board = undefined;
    port.writeError = new Error('EIO');
    await clock.advance(3000); // watchdog → lost → Q attempts that fail
    expect(conn.state).toBe('reconnecting');
    expect(notices.filter((n) => n === 'could not send Q: EIO').length).toBeGreaterThanOrEqual(2);
    await expect(conn.sendKey('1')).rejects.toThrow(ConnectionError);
    await conn.close();
  });

  it('emits sent lines, drops with counters, and keeps going after a listener throws', async () => {
    const { port, conn } = setup();
    const sent: string[] = [];
    const drops: [string, number][] = [];
    conn.on('sent', (s) => sent.push(s.raw));
    conn.on('drop', (d) => drops.push([d.drop.reason, d.counts.checksum]));
    const errors: unknown[] = [];
    const origError = console.error;
    console.error = (...args: unknown[]) => errors.push(args);
    conn.on('message', () => {
      throw new Error('broken view');
    });
    await conn.connect();
    await settle();
    console.error = origError;
    expect(conn.state).toBe('connected');
    expect(errors.length).toBe(5);
    port.receive('$EBG,3,100,100*5E\r\n$EBG,3,100,100*5E\r\n');
    expect(drops).toEqual([
      ['checksum', 1],
      ['checksum', 2],
    ]);
    expect(conn.drops.checksum).toBe(2);
    await conn.sendPid(32, 2, 4);
    expect(sent).toEqual(['$EBQ*56', '$EBP,32,2,4*7C']);
    await expect(conn.sendPid(1e6, 0, 0)).rejects.toThrow(RangeError);
    await conn.close();
  });

  it('a transport that ends itself (a replay at its end) is final: disconnected, no retries', async () => {
    const clock = new ManualClock();
    const replay = new ReplayTransport(
      [
        { time_ms: 0, direction: 'in', raw: HELLO.trim() },
        { time_ms: 100, direction: 'in', raw: telemetry(1).trim() },
      ],
      { clock },
    );
    const conn = new Connection(replay, { clock });
    const states: ConnectionState[] = [];
    const reasons: string[] = [];
    conn.on('state', (s) => (states.push(s.state), reasons.push(s.reason)));
    const notices: string[] = [];
    conn.on('notice', (n) => notices.push(n.text));
    await conn.connect();
    await clock.advance(1000);
    expect(states.filter((s, i) => s !== states[i - 1])).toEqual(['connecting', 'connected', 'disconnected']);
    expect(reasons.at(-1)).toBe('replay of 2 lines closed (end of the recording)');
    expect(notices[0]).toMatch(/bytes written to a replay are ignored/);
    await clock.advance(20_000);
    expect(states.length).toBe(4);
    expect(clock.pending).toBe(0);
    await conn.close();
  });
});

function checksum(body: string): string {
  let x = 0;
  for (const c of body) x ^= c.charCodeAt(0);
  return x.toString(16).toUpperCase().padStart(2, '0');
}
