/** Shared pieces of the serial tests: the golden fixture, a seeded generator, the decoded form. */
import { readFileSync } from 'node:fs';
import type { BoardMessage } from '../../src/serial/messages.ts';
import type { DropReason } from '../../src/serial/codec.ts';
import { seeded } from '../seeded.ts';

export { seeded };

export interface GoldenOk {
  line: string;
  decoded: string;
}
export interface GoldenBad {
  reason: DropReason;
  line: string;
}

export interface GoldenCrc {
  text: string;
  crc: number;
}

/** golden.txt (EB1) or eb2-golden.txt, which adds "crc <text> <hex>" lines. */
export function readGolden(file: 'golden.txt' | 'eb2-golden.txt' = 'golden.txt'): { ok: GoldenOk[]; bad: GoldenBad[]; crc: GoldenCrc[] } {
  const text = readFileSync(new URL(`../fixtures/serial/${file}`, import.meta.url), 'utf8');
  const ok: GoldenOk[] = [];
  const bad: GoldenBad[] = [];
  const crc: GoldenCrc[] = [];
  for (const raw of text.split('\n')) {
    if (raw === '' || raw.startsWith('#')) continue;
    if (raw.startsWith('crc ')) {
      const [, t, hex] = raw.split(' ');
      crc.push({ text: t, crc: parseInt(hex, 16) });
      continue;
    }
    if (raw.startsWith('ok ')) {
      const bar = raw.indexOf(' | ');
      ok.push({ line: raw.slice(3, bar), decoded: raw.slice(bar + 3) });
    } else if (raw.startsWith('bad ')) {
      const sp = raw.indexOf(' ', 4);
      bad.push({ reason: raw.slice(4, sp) as DropReason, line: raw.slice(sp + 1) });
    } else {
      throw new Error(`${file}: cannot read ${JSON.stringify(raw)}`);
    }
  }
  return { ok, bad, crc };
}

/** The fixture's "decoded form" of a message. */
export function describe(m: BoardMessage): string {
  const q = (s: string) => `'${s}'`;
  switch (m.type) {
    case 'hello':
      return `hello version=${m.version} board=${q(m.board)} adc_bits=${m.adc_bits} period_ms=${m.period_ms}`;
    case 'lcd':
      return `lcd row=${m.row} text=${q(m.text)}`;
    case 'key':
      return `key key=${q(m.key)}${m.source ? ` source=${m.source}` : ''}`;
    case 'mode':
      return `mode mode=${m.mode} portb=0x${m.portb.toString(16).toUpperCase().padStart(2, '0')} screen=${m.screen} wait=${m.wait ? 1 : 0}`;
    case 'gear':
      return `gear gear=${m.gear} setpoint_adc=${m.setpoint_adc} position_adc=${m.position_adc}`;
    case 'telemetry':
      return `telemetry seq=${m.seq} t_ms=${m.t_ms} vbat_adc=${m.vbat_adc} ibat_adc=${m.ibat_adc} hall_period_us=${m.hall_period_us} pot_adc=${m.pot_adc} rx_bad=${m.rx_bad}`;
    case 'query':
      return 'query';
    case 'pid':
      return `pid kp=${m.kp} ki_milli=${m.ki_milli} kd=${m.kd}`;
    case 'versions':
      return `versions max_version=${m.max_version}`;
  }
}

export function randomBytes(n: number, seed: number): Uint8Array {
  const rand = seeded(seed);
  const out = new Uint8Array(n);
  for (let i = 0; i < n; ++i) out[i] = Math.floor(rand() * 256);
  return out;
}

export const ascii = (s: string): Uint8Array => Uint8Array.from(s, (c) => c.charCodeAt(0));
