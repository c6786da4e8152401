/**
 * Recovery with the production timings (CONNECTION_DEFAULTS) on a hand-moved clock, against
 * the board's own C core behind a fake port (BoardBehindPort): a blackout and a device removal
 * each longer than the 1.5 s + 10 s after which the link reads "disconnected", and each
 * recovering by itself (docs/serial-protocol.md, "Recovery"). tests/serial/ptyRecovery.e2e.test.ts
 * does the same in real time over PTYs.
 */
import { afterEach, describe, expect, it } from 'vitest';
import { CONNECTION_DEFAULTS, Connection, type StateEvent } from '../../src/serial/connection.ts';
import { Board } from '../../src/sim/board.ts';
import { core } from '../helpers.ts';
import { BoardBehindPort, FakeTransport, ManualClock } from './fakes.ts';

const cleanups: (() => Promise<void> | void)[] = [];
afterEach(async () => {
  for (const c of cleanups.splice(0)) await c();
});

function rig() {
  const clock = new ManualClock();
  const port = new FakeTransport();
  const board = new Board(core);
  const behind = new BoardBehindPort(board, port, clock);
  const conn = new Connection(port, { clock });
  const states: StateEvent[] = [];
  conn.on('state', (e) => states.push(e));
  cleanups.push(async () => {
    await conn.close();
    behind.stop();
    board.dispose();
  });
  const trail = (from = 0) => states.filter((s) => s.at_ms >= from).map((s) => s.state).filter((s, i, all) => s !== all[i - 1]);
  return { clock, port, board, behind, conn, states, trail };
}

describe('recovery with the production timings', () => {
  it('uses 1.5 s silence, 500 ms retries, 10 s of them, then a 2 s poll', () => {
    expect(CONNECTION_DEFAULTS).toEqual({ lineTimeout_ms: 1500, retryInterval_ms: 500, giveUpAfter_ms: 10_000, pollInterval_ms: 2000 });
  });

  it('a 12 s blackout: lost at 1.5 s, disconnected at 11.5 s, connected again on the first lines after it', async () => {
    const { clock, behind, conn, port, trail, states } = rig();
    await conn.connect();
    await clock.advance(200);
    expect(conn.state).toBe('connected');
    expect(conn.protocol).toBe(2);
    const t0 = clock.now();
    behind.cut = true;
    await clock.advance(1500);
    expect(conn.state).toBe('lost');
    await clock.advance(10_000);
    expect(conn.state).toBe('disconnected');
    await clock.advance(500); // 12 s in all
    await expect(conn.sendKey('2')).rejects.toThrow('the board is disconnected');
    behind.cut = false;
    const back = clock.now();
    // The board still speaks EB2 and streams telemetry: the first line wakes the link.
    await clock.advance(100);
    const reconnected = states.find((s) => s.at_ms >= back && s.state === 'connected');
    expect(reconnected, JSON.stringify(trail(t0))).toBeDefined();
    expect(reconnected!.at_ms - back).toBeLessThanOrEqual(100);
    expect(trail(t0)).toEqual(['lost', 'reconnecting', 'disconnected', 'reconnecting', 'connected']);
    expect(conn.protocol).toBe(2);
    expect(port.isOpen).toBe(true);
    await conn.sendKey('2');
    await clock.advance(200);
    expect(port.writes.at(-1)).toMatch(/^\$EBK,2\*52[0-9A-F]{4}$/); // EB2 framing
    expect(conn.state).toBe('connected');
  });

  it('a device removed for 12 s: reopened by the 2 s poll within 2 s of its return, and connected', async () => {
    const { clock, behind, conn, port, trail, states } = rig();
    await conn.connect();
    await clock.advance(200);
    expect(conn.state).toBe('connected');
    const t0 = clock.now();
    port.unplug();
    behind.powered = false; // a USB adapter pulled takes the board's UART with it
    await clock.advance(11_999);
    expect(conn.state).toBe('disconnected');
    const reopensBefore = port.reopenCalls;
    await clock.advance(1);
    port.present = true;
    behind.powered = true;
    const back = clock.now();
    await clock.advance(2100);
    const reconnected = states.find((s) => s.at_ms >= back && s.state === 'connected');
    expect(reconnected, JSON.stringify(trail(t0))).toBeDefined();
    expect(reconnected!.at_ms - back).toBeLessThanOrEqual(2000);
    expect(port.reopenCalls - reopensBefore).toBeLessThanOrEqual(2);
    expect(trail(t0)).toEqual(['lost', 'reconnecting', 'disconnected', 'reconnecting', 'connected']);
    expect(conn.protocol).toBe(2);
  });

  it('while disconnected a closed port is tried every 2 s, never faster; Disconnect stops it', async () => {
    const { clock, behind, conn, port } = rig();
    await conn.connect();
    await clock.advance(200);
    port.unplug();
    behind.powered = false;
    await clock.advance(10_000);
    expect(conn.state).toBe('disconnected');
    const at = port.reopenCalls;
    await clock.advance(60_000);
    expect(port.reopenCalls - at).toBe(30);
    await conn.close();
    const after = port.reopenCalls;
    await clock.advance(60_000);
    expect(port.reopenCalls).toBe(after);
    expect(conn.state).toBe('idle');
  });

  it('a board that restarts while connected at protocol 2: negotiated again without a loss', async () => {
    const { clock, board, conn, trail } = rig();
    await conn.connect();
    await clock.advance(200);
    expect(conn.protocol).toBe(2);
    const t0 = clock.now();
    const notices: string[] = [];
    conn.on('notice', (n) => notices.push(n.text));
    board.reset(); // power cycle: EB1 again, V,2 and an EB1 hello
    await clock.advance(300);
    expect(notices).toContain('the board restarted in protocol 1; negotiating again');
    expect(board.protocolVersion).toBe(2); // the page's EB2 Q switched it back
    expect(conn.state).toBe('connected');
    expect(conn.protocol).toBe(2);
    expect(trail(t0).filter((s) => s !== 'connected')).toEqual([]);
  });
});
