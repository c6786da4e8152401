/**
 * The two speed-ups of the GPX path that could change a result if they were wrong:
 * parseDecimal must be Number.parseFloat on every string, and xmlReader's list of
 * saxes's handler properties must be the names saxes's on() really uses.
 */
import { EVENTS, SaxesParser } from 'saxes';
import { afterEach, describe, expect, it } from 'vitest';
import { parseDecimal } from '../src/sim/routeImport/parseDecimal.ts';
import { SAXES_HANDLER_PROPERTIES } from '../src/sim/routeImport/xmlReader.ts';

/** Seeded LCG in [0, 1). */
function uniform(seed: number): () => number {
  let s = seed >>> 0;
  return () => (s = (Math.imul(s, 1664525) + 1013904223) >>> 0) / 2 ** 32;
}

describe('parseDecimal', () => {
  const differ: string[] = [];
  const same = (s: string) => {
    if (!Object.is(parseDecimal(s), Number.parseFloat(s))) differ.push(s);
  };
  afterEach(() => expect(differ.splice(0)).toEqual([]));

  it('equals parseFloat on edge cases', () => {
    for (const s of ['', '-', '.', '-.', '0', '-0', '00', '0.', '.5', '5.', '-0.0', '1e5', '1E-3', ' 1', '1 ', '+1', '--1', '1.2.3', '1,5', '0x10', 'Infinity', '-Infinity', 'NaN',
      '999999999999999', '9999999999999999', '123456789012345', '1234567890123456', '0.000000000000001', '0.1', '0.3', '41.4123456', '-81.7000001', '203.25',
      '٣', '1\u00a0', '12abc', '1.5e', '.e1', '1_000']) same(s);
  });

  it('equals parseFloat where the digits reach 2^53 and the fraction 10^22', () => {
    // 2^53 = 9007199254740992: below it the digits sum exactly, from it on they may not.
    for (const m of ['9007199254740990', '9007199254740991', '9007199254740992', '9007199254740993', '9007199254740995', '18014398509481985', '99999999999999999999']) {
      for (let point = 0; point < m.length; point++) {
        const s = point === 0 ? m : `${m.slice(0, point)}.${m.slice(point)}`;
        same(s);
        same(`-${s}`);
      }
    }
    for (let k = 20; k <= 24; k++) {
      same(`0.${'0'.repeat(k - 1)}1`);
      same(`1.${'3'.repeat(k)}`);
      same(`0.${'7'.repeat(k)}`);
    }
    for (const s of ['-89.82035066714288', '-89.99999999999999', '179.99999999999997', '-0.000000000000000000001', '00000000000000000000000001']) same(s);
  });

  it('equals parseFloat on the coordinates String(number) writes along the corpus equator', () => {
    const u = uniform(17);
    for (let k = 0; k < 100_000; k++) same(String(-90 + u() * 180));
  });

  it('equals parseFloat on 200 000 random decimals and near-decimals', () => {
    const u = uniform(11);
    const alphabet = '0123456789.-+e ';
    for (let k = 0; k < 100_000; k++) {
      const digits = 1 + Math.floor(u() * 18);
      let s = u() < 0.5 ? '-' : '';
      for (let j = 0; j < digits; j++) s += String(Math.floor(u() * 10));
      const point = Math.floor(u() * (digits + 1));
      same(point > 0 && point < digits ? s.slice(0, s.length - digits + point) + '.' + s.slice(s.length - digits + point) : s);
      let junk = '';
      for (let j = 0, n = Math.floor(u() * 8); j < n; j++) junk += alphabet[Math.floor(u() * alphabet.length)];
      same(junk);
    }
  });

  it('equals parseFloat on the coordinates a GPS writes', () => {
    const u = uniform(5);
    for (let k = 0; k < 50_000; k++) {
      same(((u() - 0.5) * 180).toFixed(7));
      same(((u() - 0.5) * 360).toFixed(Math.floor(u() * 10)));
      same(String((u() - 0.5) * 360));
    }
  });
});

describe('saxes handler properties', () => {
  it('are the names SaxesParser.on() sets', () => {
    const probe = Object.create(SaxesParser.prototype) as SaxesParser;
    for (const e of EVENTS) probe.on(e as 'text', () => {});
    expect(Object.keys(probe).sort()).toEqual([...SAXES_HANDLER_PROPERTIES].sort());
  });
});
