/** Route import (GPX 1.0/1.1, KML, GeoJSON), bad inputs, 200 000 points, export and round trips. */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { syntheticGpx } from '../bench/importBench.ts';
import type { Series } from '../src/sim/plant.ts';
import { RouteFormatError } from '../src/sim/routes.ts';
import { haversine_m } from '../src/sim/routeImport/geodesy.ts';
import { RouteImportError, type GeoRoute } from '../src/sim/routeImport/geoRoute.ts';
import { routeToGeoJson, routeToGpx, seriesToCsv } from '../src/sim/routeImport/exportRoute.ts';
import { routeGradeTable } from '../src/sim/routeImport/gradeTable.ts';
import { importRoute, type ImportOptions } from '../src/sim/routeImport/importRoute.ts';
import { referenceImport } from './xmlDifferentialReference.ts';

const fixture = (name: string): string => readFileSync(new URL(`./fixtures/routes/${name}`, import.meta.url), 'utf8');
const load = (text: string, fileName = 'test.gpx', more: ImportOptions = {}): GeoRoute => importRoute(text, { fileName, ...more });
/** The import (saxes, streamed) and the DOM reference (xmldom + togeojson, tests/xmlDifferentialReference.ts). */
const both = (text: string, fileName = 'test.gpx'): [GeoRoute, GeoRoute] => [load(text, fileName), referenceImport(text, { fileName })];
const gpx = (body: string, version = '1.1'): string =>
  `<?xml version="1.0"?><gpx version="${version}" xmlns="http://www.topografix.com/GPX/1/${version === '1.1' ? 1 : 0}">${body}</gpx>`;
const pt = (lat: number, lon: number, ele?: string): string =>
  `<trkpt lat="${lat}" lon="${lon}">${ele === undefined ? '' : `<ele>${ele}</ele>`}</trkpt>`;
const track = (...pts: string[]): string => gpx(`<trk><trkseg>${pts.join('')}</trkseg></trk>`);

describe('haversine', () => {
  it('one degree of latitude is 111.2 km on the mean sphere, and Public Square to University Circle is ~7.6 km', () => {
    expect(haversine_m(0, 0, 1, 0)).toBeCloseTo((6_371_008.8 * Math.PI) / 180, 6);
    expect(haversine_m(41.4995, -81.6937, 41.5079, -81.6089) / 1000).toBeCloseTo(7.1, 0);
    expect(haversine_m(41.5, -81.6, 41.5, -81.6)).toBe(0);
  });
});

describe('import: each format', () => {
  it('GPX 1.1: both track segments joined, names, licence, elevations, distances; both paths agree', () => {
    for (const r of both(fixture('euclid-1_1.gpx'), 'euclid-1_1.gpx')) {
      expect(r.format).toBe('gpx');
      expect(r.name).toBe('Euclid Ave & E 9th to E 30th');
      expect(r.licence).toBe('CC0-1.0');
      expect(r.source).toBe('euclid-1_1.gpx (GPX 1.1)');
      expect(r.points.map((p) => p.elevation_m)).toEqual([201.2, 201.9, 202.5, 204.0, 203.1]);
      expect(r.points[2]).toMatchObject({ lat_deg: 41.5009, lon_deg: -81.684 });
      expect(r.points[0].distance_m).toBe(0);
      const d = r.points.map((p) => p.distance_m);
      expect(d[4] - d[3]).toBeCloseTo(haversine_m(41.5017, -81.6745, 41.5025, -81.669), 9);
      expect(r.needsElevation).toBe(false);
      expect(r.warnings.join(' ')).toMatch(/2 GPX track segments joined/);
    }
    const [fast, dom] = both(fixture('euclid-1_1.gpx'));
    expect(fast).toEqual(dom);
  });
  it('GPX 1.0 with a route (rtept) and the root name', () => {
    const [fast, dom] = both(fixture('euclid-1_0.gpx'), 'euclid-1_0.gpx');
    expect(fast).toEqual(dom);
    expect(fast.name).toBe('E 30th to E 55th');
    expect(fast.source).toMatch(/GPX 1\.0/);
    expect(fast.points).toHaveLength(3);
    expect(fast.points[2].elevation_m).toBe(199);
  });
  it('KML LineString with altitudes', () => {
    const r = load(fixture('euclid.kml'), 'euclid.kml');
    expect(r.format).toBe('kml');
    expect(r.name).toBe('E 55th to University Circle');
    expect(r.points).toHaveLength(4);
    expect(r.points[3]).toMatchObject({ lat_deg: 41.5079, lon_deg: -81.6089, elevation_m: 208 });
  });
  it('KML clamped to the ground (all altitudes 0) needs elevation', () => {
    const text = fixture('euclid.kml').replace(/,(\d+\.\d)( |\n)/g, ',0$2');
    const r = load(text, 'flat.kml');
    expect(r.needsElevation).toBe(true);
    expect(r.warnings.join(' ')).toMatch(/every KML altitude is 0/);
  });
  it('GeoJSON FeatureCollection: the LineString, the Point ignored', () => {
    const r = load(fixture('euclid.geojson'), 'euclid.geojson');
    expect(r.format).toBe('geojson');
    expect(r.name).toBe('Euclid Avenue, GeoJSON');
    expect(r.points.map((p) => p.elevation_m)).toEqual([201.2, 201.9, 202.5, 204.0]);
  });
  it('tells formats apart by content, not by file name, and skips a BOM', () => {
    expect(load('\ufeff' + fixture('euclid.geojson'), 'route.gpx').format).toBe('geojson');
    expect(load(fixture('euclid.kml'), 'route.json').format).toBe('kml');
  });
  it('needs no XML parser passed in: one parser reads GPX and KML everywhere (the old xml option is ignored)', () => {
    const kml = importRoute(fixture('euclid.kml'), { fileName: 'a.kml' });
    expect(kml.points).toHaveLength(4);
    expect(importRoute(fixture('euclid.kml'), { fileName: 'a.kml', xml: () => null })).toEqual(kml);
    expect(kml).toEqual(referenceImport(fixture('euclid.kml'), { fileName: 'a.kml' }));
  });
});

