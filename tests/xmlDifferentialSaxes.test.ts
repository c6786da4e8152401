/**
 * The fast paths of src/sim/routeImport/saxesScan.ts against saxes as shipped: a parser
 * with them and a plain SaxesParser read the same text, and must emit the same events
 * (every payload), the same errors (saxes's messages, with line and column) and report
 * the same line, column and position at each, on
 *
 * - 4 000 seeded mutants of the differential corpus (tests/fixtures/xml/corpus.ts),
 * - 8 000 seeded "token soups": markup fragments, line ends, tabs, "]]>", controls,
 *   surrogates and non-ASCII name characters, glued at random,
 * - every character below U+0100 (and a few beyond) in a name, an attribute value and text,
 * - tags of 1 to 12 attributes with random duplicates,
 * - start and end tags built from every variation sOpenWaka's whole-tag path must tell
 *   apart (quotes, spaces, tabs, line ends, '/', '>' and '=' in and around attributes,
 *   names read before, a second root, text before the '<'), and a GPX of repeated points,
 *   with opentagstart and attribute events logged too,
 *
 * each fed whole and in random chunks (saxes's end-of-chunk paths), with a text handler
 * and without (readXml switches it off outside <ele> and <name>). The error handler does
 * not throw, so saxes's recovery after an error is compared too.
 */
import { SaxesParser, type SaxesOptions } from 'saxes';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { describe, expect, it } from 'vitest';
import * as scan from '../src/sim/routeImport/saxesScan.ts';
import { DUPLICATE_SCAN_MAX, FAST_TAG_MAX_ATTRIBUTES, installSaxesScans, SAXES_SCANNED_FIELDS, SAXES_SCANNED_METHODS } from '../src/sim/routeImport/saxesScan.ts';
import { mutate, seeds } from './fixtures/xml/corpus.ts';
import { seeded } from './seeded.ts';

class Scanned extends SaxesParser {}
installSaxesScans(Scanned.prototype);

const OPTIONS: SaxesOptions = { xmlns: false, position: true, defaultXMLVersion: '1.0', forceXMLVersion: true };

function events(P: typeof SaxesParser, chunks: string[], withText: boolean): string[] {
  const p = new P(OPTIONS);
  const log: string[] = [];
  // saxes's private state number too: a handler that throws leaves the parser in it.
  const at = () => `@${p.line}:${p.column}:${p.position}:${p.columnIndex}:${(p as unknown as { state: number }).state}`;
  p.on('error', (e) => log.push(`error ${e.message} ${at()}`));
  p.on('opentagstart', (t) => log.push(`start ${t.name} ${JSON.stringify(Object.entries(t.attributes))} ${at()}`));
  p.on('attribute', (a) => log.push(`attribute ${a.name} ${JSON.stringify(a.value)} ${at()}`));
  p.on('opentag', (t) => log.push(`open ${t.name} ${JSON.stringify(Object.entries(t.attributes))} ${t.isSelfClosing} ${at()}`));
  p.on('closetag', (t) => log.push(`close ${t.name} ${at()}`));
  if (withText) p.on('text', (t) => log.push(`text ${JSON.stringify(t)} ${at()}`));
  p.on('cdata', (t) => log.push(`cdata ${JSON.stringify(t)} ${at()}`));
  p.on('comment', (t) => log.push(`comment ${JSON.stringify(t)} ${at()}`));
  p.on('processinginstruction', (t) => log.push(`pi ${JSON.stringify(t)} ${at()}`));
  p.on('doctype', (t) => log.push(`doctype ${JSON.stringify(t)} ${at()}`));
  p.on('xmldecl', (t) => log.push(`xmldecl ${JSON.stringify(t)} ${at()}`));
  for (const c of chunks) p.write(c);
  p.close();
  log.push(`end ${at()}`);
  return log;
}

