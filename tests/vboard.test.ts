/**
 * native/build/vboard, the virtual board on a serial device, driven through --stdio (pipes):
 * it speaks EB1 from power-on, acts on keys sent to it, sends telemetry at 10 Hz of simulated
 * time, stops cleanly on SIGTERM or after --seconds, and names what is wrong with bad options.
 */
import { execFileSync, spawn, spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { beforeAll, describe, expect, it } from 'vitest';
import { eb1Line, txText } from '../src/sim/board.ts';

/** The line as sent, without its \r\n. */
const line = (body: string): string => txText(eb1Line(body)).slice(0, -2);

const nativeDir = fileURLToPath(new URL('../native/', import.meta.url));
const vboard = `${nativeDir}build/vboard`;

beforeAll(() => {
  execFileSync('make', ['-s', '-C', nativeDir, 'build/vboard'], { stdio: 'inherit' });
});

interface Run {
  code: number | null;
  signal: NodeJS.Signals | null;
  lines: string[];
  stderr: string;
}

function run(args: string[], feed: (write: (b: Uint8Array) => void, kill: () => void) => void): Promise<Run> {
  return new Promise((resolve, reject) => {
    const child = spawn(vboard, ['--stdio', ...args], { stdio: ['pipe', 'pipe', 'pipe'] });
    let out = '';
    let err = '';
    child.stdout.setEncoding('latin1').on('data', (d: string) => (out += d));
    child.stderr.setEncoding('utf8').on('data', (d: string) => (err += d));
    child.on('error', reject);
    child.on('close', (code, signal) => resolve({ code, signal, lines: out.split('\r\n'), stderr: err }));
    feed(
      (b) => child.stdin.write(b),
      () => child.kill('SIGTERM'),
    );
  });
}

const checksumOk = (line: string): boolean => {
  const m = /^\$(.*)\*([0-9A-F]{2})$/.exec(line);
  if (!m) return false;
  let ck = 0;
  for (const c of m[1]) ck ^= c.charCodeAt(0);
  return ck === parseInt(m[2], 16);
};

describe('vboard', () => {
  it('power-on lines, keys acted on and echoed, 10 Hz telemetry; exits 0 after --seconds', async () => {
    // Written at once: the pipe holds the bytes until vboard's first read, before its first pass.
    const r = await run(['--speed', '20', '--seconds', '4', '--adc-bits', '10'], (write) =>
      write(new Uint8Array([...eb1Line('EBK,2'), ...eb1Line('EBQ')])),
    );
    expect(r.code).toBe(0);
    const lines = r.lines.filter((l) => l.length > 0);
    expect(lines.every(checksumOk)).toBe(true);
    // The EB2 offer first; an EB1 page (this one sends EB1 lines) gets EB1 throughout.
    expect(lines.slice(0, 6).map((l) => l.slice(0, 4))).toEqual(['$EBV', '$EBH', '$EBL', '$EBL', '$EBM', '$EBG']);
    expect(lines[0]).toBe(line('EBV,2'));
    expect(lines[1]).toBe(line('EBH,1,PIC16F877A ebike,10,50'));
    expect(lines).toContain(line('EBK,2,R'));
    expect(lines).toContain(line('EBM,POWER,E3,MAIN,0'));
    expect(lines.filter((l) => l.startsWith('$EBH'))).toHaveLength(2); // power-on and the answer to Q
    // 4 s of simulated time: 80 passes, a T every second pass, seq counting up from 0.
    const t = lines.filter((l) => l.startsWith('$EBT,'));
    expect(t).toHaveLength(40);
    expect(t.map((l) => Number(l.split(',')[1]))).toEqual(Array.from({ length: 40 }, (_, k) => k));
    expect(t.map((l) => Number(l.split(',')[2]))).toEqual(Array.from({ length: 40 }, (_, k) => 100 * (k + 1)));
    // In power mode the battery discharges into the motor: ibat above the 512 zero.
    expect(Number(t.at(-1)!.split(',')[4])).toBeGreaterThan(512);
    expect(r.stderr).toMatch(/stopped after 4\.00 s simulated, 80 passes/);
  });

  it('SIGTERM stops it with exit code 0', async () => {
    const r = await run(['--speed', '5'], (_write, kill) => setTimeout(kill, 400));
    expect(r.signal).toBeNull();
    expect(r.code).toBe(0);
    expect(r.lines[1]).toBe(line('EBH,1,PIC16F877A ebike,8,50'));
  });

  it('bad options and devices exit 2 naming the problem', () => {
    const cases: [string[], RegExp][] = [
      [['--device', '/dev/does-not-exist-vboard'], /cannot open device \/dev\/does-not-exist-vboard: No such file/],
      [['--device', '/dev/null'], /\/dev\/null is not a terminal/],
      [['--stdio', '--baud', '1234'], /--baud 1234: is not one of 9600/],
      [['--stdio', '--speed', 'fast'], /--speed fast: is not a number/],
      [['--stdio', '--adc-bits', '12'], /--adc-bits 12: is not 8 or 10/],
      [['--stdio', '--start-gear', '10'], /--start-gear 10: is not a gear from 1 to 9/],
      [['--stdio', '--seconds', '-1'], /--seconds -1: is not a positive number/],
      [['--stdio', '--turbo'], /unknown option --turbo/],
      [[], /give --device PATH or --stdio/],
    ];
    for (const [args, message] of cases) {
      const r = spawnSync(vboard, args, { encoding: 'utf8', input: '' });
      expect(r.status, args.join(' ')).toBe(2);
      expect(r.stderr).toMatch(message);
    }
  });
});
