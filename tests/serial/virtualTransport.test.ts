/** The virtual board's transport over a stand-in link (the UI adapts the SimClient). */
import { describe, expect, it } from 'vitest';
import { Connection } from '../../src/serial/connection.ts';
import { VirtualTransport, type VirtualBoardLink } from '../../src/serial/virtualTransport.ts';
import { ManualClock, settle } from './fakes.ts';
import { ascii } from './helpers.ts';

function link() {
  const listeners = new Set<(b: Uint8Array) => void>();
  const written: string[] = [];
  const l: VirtualBoardLink = {
    write: (b) => {
      written.push(new TextDecoder().decode(b));
      if (new TextDecoder().decode(b) === '$EBQ*56\r\n') for (const f of listeners) f(ascii('$EBH,1,virtual,10,50*00'.replace('*00', '*' + ck('EBH,1,virtual,10,50')) + '\r\n'));
    },
    subscribe: (f) => (listeners.add(f), () => listeners.delete(f)),
  };
  return { l, listeners, written };
}

function ck(body: string) {
  let x = 0;
  for (const c of body) x ^= c.charCodeAt(0);
  return x.toString(16).toUpperCase().padStart(2, '0');
}

describe('virtual transport', () => {
  it('subscribes on open, writes through, unsubscribes on close', async () => {
    const { l, listeners, written } = link();
    const t = new VirtualTransport(l);
    const got: number[] = [];
    const closes: string[] = [];
    t.onData = (b) => got.push(b.length);
    t.onClose = (r) => closes.push(r);
    await expect(t.write(new Uint8Array(1))).rejects.toThrow('the virtual board is not open');
    await t.open();
    expect(listeners.size).toBe(1);
    for (const f of listeners) f(new Uint8Array(5));
    await t.write(ascii('$EBK,1*51\r\n'));
    expect(written).toEqual(['$EBK,1*51\r\n']);
    await t.close();
    await t.close();
    expect(listeners.size).toBe(0);
    expect(got).toEqual([5]);
    expect(closes).toEqual(['closed']);
  });

  it('runs a connection; a pulled virtual cable is lost, plugged back is connected', async () => {
    const { l } = link();
    const clock = new ManualClock();
    const t = new VirtualTransport(l);
    const conn = new Connection(t, { clock });
    await conn.connect();
    await settle();
    expect(conn.state).toBe('connected');
    expect(conn.board?.board).toBe('virtual');
    t.unplug();
    expect(conn.state).toBe('lost');
    await clock.advance(1000);
    expect(conn.state).toBe('reconnecting');
    t.plugIn();
    await clock.advance(500);
    expect(conn.state).toBe('connected');
    await conn.close();
  });
});