describe('import: bad files do no harm', () => {
  const cases: [string, string, RegExp][] = [
    ['empty file', '', /the file is empty/],
    ['whitespace only', ' \n\t ', /the file is empty/],
    ['plain text', 'hello, world', /not a GPX, KML or GeoJSON file \(it starts with "hello, world"\)/],
    ['binary junk', '\u0000\u0001PK\u0003\u0004', /not a GPX, KML or GeoJSON file/],
    ['other XML', '<?xml version="1.0"?><html><body/></html>', /root element <html> is neither <gpx> nor <kml>/],
    ['truncated GPX', '<gpx version="1.1"><trk><trkseg><trkpt lat="1" lon="2">', /not well-formed XML at line 1, column 55: unclosed tag: trkpt$/],
    ['mismatched tags', '<gpx><trk></trkseg></gpx>', /not well-formed XML at line 1, column 19: unexpected close tag$/],
    ['undefined entity', gpx('<trk><name>&nbsp;</name></trk>'), /not well-formed XML at line 1, column \d+: undefined entity \(XML defines only/],
    ['malformed XML in a file of another root', '<html><body></html>', /not well-formed XML at line 1, column 19: unexpected close tag/],
    ['GPX with no points', gpx('<trk><trkseg></trkseg></trk>'), /GPX holds no track or route points/],
    ['GPX with only waypoints', gpx('<wpt lat="41.5" lon="-81.6"/><wpt lat="41.6" lon="-81.6"/>'), /2 waypoint\(s\) but no track or route/],
    ['GPX with one point', track(pt(41.5, -81.6, '200')), /GPX holds only one point; a route needs at least two/],
    ['GPX points without lat/lon', track('<trkpt lon="-81.6"/>', '<trkpt lat="x" lon="-81.6"/>'), /no GPX track segment or route has two points/],
    ['latitude out of range', track(pt(41.5, -81.6), pt(95, -81.6)), /point 2 has latitude 95°/],
    ['all points in one place', track(pt(41.5, -81.6), pt(41.5, -81.6)), /all 2 points are at the same place/],
    ['invalid JSON', '{"type": "Feature", ', /not valid JSON/],
    ['JSON array', '[1, 2, 3]', /must hold a JSON object/],
    ['GeoJSON bad position', '{"type":"LineString","coordinates":[[1,2],["a",3]]}', /coordinates\[1\] is not a \[longitude, latitude\] position/],
    ['GeoJSON one point', '{"type":"Point","coordinates":[-81.6,41.5]}', /GeoJSON holds only one point/],
    ['GeoJSON unknown type', '{"type":"Circle"}', /"Circle" is not a GeoJSON geometry type/],
    ['KML without a path', '<kml><Document><Placemark><Point><coordinates>-81.6,41.5</coordinates></Point></Placemark></Document></kml>', /KML holds only one point/],
    ['KML empty', '<kml xmlns="http://www.opengis.net/kml/2.2"><Document/></kml>', /KML holds no LineString or gx:Track/],
  ];
  it.each(cases)('%s: a RouteImportError naming the problem', (_, text, message) => {
    let error: unknown;
    try {
      load(text, 'bad.gpx');
    } catch (e) {
      error = e;
    }
    expect(error).toBeInstanceOf(RouteImportError);
    expect(error).toBeInstanceOf(RouteFormatError); // callers that catch the old class catch this too
    expect((error as Error).message).toMatch(/^bad\.gpx: /);
    expect((error as Error).message).toMatch(message);
  });
  it('too many points and too much text are refused before any work', () => {
    expect(() => load(track(pt(41.5, -81.6), pt(41.6, -81.6), pt(41.7, -81.6)), 'big.gpx', { maxPoints: 2 })).toThrow(
      /3 points is more than the limit of 2/,
    );
    expect(() => load(' '.repeat(50), 'big.gpx', { maxChars: 10 })).toThrow(/50 characters is more than the limit of 10/);
  });
  it('what is not text arrives as the typed error too', () => {
    expect(() => importRoute(42 as never, { fileName: 'x.kml' })).toThrow(/^x\.kml: expected the file's text, got number$/);
  });
  it('no elevation anywhere: needs elevation, no elevation_m; the grade refuses until filled', () => {
    const [r, d] = both(track(pt(41.5, -81.6), pt(41.501, -81.6), pt(41.502, -81.6)));
    expect(r).toEqual(d);
    expect(r.needsElevation).toBe(true);
    expect(r.points.every((p) => p.elevation_m === undefined)).toBe(true);
    expect(r.warnings.join(' ')).toMatch(/needs elevation/);
    expect(() => routeGradeTable(r)).toThrow(/has no elevations; fill them/);
  });
  it('NaN, missing and absurd elevations are interpolated along the route, with a warning', () => {
    const text = track(pt(41.5, -81.6, 'NaN'), pt(41.501, -81.6, '100'), pt(41.502, -81.6), pt(41.503, -81.6, '-99999'), pt(41.504, -81.6, '130'), pt(41.505, -81.6, 'abc'));
    const [r, d] = both(text);
    expect(r).toEqual(d);
    const h = r.points.map((p) => p.elevation_m as number);
    expect(h[0]).toBe(100); // before the first usable value: held
    expect(h[2]).toBeCloseTo(110, 6);
    expect(h[3]).toBeCloseTo(120, 6);
    expect(h[5]).toBe(130); // after the last: held
    expect(r.needsElevation).toBe(false);
    expect(r.warnings.join(' ')).toMatch(/4 of 6 points had a missing, non-numeric or implausible elevation/);
  });
  it('elevations steeper than any road (50 % over 20 m or more) are kept but named: how many points, the steepest, where; a 35 % street and GPS jitter between close points are not', () => {
    // 50 points 0.0002° (22.24 m) apart, the elevation jumping 200 → 700 m → 200 m …: 2250 % grade, a file of noise.
    const dy_m = haversine_m(41.5, -81.6, 41.5002, -81.6);
    const saw = load(track(...Array.from({ length: 50 }, (_, k) => pt(41.5 + k * 0.0002, -81.6, String(k % 2 ? 700 : 200)))));
    const [warning] = saw.warnings.filter((w) => /faster than 50 % grade/.test(w));
    // Every step is as steep, to round-off in the haversine: the steepest is one of them.
    expect(warning).toMatch(
      new RegExp(
        `^from 49 of 50 points the elevation changes faster than 50 % grade over the next 20 m or more \\(the steepest: [+−]500\\.0 m over ${dy_m.toFixed(1)} m, 1?\\d\\.\\d\\d km in\\): ` +
          "no road is that steep, so the file's elevations are likely noisy or not in metres; the ride smooths them over the grade window, and its profile does not pass through them$",
      ),
    );
    expect(saw.points.map((p) => p.elevation_m).slice(0, 3)).toEqual([200, 700, 200]);
    // One cliff: 15 m down within one 22 m step of an otherwise flat road, 1.2 km in (point 55 of 100) → one point.
    const cliff = load(track(...Array.from({ length: 100 }, (_, k) => pt(41.5 + k * 0.0002, -81.6, String(k < 55 ? 215 : 200)))));
    expect(cliff.warnings.join(' ')).toMatch(new RegExp(`^from 1 of 100 points .*\\(the steepest: −15\\.0 m over ${dy_m.toFixed(1)} m, ${((54 * dy_m) / 1000).toFixed(2)} km in\\)`));
    // Baldwin Street's 35 % over 200 m, and ±3 m of jitter between points 1.1 m apart on the flat: no warning.
    const street = load(track(...Array.from({ length: 11 }, (_, k) => pt(41.5 + k * 0.0002, -81.6, String(100 + 0.35 * k * dy_m)))));
    const jitter = load(track(...Array.from({ length: 200 }, (_, k) => pt(41.5 + k * 0.00001, -81.6, String(200 + (k % 2 ? 3 : -3))))));
    for (const r of [street, jitter]) expect(r.warnings.filter((w) => /faster than/.test(w))).toEqual([]);
  });
  it('a lone point in one segment is left out as togeojson leaves it out, in both readers', () => {
    const text = gpx(`<trk><trkseg>${pt(41.4, -81.6, '1')}</trkseg><trkseg>${pt(41.5, -81.6, '2')}${pt(41.6, -81.6, '3')}</trkseg></trk>`);
    const [r, d] = both(text);
    expect(r).toEqual(d);
    expect(r.points).toHaveLength(2);
    expect(r.warnings.join(' ')).toMatch(/1 GPX segment\(s\) or route\(s\) of a single point were left out/);
  });
});

describe('one XML parser: what XML refuses is refused, and markup never forces a slow path', () => {
  const body = `<trk><name>T</name><trkseg>${pt(41.5, -81.6, '1')}${pt(41.6, -81.6, '2')}</trkseg></trk>`;
  it.each([
    ['a comment', `<!-- hi -->${body}`],
    ['CDATA in a description and an elevation', body.replace('<name>T</name>', '<name>T</name><desc><![CDATA[a < b]]></desc>').replace('<ele>1</ele>', '<ele><![CDATA[1]]></ele>')],
    ['a processing instruction', `<?pi data?>${body}`],
    ['character and entity references', body.replace('lat="41.5"', 'lat="&#52;1.5"').replace('<name>T</name>', '<name>&#x54;</name>')],
    ['CRLF line ends', body.replace(/></g, '>\r\n<')],
  ])('%s: read by the same reader, the same route as without it', (_, withIt) => {
    const plain = load(gpx(body));
    expect(load(gpx(withIt))).toEqual(plain);
    expect(referenceImport(gpx(withIt), { fileName: 'test.gpx' })).toEqual(plain);
  });
  it('a DOCTYPE is read; an entity it declares is refused, not expanded', () => {
    const plain = load(gpx(body));
    expect(load(`<!DOCTYPE gpx>${gpx(body).replace('<?xml version="1.0"?>', '')}`)).toEqual(plain);
    const bomb = `<?xml version="1.0"?><!DOCTYPE gpx [<!ENTITY a "aaaaaaaaaa"><!ENTITY b "&a;&a;&a;&a;">]><gpx><trk><name>&b;</name></trk></gpx>`;
    expect(() => load(bomb)).toThrow(/not well-formed XML at line 1, column \d+: undefined entity/);
  });
  it.each([
    ['a duplicate attribute', gpx(`<trk><trkseg><trkpt lat="1" lat="2" lon="3"/></trkseg></trk>`), /column \d+: duplicate attribute: lat$/],
    ['the same attribute by two prefixes', `<gpx xmlns:a="urn:x" xmlns:b="urn:x"><trk a:n="1" b:n="2"/></gpx>`, /duplicate attribute: \{urn:x\}n$/],
    ['XML version 2.0', '<?xml version="2.0"?><gpx/>', /column 19: the XML declaration gives a version other than 1\.x$/],
    ['a declaration after white space', ' <?xml version="1.0"?><gpx/>', /an XML declaration must be at the start of the document$/],
    ['a malformed encoding name', '<?xml version="1.0" encoding="%"?><gpx/>', /malformed encoding name$/],
    ['&#0;', gpx('<trk><name>&#0;</name></trk>'), /a character reference names no XML character/],
    ['&#xD800; (a surrogate)', gpx('<trk><name>&#xD800;</name></trk>'), /a character reference names no XML character/],
    ['&#x110000; (beyond Unicode)', gpx('<trk><name>&#x110000;</name></trk>'), /a character reference names no XML character/],
    ['a raw control character', gpx('<trk><name>\u0001</name></trk>'), /disallowed character$/],
    ['a bare ampersand', gpx('<trk><name>Tom & Jerry</name></trk>'), /line 1, column \d+: '&' starts no entity or character reference \(an ampersand is written &amp;\)$/],
    ['an unquoted attribute', '<gpx version=1.1/>', /unquoted attribute value$/],
    ['"]]>" in text', gpx('<trk><name>a ]]> b</name></trk>'), /the string "\]\]>" is disallowed in char data$/],
    ['an unbound prefix', gpx('<trk><g:name>x</g:name></trk>'), /unbound namespace prefix: "g"$/],
    ['text after the root', `${gpx('')}x`, /text data outside of root node$/],
    ['a second root', `${gpx('')}<gpx/>`, /documents may contain only one root$/],
  ])('%s is refused as an XML parser refuses it, named, with no parser boilerplate', (_, text, message) => {
    let error: Error | undefined;
    try {
      load(text, 'bad.gpx');
    } catch (e) {
      error = e as Error;
    }
    expect(error).toBeInstanceOf(RouteImportError);
    expect(error?.message).toMatch(/^bad\.gpx: not well-formed XML at line \d+, column \d+: /);
    expect(error?.message).toMatch(message);
    expect(error?.message).not.toMatch(/This page contains|parsererror|xmldom|\d+:\d+:/);
  });
  it('a <trkpt> nested in a <trkpt> is a point of its own, after its parent, as togeojson reads it', () => {
    const text = gpx(
      '<trk><trkseg><trkpt lat="41.1" lon="-81.1"><trkpt lat="41.2" lon="-81.2"><ele>12</ele></trkpt><ele>11</ele></trkpt>' +
        '<trkpt lat="41.3" lon="-81.3"><extensions><ele>99</ele></extensions></trkpt></trkseg></trk>',
    );
    const [mine, dom] = both(text);
    expect(mine).toEqual(dom);
    expect(mine.points.map((p) => [p.lat_deg, p.elevation_m])).toEqual([
      [41.1, 12], // the first <ele> inside it, at any depth: the nested point's
      [41.2, 12],
      [41.3, 99],
    ]);
  });
  it('names: the first named track that has points, then the file (1.1 <metadata>, 1.0 root), then the file stem', () => {
    const seg = `<trkseg>${pt(41.5, -81.6, '1')}${pt(41.6, -81.6, '2')}</trkseg>`;
    const cases: [string, string][] = [
      [gpx(`<metadata><name>Meta</name></metadata><trk><name>Empty</name><trkseg/></trk><trk><name> </name>${seg}</trk><trk><name>Second</name>${seg}</trk>`), 'Second'],
      [gpx(`<metadata><name>  Meta  </name></metadata><trk>${seg}</trk>`), 'Meta'],
      [gpx(`<name>Root</name><trk>${seg}</trk>`, '1.0'), 'Root'],
      [gpx(`<trk><extensions><metadata><name>Deep</name></metadata></extensions>${seg}</trk>`), 'test'],
      [gpx(`<trk><trkseg><name>In a segment</name></trkseg>${seg}</trk>`), 'test'],
      [gpx(`<rte><name>Route</name><rtept lat="41.5" lon="-81.6"/><rtept lat="41.6" lon="-81.6"/></rte>`), 'Route'],
    ];
    for (const [text, name] of cases) {
      const [mine, dom] = both(text, 'test.gpx');
      expect(mine.name).toBe(name);
      expect(dom.name).toBe(name);
    }
  });
});

describe('200 000 points', () => {
  it('import correctly (the time is printed by bench/importBench.ts)', () => {
    const n = 200_000;
    const r = load(syntheticGpx(n), 'bench.gpx');
    expect(r.points).toHaveLength(n);
    expect(r.warnings).toEqual([]);
    const last = r.points[n - 1];
    expect(last.lat_deg).toBeCloseTo(41.4 + (n - 1) * 9e-6, 7);
    expect(last.elevation_m).toBeCloseTo(200 + 10 * Math.sin((n - 1) / 500), 2);
    // Each step is 9e-6° north, 1e-6° east: about 1.0 m.
    expect(last.distance_m / (n - 1)).toBeCloseTo(haversine_m(41.5, -81.6, 41.500009, -81.599999), 2);
    for (let k = 1; k < n; k++) if (!(r.points[k].distance_m > r.points[k - 1].distance_m)) expect.fail(`distance at ${k}`);
    const { grade } = routeGradeTable(r);
    // The table runs along the road, a little longer than the horizontal distance on a hilly track.
    const end_m = grade.distance_m[grade.distance_m.length - 1];
    expect(end_m / last.distance_m - 1).toBeGreaterThanOrEqual(0);
    expect(end_m / last.distance_m - 1).toBeLessThan(1e-3);
  });
  it('the streamed reader gives what xmldom + togeojson give (20 000-point sample)', () => {
    const [mine, dom] = both(syntheticGpx(20_000));
    expect(mine).toEqual(dom);
  });
});

describe('export and round trips', () => {
  const original = load(fixture('euclid-1_1.gpx'), 'euclid-1_1.gpx');
  const samePoints = (a: GeoRoute, b: GeoRoute): void => {
    expect(b.points).toHaveLength(a.points.length);
    a.points.forEach((p, k) => {
      const q = b.points[k];
      expect(Math.abs(q.lat_deg - p.lat_deg)).toBeLessThanOrEqual(5e-8);
      expect(Math.abs(q.lon_deg - p.lon_deg)).toBeLessThanOrEqual(5e-8);
      expect(Math.abs((q.elevation_m ?? NaN) - (p.elevation_m ?? NaN))).toBeLessThanOrEqual(0.005);
      // Each end of a segment moves by up to ~6 mm, so its length by up to ~1.5 cm.
      if (k > 0) {
        const step = (r: GeoRoute) => r.points[k].distance_m - r.points[k - 1].distance_m;
        expect(Math.abs(step(b) - step(a))).toBeLessThan(0.02);
      }
    });
  };
  it('GPX 1.1 out and back in: same points, name and licence, in both readers', () => {
    const text = routeToGpx(original);
    expect(text).toMatch(/^<\?xml version="1.0" encoding="UTF-8"\?>\n<gpx version="1.1"/);
    expect(text).toContain('<ele>201.2</ele>');
    for (const back of both(text, 'out.gpx')) {
      samePoints(original, back);
      expect(back.name).toBe(original.name);
      expect(back.licence).toBe(original.licence);
    }
  });
  it('GeoJSON out and back in: same points, name and licence', () => {
    const text = routeToGeoJson(original);
    const back = load(text, 'out.geojson');
    samePoints(original, back);
    expect(back.name).toBe(original.name);
    expect(back.licence).toBe(original.licence);
  });
  it('a route of many random points survives both formats to 1e-7° and 1 cm', () => {
    let seed = 7;
    const rand = () => ((seed = (seed * 1103515245 + 12345) % 2 ** 31) / 2 ** 31);
    const text = track(...Array.from({ length: 500 }, (_, k) => pt(41.4 + k * 1e-4 + rand() * 1e-5, -81.7 + rand() * 1e-3, (180 + rand() * 50).toFixed(3))));
    const r = load(text);
    samePoints(r, load(routeToGpx(r)));
    samePoints(r, load(routeToGeoJson(r), 'x.geojson'));
  });
  it('a route without elevation exports without <ele> and comes back needing elevation', () => {
    const r = load(track(pt(41.5, -81.6), pt(41.51, -81.6)));
    const text = routeToGpx(r);
    expect(text).not.toContain('<ele>');
    expect(load(text).needsElevation).toBe(true);
    expect(load(routeToGeoJson(r), 'x.geojson').needsElevation).toBe(true);
  });
  it('names with markup are escaped in GPX', () => {
    const r = { ...original, name: 'A <b> & "c"' };
    expect(load(routeToGpx(r)).name).toBe('A <b> & "c"');
  });
  it('a ride series goes out as CSV through seriesToCsv', () => {
    const series: Series = { columns: ['t_s', 'distance_m', 'drive_mode'] as never, rows: 2, data: Float64Array.from([0, 0, 1, 1, 5.5, 0]) };
    expect(seriesToCsv(series)).toBe('t_s,distance_m,mode\n0,0,regen\n1,5.5,battery\n');
  });
});
