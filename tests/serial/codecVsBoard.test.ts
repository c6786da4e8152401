/**
 * The page's receiver and the board's (native/protocol.c, through `vboard --stdio`) fed the
 * same stream of damaged lines must drop the same number: the board reports its count as
 * telemetry's rx_bad. Seeded single-byte damage (replace, insert, delete, a stray '$', a lost
 * newline) of the golden lines, plus the golden bad lines as they are. Skipped where vboard
 * is missing, except under CI (`npm test` builds it first).
 */
import { spawn } from 'node:child_process';
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { LineDecoder } from '../../src/serial/codec.ts';
import type { KeyMessage, TelemetryMessage } from '../../src/serial/messages.ts';
import { ascii, readGolden, seeded } from './helpers.ts';

const VBOARD = fileURLToPath(new URL('../../native/build/vboard', import.meta.url));
const enabled = existsSync(VBOARD) || !!process.env.CI;

/** Golden lines the board does not act on (H L M G T), so the only key it sees is the marker. */
function damagedStream(seed: number, count: number): Uint8Array {
  const rand = seeded(seed);
  const golden = readGolden();
  const bases = golden.ok.map((g) => g.line).filter((l) => /^\$EB[HLMGT]/.test(l));
  const out: string[] = golden.bad.map((b) => b.line + '\r\n');
  for (let i = 0; i < count; ++i) {
    let s = bases[Math.floor(rand() * bases.length)] + '\r\n';
    const at = Math.floor(rand() * s.length);
    const byte = String.fromCharCode(Math.floor(rand() * 256));
    switch (Math.floor(rand() * 5)) {
      case 0:
        s = s.slice(0, at) + byte + s.slice(at + 1);
        break;
      case 1:
        s = s.slice(0, at) + byte + s.slice(at);
        break;
      case 2:
        s = s.slice(0, at) + s.slice(at + 1);
        break;
      case 3:
        s = s.slice(0, at) + '$' + s.slice(at);
        break;
      default:
        s = s.replace('\n', ''); // runs into the next line
    }
    // A damaged key line would be acted on by the board; keep the stream key-free.
    out.push(s.replace(/\$EBK/g, '$EBX'));
  }
  return ascii(out.join(''));
}

describe.runIf(enabled)('page and board receivers agree (vboard --stdio)', () => {
  it('drop the same number of lines from 20 000 damaged ones', async () => {
    const stream = damagedStream(2012, 20_000);
    const page = new LineDecoder();
    page.push(stream);
    page.push(ascii('\n')); // closes whatever the stream left open, as the marker's '$' will on the board
    const pageDrops = page.dropTotal;
    expect(pageDrops).toBeGreaterThan(15_000);
    expect(pageDrops).toBeLessThan(65_535); // rx_bad saturates there

    const child = spawn(VBOARD, ['--stdio', '--speed', '50'], { stdio: ['pipe', 'pipe', 'pipe'] });
    const fromBoard = new LineDecoder();
    let echoed = false;
    let rxBadAfterMarker: number | undefined;
    const done = new Promise<void>((resolve, reject) => {
      const timer = setTimeout(() => reject(new Error('vboard did not echo the marker key within 20 s')), 20_000);
      child.stdout.on('data', (chunk: Buffer) => {
        for (const m of fromBoard.push(new Uint8Array(chunk))) {
          if (m.type === 'key' && (m as KeyMessage).key === '1' && (m as KeyMessage).source === 'R') echoed = true;
          else if (echoed && m.type === 'telemetry') {
            rxBadAfterMarker = (m as TelemetryMessage).rx_bad;
            clearTimeout(timer);
            resolve();
          }
        }
      });
      child.once('exit', (code) => reject(new Error(`vboard exited with ${code}`)));
    });
    // The marker: a key the board acts on only after everything before it was received.
    child.stdin.write(stream);
    child.stdin.write(ascii('\n$EBK,1*51\r\n'));
    try {
      await done;
    } finally {
      child.kill('SIGTERM');
    }
    expect(rxBadAfterMarker).toBe(pageDrops);
  });
});
