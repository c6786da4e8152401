/**
 * End to end over a PTY pair: socat joins two pseudo-terminals, native/build/vboard (the
 * board's C core with the bike plant in the loop) talks EB1/EB2 on one end, and the page's
 * Connection, through NodeSerialTransport, on the other. What a USB cable does to the page
 * is done to the PTYs: 1 MB of noise each way, the board process is killed (the port stays: only the silence
 * tells), and socat is killed (the page's device disappears: an unplug).
 *
 * No fixed sleeps: every step waits for a condition (with a generous timeout) on the events
 * the connection emits. Skipped where socat or vboard is missing, except under CI, where
 * .ci/run installs socat and `npm test` builds vboard first.
 */
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { encodeMessage } from '../../src/serial/codec.ts';
import type { BoardMessage, GearMessage, KeyMessage, LcdMessage, ModeMessage, TelemetryMessage } from '../../src/serial/messages.ts';
import { randomBytes } from './helpers.ts';
import { PtyRig, exited, ptyEnabled, stderrContains, type Received } from './ptyHarness.ts';

function onlyType<T extends BoardMessage>(lines: Received[], type: T['type']): (Received & { message: T })[] {
  return lines.filter((l): l is Received & { message: T } => l.message.type === type);
}

/** The page's echo of a key, as an EB2 board sends it. */
const echo = (key: '2') => encodeMessage({ type: 'key', key, source: 'R' }, 2).slice(0, -2);

