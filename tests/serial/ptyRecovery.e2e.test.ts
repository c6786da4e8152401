/**
 * Recovery in real time over PTYs, with the production timings (CONNECTION_DEFAULTS): each case
 * outlasts the 1.5 s + 10 s after which the link reads "disconnected", and must come back by
 * itself within 3 s of the line or the device coming back (docs/serial-protocol.md, "Recovery").
 *   blackout  vboard cuts the line both ways for 12 s (SIGUSR2), the port stays open; the board
 *             keeps streaming EB2 telemetry after it, which the listening page takes up.
 *   removal   socat is killed (the page's device vanishes, vboard exits), and 12 s later socat
 *             and a new vboard are back on the same links; the 2 s poll reopens the port.
 * The two run side by side, each on its own PTY pair, so the file takes about 15 s.
 * tests/serial/recovery.test.ts checks the same on a hand-moved clock.
 */
import { afterAll, describe, expect, it } from 'vitest';
import { CONNECTION_DEFAULTS } from '../../src/serial/connection.ts';
import type { KeyMessage } from '../../src/serial/messages.ts';
import { PtyRig, exited, ptyEnabled, stderrContains } from './ptyHarness.ts';

const OUTAGE_MS = 12_000;
const RECOVERY_LIMIT_MS = 3000;
const sleep = (ms: number) => new Promise((r) => setTimeout(r, ms));
const timings: Record<string, number> = {};

async function connected(rig: PtyRig): Promise<void> {
  await rig.conn.connect();
  await rig.seen.until('connected at protocol 2', () => rig.conn.state === 'connected' && rig.conn.protocol === 2, 10_000);
}

/** A key after the recovery is echoed: the link works both ways again. */
async function keyEchoed(rig: PtyRig): Promise<void> {
  const from = performance.now();
  await rig.conn.sendKey('2');
  await rig.seen.until('the echo of 2', () => rig.seen.since(from).some((l) => l.message.type === 'key' && (l.message as KeyMessage).source === 'R'), 5000);
}

describe.runIf(ptyEnabled)('recovery over PTYs after 12 s outages (real time, production timings)', () => {
  const rigs: PtyRig[] = [];
  afterAll(async () => {
    for (const r of rigs) await r.dispose();
    console.log(`EB PTY recovery (ms): ${JSON.stringify(timings)}`);
  });

  it('runs with the production defaults', () => {
    // 1.5 s + 10 s < 12 s: each outage below reaches "disconnected" before it ends.
    expect(CONNECTION_DEFAULTS.lineTimeout_ms + CONNECTION_DEFAULTS.giveUpAfter_ms).toBeLessThan(OUTAGE_MS);
  });

  it.concurrent('a 12 s blackout of an open port: back within 3 s of the line', async () => {
    const rig = new PtyRig();
    rigs.push(rig);
    await rig.startSocat();
    await rig.startBoard();
    await connected(rig);
    const cut = stderrContains(rig.vboard!, 'vboard: line cut', 'the cut', 5000);
    rig.vboard!.kill('SIGUSR2');
    await cut;
    const cutAt = performance.now();
    await rig.seen.until('disconnected during the blackout', () => rig.seen.stateSince(cutAt, 'disconnected'), OUTAGE_MS + 2000);
    await sleep(Math.max(0, cutAt + OUTAGE_MS - performance.now()));
    expect(rig.conn.state).toBe('disconnected');
    await expect(rig.conn.sendKey('2')).rejects.toThrow('the board is disconnected');
    const restored = stderrContains(rig.vboard!, 'vboard: line restored', 'the restore', 5000);
    rig.vboard!.kill('SIGUSR2');
    await restored;
    const backAt = performance.now();
    await rig.seen.until('connected after the blackout', () => rig.seen.stateSince(backAt, 'connected'), RECOVERY_LIMIT_MS + 5000);
    timings.blackout_ms = Math.round(performance.now() - cutAt);
    timings.blackout_recovery_ms = Math.round(rig.seen.stateSince(backAt, 'connected')!.at_ms - backAt);
    expect(timings.blackout_recovery_ms).toBeLessThanOrEqual(RECOVERY_LIMIT_MS);
    expect(rig.conn.protocol).toBe(2);
    expect(rig.transport.isOpen).toBe(true);
    await keyEchoed(rig);
  }, 40_000);

  it.concurrent('a 12 s device removal: reopened and back within 3 s of the device', async () => {
    const rig = new PtyRig();
    rigs.push(rig);
    await rig.startSocat();
    await rig.startBoard();
    await connected(rig);
    const board = rig.vboard!;
    const goneAt = performance.now();
    await rig.kill(rig.socat);
    await exited(board); // the board sees its end hang up and exits
    await rig.seen.until('disconnected while the device is gone', () => rig.seen.stateSince(goneAt, 'disconnected'), OUTAGE_MS + 2000);
    await sleep(Math.max(0, goneAt + OUTAGE_MS - performance.now()));
    expect(rig.conn.state).toBe('disconnected');
    expect(rig.transport.isOpen).toBe(false);
    const opensBefore = rig.transport.openCount;
    await rig.startSocat();
    const backAt = performance.now(); // the device node exists again
    await rig.startBoard();
    await rig.seen.until('connected after the removal', () => rig.seen.stateSince(backAt, 'connected'), RECOVERY_LIMIT_MS + 5000);
    timings.removal_ms = Math.round(backAt - goneAt);
    timings.removal_recovery_ms = Math.round(rig.seen.stateSince(backAt, 'connected')!.at_ms - backAt);
    expect(timings.removal_recovery_ms).toBeLessThanOrEqual(RECOVERY_LIMIT_MS);
    expect(rig.conn.protocol).toBe(2);
    // Polls of the missing device never opened anything: one open for the return.
    expect(rig.transport.openCount - opensBefore).toBe(1);
    await keyEchoed(rig);
  }, 40_000);
});