const FRAGMENTS = [
  '<', '>', '</', '/>', '<a', '<trkpt', '</trkpt>', '<ele>', '</ele>', ' lat="', ' lon=\'', '"', "'", '=', ' ', '  ', '\n', '\r', '\r\n', '\t',
  'x', 'lat', '41.5', '-81.7', ':', 'p:q', '.', '-', '_', '0', 'é', '·', '\u0301', '\u203f', '😀', '\uD800', '\uDC00', '\u0001', '\uFFFE',
  '<trkpt lat="41.5" lon="-81.7">', '<a b="c"/>', "<a b='c' d=\"e\">", '<a\tb="1"\t>', '<a b="1"c="2">', '<a b="1" />', '<a / >',
  '<a b = "1">', '<a b="x>y">', '</a>', '</a >', '</>', '</1>', '<lat', ' lat="1"', '/', '<é a="1">',
  ']', ']]', ']]>', '&', '&amp;', '&#x41;', '&lt;', ';', '<!-- c -->', '<![CDATA[d]]>', '<?pi x?>', '<!DOCTYPE a>', '<?xml version="1.0"?>',
];

function soup(rand: () => number): string {
  const n = 1 + Math.floor(rand() * 40);
  let s = rand() < 0.7 ? '<r>' : '';
  for (let k = 0; k < n; k++) s += FRAGMENTS[Math.floor(rand() * FRAGMENTS.length)];
  return rand() < 0.7 ? `${s}</r>` : s;
}

function chunked(text: string, rand: () => number): string[] {
  const out: string[] = [];
  for (let at = 0; at < text.length; ) {
    const len = 1 + Math.floor(rand() * 12);
    out.push(text.slice(at, at + len));
    at += len;
  }
  return out;
}