describe.runIf(ptyEnabled)('EB2 end to end over a PTY pair (socat + vboard)', () => {
  let rig: PtyRig;
  let transport: PtyRig['transport'];
  let conn: PtyRig['conn'];
  let seen: PtyRig['seen'];
  const timings: Record<string, number> = {};
  const last = <T extends BoardMessage>(type: T['type'], filter?: (m: T) => boolean) => rig.last<T>(type, filter);
  const lcdRow = (row: 0 | 1) => last<LcdMessage>('lcd', (m) => m.row === row)?.text;

  beforeAll(async () => {
    rig = new PtyRig();
    ({ transport, conn, seen } = rig);
    await rig.startSocat();
    await rig.startBoard();
  });

  afterAll(async () => {
    await rig?.dispose();
    console.log(`EB PTY end-to-end timings (ms): ${JSON.stringify(timings)}`);
  });

  it('connects after the hello that answers Q', async () => {
    const t0 = performance.now();
    await conn.connect();
    await seen.until('connected', () => conn.state === 'connected');
    timings.connect = Math.round(performance.now() - t0);
    // Both sides speak EB2: negotiated through the board's offer.
    expect(conn.board).toMatchObject({ version: 2, adc_bits: 8, period_ms: 50 });
    expect(conn.protocol).toBe(2);
    // Q's answer: both rows, mode and gear.
    await seen.until('the main screen', () => lcdRow(0) === '1Gear 2Pwr 3Reg ' && lcdRow(1)?.startsWith('OFF'));
    expect(last<ModeMessage>('mode')).toMatchObject({ mode: 'OFF', screen: 'MAIN' });
    expect(last<GearMessage>('gear')?.gear).toBe(3);
  });

  it('acts on keys from the page: the mode and the LCD follow', async () => {
    let from = performance.now();
    await conn.sendKey('2');
    await seen.until('the echo K,2,R', () => seen.since(from).some((l) => l.raw === echo('2')));
    // Relays off → power closes at once; from the other group there would be a WAIT dead time first.
    await seen.until('POWER on row 1', () => lcdRow(1)?.startsWith('POWER'));
    // The board sends the echo, then the rows of the same pass: every row 1 from then on
    // shows the new mode (rows before it may still be OFF with a moving position y).
    const echoAt = seen.lines.findIndex((l) => l.at_ms >= from && l.raw === echo('2'));
    const rows1 = onlyType<LcdMessage>(seen.lines.slice(echoAt), 'lcd').filter((l) => l.message.row === 1).map((l) => l.message.text);
    expect(rows1.length).toBeGreaterThan(0);
    expect(rows1.every((t) => t.startsWith('POWER') || t.startsWith('WAIT')), JSON.stringify(rows1)).toBe(true);
    await seen.until('mode POWER', () => last<ModeMessage>('mode')?.mode === 'POWER' && last<ModeMessage>('mode')!.portb === 0xe3);

    from = performance.now();
    await conn.sendKey('1');
    await seen.until('the gear screen', () => lcdRow(0) === 'Gear 1-9 *:back ' && lcdRow(1)?.startsWith('Now G3 set'));
    expect(last<ModeMessage>('mode')?.screen).toBe('GEAR');
    await conn.sendKey('5');
    await seen.until('gear 5 on the main screen', () => lcdRow(0) === '1Gear 2Pwr 3Reg ' && lcdRow(1)?.startsWith('POWER G5'));
    await seen.until('G gear 5', () => last<GearMessage>('gear')?.gear === 5 && last<GearMessage>('gear')!.setpoint_adc === 150);
    // The actuator moves the CVT toward the new set point (8-bit ADC: 150).
    await seen.until('the actuator near 150', () => Math.abs((last<TelemetryMessage>('telemetry')?.pot_adc ?? 0) - 150) <= 5, 15_000);
  });

  it('sends telemetry at about 10 Hz', async () => {
    const from = performance.now();
    await new Promise((r) => setTimeout(r, 2000)); // a counting window, not a wait for a condition
    const ts = onlyType<TelemetryMessage>(seen.since(from), 'telemetry');
    const elapsed_s = (performance.now() - from) / 1000;
    const rate_hz = ts.length / elapsed_s;
    timings.telemetry_hz_x10 = Math.round(rate_hz * 10);
    expect(rate_hz).toBeGreaterThan(7);
    expect(rate_hz).toBeLessThan(13);
  });

  it('keeps running through 1 MB of random bytes to the board; nothing after the noise is lost', async () => {
    const before = last<TelemetryMessage>('telemetry')!;
    const noise = randomBytes(1 << 20, 20120);
    const t0 = performance.now();
    const CHUNK = 4096;
    for (let i = 0; i < noise.length; i += CHUNK) await transport.write(noise.subarray(i, i + CHUNK));
    const written = performance.now();
    timings.noise_write = Math.round(written - t0);
    // The page has handed the noise to the PTY; the board has eaten it all when its drop
    // counter stops rising (two telemetry lines 300 ms apart with the same rx_bad).
    let settledAt = 0;
    await seen.until(
      'rx_bad to stop rising',
      () => {
        const ts = onlyType<TelemetryMessage>(seen.since(written), 'telemetry');
        const lastT = ts.at(-1);
        if (!lastT || lastT.message.rx_bad <= before.rx_bad) return false;
        const same = ts.find((t) => t.message.rx_bad === lastT.message.rx_bad);
        if (!same || lastT.at_ms - same.at_ms < 300) return false;
        settledAt = same.at_ms;
        return true;
      },
      30_000,
    );
    timings.noise_consumed = Math.round(settledAt - t0);
    expect(conn.state).toBe('connected');
    const rxBad = last<TelemetryMessage>('telemetry')!.rx_bad;
    expect(rxBad).toBeGreaterThan(before.rx_bad + 1000); // 1 MB of random bytes holds ~4096 '$'

    // Keys after the noise: each one echoed and acted on.
    const from = performance.now();
    for (const key of ['3', '0', '1', '7'] as const) await conn.sendKey(key);
    await seen.until('echoes of 3 0 1 7', () => {
      const echoed = onlyType<KeyMessage>(seen.since(from), 'key').map((l) => l.message.key + l.message.source);
      return echoed.join(' ') === '3R 0R 1R 7R';
    });
    await seen.until('mode OFF and gear 7', () => last<ModeMessage>('mode')?.mode === 'OFF' && last<GearMessage>('gear')?.gear === 7 && lcdRow(1)?.startsWith('OFF   G7'));

    // Every telemetry line after the noise arrived: seq contiguous (mod 65536) for 2 s.
    await seen.until('20 telemetry lines after the noise', () => onlyType<TelemetryMessage>(seen.since(settledAt), 'telemetry').length >= 20);
    const seqs = onlyType<TelemetryMessage>(seen.since(settledAt), 'telemetry').map((l) => l.message.seq);
    for (let i = 1; i < seqs.length; ++i) expect((seqs[i] - seqs[i - 1] + 65536) % 65536, `seq ${seqs[i - 1]} → ${seqs[i]}`).toBe(1);
    // The page dropped nothing either: the noise went page → board only.
    expect(conn.drops).toEqual({ checksum: 0, 'unknown-type': 0, 'field-count': 0, range: 0, syntax: 0, 'too-long': 0 });
  });

  it('keeps reading through 1 MB of random bytes from the board; no valid line after the noise is lost', async () => {
    const dropTotal = () => Object.values(conn.drops).reduce((a, b) => a + b, 0);
    const dropsBefore = dropTotal();
    const before = last<TelemetryMessage>('telemetry')!;
    const t0 = performance.now();
    // vboard writes the noise between two whole lines (SIGUSR1) and says when it is all in the PTY.
    const injected = stderrContains(rig.vboard!, 'injected 1048576 bytes of noise', 'vboard noise', 30_000);
    rig.vboard!.kill('SIGUSR1');
    await injected;
    const injectedAt = performance.now();
    timings.noise_from_board = Math.round(injectedAt - t0);
    // Bytes stay in order through the PTYs: a line the board sent after the noise reaches the page after it.
    await seen.until('20 telemetry lines after the noise', () => onlyType<TelemetryMessage>(seen.since(injectedAt), 'telemetry').length >= 20, 30_000);
    timings.noise_from_board_read = Math.round(performance.now() - t0);
    // Seconds of noise are seconds without a valid line: the page may call the link lost
    // meanwhile (the 1.5 s rule) and must take it back by itself, never give up. (The board's
    // queued telemetry may come before the renegotiated hello: wait for the state.)
    await seen.until('connected after the noise', () => conn.state === 'connected', 10_000);
    expect(conn.protocol).toBe(2);
    const states = seen.states.filter((st) => st.at_ms >= t0).map((st) => st.state);
    timings.noise_from_board_state_changes = states.length;
    expect(states.length === 0 || states.at(-1) === 'connected', states.join(' → ')).toBe(true);
    expect(states).not.toContain('disconnected');
    expect(conn.state).toBe('connected');
    expect(dropTotal() - dropsBefore).toBeGreaterThan(1000); // ~4096 '$' in 1 MiB of random bytes
    // Not one telemetry line lost across the noise: seq contiguous from the last one before it.
    const seqs = onlyType<TelemetryMessage>(seen.lines, 'telemetry').map((l) => l.message.seq);
    const run = seqs.slice(seqs.lastIndexOf(before.seq));
    expect(run.length).toBeGreaterThan(20);
    for (let i = 1; i < run.length; ++i) expect((run[i] - run[i - 1] + 65536) % 65536, `seq ${run[i - 1]} → ${run[i]}`).toBe(1);
  });

  it('the board process dies behind an open port: lost on silence; a new board process: connected', async () => {
    const killedAt = performance.now();
    await rig.kill(rig.vboard);
    await seen.until('lost', () => seen.stateSince(killedAt, 'lost'), 5000);
    const lost = seen.stateSince(killedAt, 'lost')!;
    timings.kill_board_to_lost = Math.round(lost.at_ms - killedAt);
    expect(lost.reason).toMatch(/no valid line for 1.5 s/);
    expect(transport.isOpen).toBe(true);
    await seen.until('reconnecting', () => seen.stateSince(killedAt, 'reconnecting'));

    const restartedAt = performance.now();
    await rig.startBoard();
    await seen.until('connected again', () => seen.stateSince(restartedAt, 'connected'), 10_000);
    timings.restart_board_to_connected = Math.round(seen.stateSince(restartedAt, 'connected')!.at_ms - restartedAt);
    await seen.until('telemetry again', () => onlyType<TelemetryMessage>(seen.since(restartedAt), 'telemetry').length >= 3);
  });

  it('socat dies (the page device vanishes): unplugged; socat and vboard back on the same links: reopened, connected', async () => {
    const killedAt = performance.now();
    const board = rig.vboard;
    await rig.kill(rig.socat);
    await seen.until('lost', () => seen.stateSince(killedAt, 'lost'), 5000);
    const lost = seen.stateSince(killedAt, 'lost')!;
    timings.kill_socat_to_lost = Math.round(lost.at_ms - killedAt);
    expect(lost.reason).toMatch(/was unplugged/);
    expect(transport.isOpen).toBe(false);
    // The board sees its end hang up and exits on its own.
    if (board) await exited(board);

    const restartedAt = performance.now();
    await rig.startSocat();
    await rig.startBoard();
    await seen.until('connected again', () => seen.stateSince(restartedAt, 'connected'), 10_000);
    timings.restart_socat_to_connected = Math.round(seen.stateSince(restartedAt, 'connected')!.at_ms - restartedAt);
    expect(transport.isOpen).toBe(true);
    await seen.until('telemetry again', () => onlyType<TelemetryMessage>(seen.since(restartedAt), 'telemetry').length >= 3);
    await conn.sendKey('2');
    await seen.until('POWER after the replug', () => lcdRow(1)?.startsWith('POWER'));
    expect(conn.protocol).toBe(2);
  });
});
