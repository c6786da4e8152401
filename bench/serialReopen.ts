/**
 * What reopening a serial port costs a long-running Node host: N open/close cycles of one end
 * of a socat PTY pair, each mode in a fresh process, memory read after a forced GC.
 *   new-object   a new SerialPort per open (what NodeSerialTransport did before)
 *   reused       NodeSerialTransport: one SerialPort object for every session
 *   absent       NodeSerialTransport polling a path that is not there (the 2 s poll of a
 *                removed device): a stat, no open — the floor of Node's own churn
 *   npx tsx bench/serialReopen.ts [N]        (default 1000; needs socat)
 * Prints per mode: RSS and heap growth in total and per open. @serialport/bindings-cpp 13.0.0
 * leaks a native Poller per successful open whatever the caller does (docs/serial-protocol.md).
 */
import { spawn, spawnSync } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { SerialPort } from 'serialport';
import { NodeSerialTransport } from '../src/serial/nodeSerialTransport.ts';

const self = fileURLToPath(import.meta.url);
type Mode = 'new-object' | 'reused' | 'absent';

async function gcNow(): Promise<void> {
  for (let i = 0; i < 4; ++i) {
    (globalThis as { gc?: () => void }).gc?.();
    await new Promise((r) => setImmediate(r));
  }
}

async function child(mode: Mode, path: string, n: number): Promise<void> {
  const cycle = async (t: NodeSerialTransport) => {
    if (mode === 'absent') {
      await t.reopen();
      return;
    }
    await t.open();
    await t.close();
  };
  const newObject = async () => {
    const p = new SerialPort({ path, baudRate: 115200, autoOpen: false });
    await new Promise<void>((res, rej) => p.open((e) => (e ? rej(e) : res())));
    await new Promise<void>((res) => p.close(() => res()));
  };
  const t = new NodeSerialTransport({ path: mode === 'absent' ? join(path, '..', 'missing') : path });
  const one = () => (mode === 'new-object' ? newObject() : cycle(t));
  for (let i = 0; i < 50; ++i) await one(); // warm-up: JIT, pools
  await gcNow();
  const before = process.memoryUsage();
  // RSS moves in allocator-sized steps: the second half's growth shows the steady slope.
  let half = before;
  for (let i = 0; i < n; ++i) {
    await one();
    if (i === Math.floor(n / 2) - 1) {
      await gcNow();
      half = process.memoryUsage();
    }
  }
  await gcNow();
  const after = process.memoryUsage();
  process.stdout.write(
    JSON.stringify({ mode, n, rss: after.rss - before.rss, rssSecondHalf: after.rss - half.rss, heap: after.heapUsed - before.heapUsed, external: after.external - before.external }) + '\n',
  );
}

async function main(): Promise<void> {
  const [, , arg1, arg2, arg3] = process.argv;
  if (arg1 === '--child') return child(arg2 as Mode, arg3, Number(process.argv[5]));
  const n = Number(arg1 ?? 1000);
  if (spawnSync('sh', ['-c', 'command -v socat']).status !== 0) throw new Error('socat is needed');
  const dir = mkdtempSync(join(tmpdir(), 'serial-reopen-'));
  const a = join(dir, 'a');
  const socat = spawn('socat', ['-d', '-d', `pty,raw,echo=0,link=${a}`, `pty,raw,echo=0,link=${join(dir, 'b')}`], { stdio: ['ignore', 'ignore', 'pipe'] });
  await new Promise<void>((res) => socat.stderr.on('data', (d: Buffer) => d.toString().includes('starting data transfer loop') && res()));
  try {
    for (const mode of ['new-object', 'reused', 'absent'] as Mode[]) {
      const r = spawnSync(process.execPath, [...process.execArgv, '--expose-gc', self, '--child', mode, a, String(n)], { encoding: 'utf8' });
      if (r.status !== 0) throw new Error(`${mode}: ${r.stderr}`);
      const m = JSON.parse(r.stdout.trim().split('\n').at(-1)!);
      const kb = (b: number) => (b / 1024).toFixed(1);
      console.log(
        `${mode.padEnd(10)} ${n} opens: RSS +${kb(m.rss)} KiB (${(m.rss / n).toFixed(0)} B/open; second half ${((2 * m.rssSecondHalf) / n).toFixed(0)} B/open), heap +${kb(m.heap)} KiB (${(m.heap / n).toFixed(0)} B/open)`,
      );
    }
  } finally {
    socat.kill();
    rmSync(dir, { recursive: true, force: true });
  }
}

await main();
