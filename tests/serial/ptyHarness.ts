/**
 * A board on a PTY for the end-to-end tests: socat joins two pseudo-terminals, native/build/vboard
 * talks on one end, the page's Connection (through NodeSerialTransport) on the other. Every wait
 * is for a condition on what the connection emitted (with a generous timeout), never a fixed sleep.
 */
import { spawn, spawnSync, type ChildProcess } from 'node:child_process';
import { existsSync, lstatSync, mkdtempSync, rmSync, unlinkSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { Connection, type ConnectionState } from '../../src/serial/connection.ts';
import type { BoardMessage } from '../../src/serial/messages.ts';
import { NodeSerialTransport } from '../../src/serial/nodeSerialTransport.ts';

const root = fileURLToPath(new URL('../..', import.meta.url));
export const VBOARD = join(root, 'native/build/vboard');
export const hasSocat = spawnSync('sh', ['-c', 'command -v socat'], { encoding: 'utf8' }).status === 0;
if (!existsSync(VBOARD) && existsSync(join(root, 'native/host/vboard.c'))) spawnSync('make', ['-s', '-C', join(root, 'native'), 'build/vboard'], { stdio: 'ignore' });
/** Skipped where socat or vboard is missing, except under CI (.ci/run installs socat; npm test builds vboard). */
export const ptyEnabled = (hasSocat && existsSync(VBOARD)) || !!process.env.CI;

export interface Received {
  message: BoardMessage;
  raw: string;
  at_ms: number;
}

/** Everything the page saw, and a way to wait for a condition on it. */
export class Observer {
  readonly lines: Received[] = [];
  readonly states: { state: ConnectionState; reason: string; at_ms: number }[] = [];
  private waiters = new Set<() => void>();

  constructor(conn: Connection) {
    conn.on('message', (m) => {
      this.lines.push({ message: m.message, raw: m.raw, at_ms: performance.now() });
      this.poke();
    });
    conn.on('state', (s) => {
      this.states.push({ state: s.state, reason: s.reason, at_ms: performance.now() });
      this.poke();
    });
  }

  private poke(): void {
    for (const w of [...this.waiters]) w();
  }

  /** Resolves with the first truthy value of check(), re-evaluated on every event. */
  until<T>(what: string, check: () => T | undefined | false, timeout_ms = 10_000): Promise<T> {
    return new Promise<T>((resolve, reject) => {
      const tryIt = () => {
        const v = check();
        if (v !== undefined && v !== false) {
          this.waiters.delete(tryIt);
          clearTimeout(timer);
          resolve(v as T);
        }
      };
      const timer = setTimeout(() => {
        this.waiters.delete(tryIt);
        const last = this.lines.slice(-5).map((l) => l.raw);
        reject(new Error(`timed out after ${timeout_ms} ms waiting for ${what}; state ${this.states.at(-1)?.state}; last lines ${JSON.stringify(last)}`));
      }, timeout_ms);
      this.waiters.add(tryIt);
      tryIt();
    });
  }

  since(t_ms: number): Received[] {
    return this.lines.filter((l) => l.at_ms >= t_ms);
  }

  stateSince(t_ms: number, state: ConnectionState) {
    return this.states.find((s) => s.at_ms >= t_ms && s.state === state);
  }
}

/** Waits for a process's stderr to contain `text`. */
export function stderrContains(child: ChildProcess, text: string, what: string, timeout_ms = 5000): Promise<string> {
  return new Promise((resolve, reject) => {
    let seen = '';
    const timer = setTimeout(() => reject(new Error(`${what} not ready after ${timeout_ms} ms; stderr: ${seen}`)), timeout_ms);
    const onData = (d: Buffer) => {
      seen += d.toString();
      if (seen.includes(text)) {
        clearTimeout(timer);
        child.stderr!.off('data', onData);
        resolve(seen);
      }
    };
    child.stderr!.on('data', onData);
    child.once('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`${what} exited with ${code} before it was ready; stderr: ${seen}`));
    });
  });
}

export function exited(child: ChildProcess): Promise<number | null> {
  return child.exitCode !== null || child.signalCode !== null ? Promise.resolve(child.exitCode) : new Promise((resolve) => child.once('exit', (code) => resolve(code)));
}

/** existsSync follows links; a dangling one must go too. */
function isLink(path: string): boolean {
  try {
    return lstatSync(path).isSymbolicLink();
  } catch {
    return false;
  }
}

/** One PTY pair, one vboard, one page connection. */
export class PtyRig {
  readonly dir = mkdtempSync(join(tmpdir(), 'eb-pty-'));
  readonly boardLink = join(this.dir, 'board');
  readonly pageLink = join(this.dir, 'page');
  socat: ChildProcess | undefined;
  vboard: ChildProcess | undefined;
  readonly transport = new NodeSerialTransport({ path: this.pageLink, baudRate: 115200 });
  readonly conn = new Connection(this.transport);
  readonly seen = new Observer(this.conn);

  async startSocat(): Promise<void> {
    if (!hasSocat) throw new Error('socat is missing (CI installs it: .ci/run)');
    // Stale links of a killed socat would point at freed (or reused) /dev/pts numbers.
    for (const l of [this.boardLink, this.pageLink]) if (isLink(l)) unlinkSync(l);
    const child = spawn('socat', ['-d', '-d', `pty,raw,echo=0,link=${this.boardLink}`, `pty,raw,echo=0,link=${this.pageLink}`], { stdio: ['ignore', 'ignore', 'pipe'] });
    this.socat = child;
    // With -d -d socat says this once both PTYs and their links exist.
    await stderrContains(child, 'starting data transfer loop', 'socat');
  }

  async startBoard(): Promise<ChildProcess> {
    if (!existsSync(VBOARD)) throw new Error(`${VBOARD} is missing: run make -s -C native`);
    const child = spawn(VBOARD, ['--device', this.boardLink], { stdio: ['ignore', 'ignore', 'pipe'] });
    this.vboard = child;
    await stderrContains(child, `vboard: ${this.boardLink},`, 'vboard');
    return child;
  }

  async kill(child: ChildProcess | undefined): Promise<void> {
    if (!child || child.exitCode !== null || child.signalCode !== null) return;
    child.kill('SIGKILL');
    await exited(child);
  }

  /** The last message of a type (and filter), as the page heard it. */
  last<T extends BoardMessage>(type: T['type'], filter: (m: T) => boolean = () => true): T | undefined {
    for (let i = this.seen.lines.length - 1; i >= 0; --i) {
      const m = this.seen.lines[i].message;
      if (m.type === type && filter(m as T)) return m as T;
    }
    return undefined;
  }

  async dispose(): Promise<void> {
    await this.conn.close();
    await this.kill(this.vboard);
    await this.kill(this.socat);
    rmSync(this.dir, { recursive: true, force: true });
  }
}
