/**
 * Route files' bytes to text (decodeRouteFile, the one function the page and the CLI
 * use): UTF-8 and UTF-16 with or without a byte-order mark are decoded to the same text
 * and route; what cannot be decoded is refused with a message that says "encoding".
 * tests/routeImportChromium.test.ts runs the same cases through the same function in
 * Chromium and expects the same results.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { RouteImportError } from '../src/sim/routeImport/geoRoute.ts';
import { importRoute } from '../src/sim/routeImport/importRoute.ts';
import { decodeRouteFile } from '../src/sim/routeImport/textEncoding.ts';

const gpxText = readFileSync(new URL('./fixtures/routes/euclid-1_1.gpx', import.meta.url), 'utf8').replaceAll('Euclid Ave ', 'Euclid Avé ');

const utf16 = (text: string, littleEndian: boolean, bom: boolean): Uint8Array => {
  const units = (bom ? '\ufeff' : '') + text;
  const out = new Uint8Array(units.length * 2);
  for (let k = 0; k < units.length; k++) {
    const c = units.charCodeAt(k);
    out[2 * k + (littleEndian ? 0 : 1)] = c & 0xff;
    out[2 * k + (littleEndian ? 1 : 0)] = c >> 8;
  }
  return out;
};
const utf8 = (text: string, bom = false): Uint8Array => {
  const b = new TextEncoder().encode(text);
  return bom ? Uint8Array.from([0xef, 0xbb, 0xbf, ...b]) : b;
};
const latin1 = (text: string): Uint8Array => Uint8Array.from([...text].map((c) => c.charCodeAt(0)));

/** Shared with the Chromium test: [label, bytes, the text expected or a message expected]. */
export function encodingCases(): [string, Uint8Array, string | RegExp][] {
  const declared16 = gpxText.replace('encoding="UTF-8"', 'encoding="UTF-16"');
  return [
    ['UTF-8', utf8(gpxText), gpxText],
    ['UTF-8 with a BOM', utf8(gpxText, true), gpxText],
    ['UTF-16LE with a BOM', utf16(declared16, true, true), declared16],
    ['UTF-16BE with a BOM', utf16(declared16, false, true), declared16],
    ['UTF-16LE without a BOM', utf16(declared16, true, false), declared16],
    ['UTF-16BE without a BOM', utf16(declared16, false, false), declared16],
    ['UTF-16 whose declaration says UTF-8', utf16(gpxText, true, true), /encoding problem: the file is UTF-16 but its XML declaration says encoding="UTF-8"/],
    ['ISO-8859-1, declared', latin1(gpxText.replace('encoding="UTF-8"', 'encoding="ISO-8859-1"')), gpxText.replace('encoding="UTF-8"', 'encoding="ISO-8859-1"')],
    ['Latin-1 bytes, undeclared', latin1(gpxText), /encoding problem: the file is not valid UTF-8 \(byte \d+, 0xe9, starts no UTF-8 character\)/],
    ['an unknown declared encoding', utf8(gpxText.replace('encoding="UTF-8"', 'encoding="x-klingon"')), /encoding problem: the XML declaration names the encoding "x-klingon", which is not supported/],
    ['declared UTF-16, 8-bit bytes', utf8(declared16), /encoding problem: the XML declaration says encoding="UTF-16" but the file is not UTF-16/],
    ['UTF-16 cut to an odd length', utf16(declared16, true, true).subarray(0, 101), /encoding problem: the file is UTF-16 but holds an odd number of bytes/],
    ['UTF-32', Uint8Array.from([0xff, 0xfe, 0, 0, 0x3c, 0, 0, 0]), /encoding problem: the file is UTF-32, which is not supported/],
  ];
}

describe('route file encodings: decoded or refused by one function', () => {
  it.each(encodingCases())('%s', (_, bytes, expected) => {
    if (typeof expected === 'string') {
      const text = decodeRouteFile(bytes, 'r.gpx');
      expect(text).toBe(expected);
      expect(importRoute(text, { fileName: 'r.gpx' }).name).toBe('Euclid Avé & E 9th to E 30th');
    } else {
      expect(() => decodeRouteFile(bytes, 'r.gpx')).toThrow(RouteImportError);
      expect(() => decodeRouteFile(bytes, 'r.gpx')).toThrow(expected);
      expect(() => decodeRouteFile(bytes, 'r.gpx')).toThrow(/^r\.gpx: encoding problem: .*save it as UTF-8 and import it again$/);
    }
  });
  it('text decoded the wrong way before import is named an encoding problem, not an XML one', () => {
    const asLatin1 = (b: Uint8Array) => String.fromCharCode(...b);
    expect(() => importRoute(asLatin1(utf16(gpxText, true, false)), { fileName: 'u.gpx' })).toThrow(/^u\.gpx: encoding problem: the file looks like UTF-16 \(NUL bytes between its characters\)/);
    expect(() => importRoute(asLatin1(utf16(gpxText, true, true)), { fileName: 'u.gpx' })).toThrow(/^u\.gpx: encoding problem: the file is UTF-16 \(it starts with a UTF-16 byte-order mark\) but was read as 8-bit text/);
    expect(() => importRoute(new TextDecoder().decode(utf16(gpxText, true, true)), { fileName: 'u.gpx' })).toThrow(/encoding problem/);
    expect(() => importRoute(new TextDecoder('utf-16le').decode(utf16(gpxText, false, true)), { fileName: 'u.gpx' })).toThrow(/encoding problem: the file is UTF-16 read with its bytes swapped/);
  });
});
