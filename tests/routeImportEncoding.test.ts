/**
 * Route files' bytes to text (decodeRouteFile, the one function the page and the CLI
 * use): UTF-8 and UTF-16 with or without a byte-order mark are decoded to the same text
 * and route; what cannot be decoded is refused with a message that says "encoding".
 * tests/routeImportChromium.test.ts runs the same cases through the same function in
 * Chromium and expects the same results.
 */
import { describe, expect, it } from 'vitest';
import { RouteImportError } from '../src/sim/routeImport/geoRoute.ts';
import { importRoute } from '../src/sim/routeImport/importRoute.ts';
import { decodeRouteFile } from '../src/sim/routeImport/textEncoding.ts';
import { encodingCases, gpxText, utf16 } from './fixtures/xml/encodingCases.ts';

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