describe('saxesScan fast paths give exactly what saxes gives', () => {
  it('relies only on saxes methods, fields and state numbers that exist', () => {
    const p = new SaxesParser(OPTIONS) as unknown as Record<string, unknown>;
    for (const m of SAXES_SCANNED_METHODS) expect(typeof p[m], m).toBe('function');
    (p as unknown as SaxesParser).write('<a b="c">');
    for (const f of SAXES_SCANNED_FIELDS) expect(f in p, f).toBe(true);
    const source = readFileSync(createRequire(import.meta.url).resolve('saxes'), 'utf8');
    const states = Object.entries(scan).filter(([name]) => name.startsWith('S_'));
    expect(states.length).toBeGreaterThanOrEqual(9);
    for (const [name, value] of states) expect(source, name).toContain(`const ${name} = ${value as number};`);
    expect(source).toContain('const FORBIDDEN_START = 0;');
  });

  it('for every character below U+0100 and a few beyond, in a name, an attribute value and text', () => {
    const extra = [0x203f, 0x2040, 0x0300, 0x036f, 0xd800, 0xdbff, 0xdc00, 0xe000, 0xfffd, 0xfffe];
    const codes = [...Array.from({ length: 0x100 }, (_, c) => c), ...extra];
    for (const c of codes) {
      const ch = String.fromCharCode(c);
      for (const text of [`<r${ch}x a${ch}="v${ch}w" b='${ch}'>t${ch}u</r${ch}x>`, `<r>\n${ch}\n</r${ch}>`, `<r a="${ch}"/>`]) {
        for (const withText of [true, false]) expect(events(Scanned, [text], withText), `U+${c.toString(16)} ${JSON.stringify(text)}`).toEqual(events(SaxesParser, [text], withText));
      }
    }
  });

  it('finds duplicate attributes as saxes does, on tags of 1 to 12 attributes (names compared up to DUPLICATE_SCAN_MAX, looked up beyond)', () => {
    const rand = seeded(11);
    for (let n = 1; n <= 12; n++) {
      for (let trial = 0; trial < 50; trial++) {
        const names = Array.from({ length: n }, () => ['a', 'b', 'lat', 'lon', 'la', 'c:d', 'e'][Math.floor(rand() * 7)]);
        const text = `<r ${names.map((a, k) => `${a}="${k}"`).join(' ')}/>`;
        expect(events(Scanned, [text], false), text).toEqual(events(SaxesParser, [text], false));
      }
    }
    expect(DUPLICATE_SCAN_MAX).toBeLessThan(12);
  });

  it('reads start and end tags of every form the whole-tag path tells apart as saxes does', () => {
    const names = ['a', 'trkpt', 'lat', 'p:q', 'a.b-c_1', 'A', '_', ':', 'é', 'a\u0301'];
    const spaces = ['', ' ', '  ', '\t', ' \t', '\n', '\r\n', '\r'];
    const values = ['', '1', '41.5', 'a b', 'x>y', "'", '"', 'a&amp;b', 'a&b', 'a<b', 'a\tb', 'a\nb', '\u0001', '😀', '\uD800', 'é', ']]>'];
    const rand = seeded(31);
    const pick = <T,>(a: T[]): T => a[Math.floor(rand() * a.length)];
    const problems: string[] = [];
    for (let trial = 0; trial < 6000 && problems.length < 3; trial++) {
      const name = pick(names);
      let tag = `<${name}`;
      const attributes = Math.floor(rand() * 10);
      for (let k = 0; k < attributes; k++) {
        const q = rand() < 0.8 ? '"' : "'";
        tag += `${pick(spaces.slice(1))}${rand() < 0.1 ? pick(spaces) : ''}${pick(names)}${rand() < 0.05 ? ' ' : ''}=${rand() < 0.05 ? ' ' : ''}${q}${pick(values)}${rand() < 0.97 ? q : ''}`;
      }
      tag += `${pick(spaces)}${rand() < 0.3 ? '/>' : rand() < 0.9 ? '>' : pick(['/ >', '', '<', 'x>'])}`;
      const close = rand() < 0.3 ? '' : `</${rand() < 0.8 ? name : pick(names)}${rand() < 0.1 ? pick(spaces) : ''}>`;
      const before = pick(['', 'text', '\n', 'a&amp;b', ']]', '<x/>', '<?pi?>', '<!--c-->']);
      const text = rand() < 0.2 ? `${tag}${close}` : rand() < 0.1 ? `<r/>${tag}${close}` : `<r>${before}${tag}t${close}${before}</r>`;
      const withText = rand() < 0.5;
      for (const chunks of [[text], chunked(text, rand)]) {
        const mine = events(Scanned, chunks, withText);
        const theirs = events(SaxesParser, chunks, withText);
        if (mine.join('\n') !== theirs.join('\n')) {
          const k = mine.findIndex((e, j) => e !== theirs[j]);
          problems.push(`event ${k}\n  scanned ${mine[k]}\n  saxes   ${theirs[k]}\n  text ${JSON.stringify(text)}`);
        }
      }
    }
    expect(problems).toEqual([]);
    expect(FAST_TAG_MAX_ATTRIBUTES).toBeLessThan(10);
  });

  it('reads a GPX of repeated points (every name read again, from the name cache) as saxes does', () => {
    const points = Array.from({ length: 300 }, (_, k) => `<trkpt lat="${(k * 0.001).toFixed(6)}" lon='-${k}.5'>\n <ele>${k}</ele>\t<time>t</time></trkpt>`);
    const text = `<?xml version="1.0"?>\n<gpx version="1.1"><trk><name>n</name><trkseg>\n${points.join('\n')}\n</trkseg></trk></gpx>\n`;
    for (const withText of [true, false]) {
      expect(events(Scanned, [text], withText)).toEqual(events(SaxesParser, [text], withText));
      const rand = seeded(5);
      const chunks = chunked(text, rand);
      expect(events(Scanned, chunks, withText)).toEqual(events(SaxesParser, chunks, withText));
    }
  });

  it('on 4 000 corpus mutants and 8 000 token soups, whole and chunked, with and without a text handler', () => {
    const rand = seeded(20_261_217);
    const pool = seeds();
    const problems: string[] = [];
    let compared = 0;
    for (let i = 0; i < 12_000 && problems.length < 3; i++) {
      const text = i % 3 === 0 ? mutate(rand, pool) : soup(rand);
      const withText = rand() < 0.5;
      for (const chunks of [[text], chunked(text, rand)]) {
        const mine = events(Scanned, chunks, withText);
        const theirs = events(SaxesParser, chunks, withText);
        compared++;
        if (mine.join('\n') !== theirs.join('\n')) {
          const k = mine.findIndex((e, j) => e !== theirs[j]);
          problems.push(`#${i} (${chunks.length} chunks): event ${k}\n  scanned ${mine[k]}\n  saxes   ${theirs[k]}\n  text ${JSON.stringify(text.slice(0, 400))}`);
        }
      }
    }
    expect(problems).toEqual([]);
    expect(compared).toBe(24_000);
  }, 120_000);

});
