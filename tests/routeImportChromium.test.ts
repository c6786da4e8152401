/**
 * Route import in Chromium against Node, through the same functions:
 *
 * - decodeRouteFile gives the same text, or the same refusal, for every case of
 *   tests/routeImportEncoding.test.ts (UTF-8, UTF-16 with and without a BOM, ...);
 * - importRoute gives the same route or message for a sample of the fuzz mutants;
 * - Chromium's own XML parser (DOMParser, libxml2) refuses what importRoute refuses as
 *   not well-formed, for the issue's malformed files, one file of each kind xmldom lets
 *   through (LENIENT in tests/xmlDifferential.test.ts), and 2 000 mutants: so "refused
 *   as an XML parser refuses it" is checked against a browser's parser, not only saxes.
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { importRoute } from '../src/sim/routeImport/importRoute.ts';
import { decodeRouteFile } from '../src/sim/routeImport/textEncoding.ts';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness } from './browser/harness.ts';
import { mutate, seeds } from './fixtures/xml/corpus.ts';
import { encodingCases } from './fixtures/xml/encodingCases.ts';
import { seeded } from './seeded.ts';

/** Numbers to 12 significant digits: Node's and Chromium's V8 differ in the last bit of Math.sin and friends (the haversine distances). */
const round = (_k: string, v: unknown): unknown => (typeof v === 'number' && Number.isFinite(v) ? Number(v.toPrecision(12)) : v);

const outcome = (f: () => unknown): string => {
  try {
    return JSON.stringify({ ok: f() }, round);
  } catch (e) {
    return JSON.stringify({ error: (e as Error).message });
  }
};

/** Malformed per the issue, and one of each kind xmldom accepts. */
const MALFORMED = [
  '<gpx a="1" a="2"/>', '<?xml version="2.0"?><gpx/>', '<?xml versio="1.0"?><gpx/>', '<?xml version="1.0" standalone="maybe"?><gpx/>',
  '<gpx>&#0;</gpx>', '<gpx>&#xD800;</gpx>', '<gpx>&#x110000;</gpx>', '<gpx>\u0001</gpx>', '<gpx>\uFFFE</gpx>', '<gpx>a & b</gpx>',
  '<gpx a=1/>', '<gpx a="1"b="2"/>', '<gpx a/>', '<gpx>]]></gpx>', '<gpx xmlns:p=""/>', '<gpx xmlns:xml="urn:x"/>', '<gpx><a:b/></gpx>',
  '<gpx xmlns:a="u" xmlns:b="u" a:x="1" b:x="2"/>', '<gpx><x:8a xmlns:x="u"/></gpx>', '<gpx/></x>', '<gpx/>x', '<gpx><?a:b c?></gpx>',
  '<gpx>&nbsp;</gpx>', '<!DOCTYPE gpx [<!ENTITY e "x">]><gpx>&e;</gpx>',
];

/**
 * Where importRoute is stricter than Chromium, by choice (docs/route-format.md): libxml2 reports breaches of
 * Namespaces in XML (a prefix or local name that is no NCName, a colon in a PI target, a namespace attribute
 * declared twice) as recoverable namespace errors, which Chromium lets through; and it expands entities
 * declared in the DTD, which importRoute never does.
 */
const STRICTER_THAN_CHROMIUM = [/: malformed name: /, /: duplicate attribute: xmlns:/, /: undefined entity /];

describe.runIf(browserTestsEnabled)('route import in Chromium, against Node', () => {
  let harness: BrowserHarness;
  let page: Page;
  beforeAll(async () => {
    // The dev server: the page imports the route-import modules themselves (/src/…), which a build does not serve.
    harness = await startBrowserHarness({ dev: true });
    ({ page } = await harness.openPage({ waitForReady: false }));
    // A string, so the test runner does not rewrite the page's import() as its own.
    await page.evaluate(`(async () => {
      window.__imp = await import('/src/sim/routeImport/importRoute.ts');
      window.__enc = await import('/src/sim/routeImport/textEncoding.ts');
    })()`);
  });
  afterAll(async () => {
    await harness?.close();
  });

  it('decodeRouteFile: the same text or the same refusal as in Node, for every encoding case', async () => {
    const cases = encodingCases();
    const inPage = await page.evaluate((all) => {
      const enc = (window as unknown as { __enc: { decodeRouteFile(b: Uint8Array, w: string): string } }).__enc;
      return all.map((bytes) => {
        try {
          return JSON.stringify({ ok: enc.decodeRouteFile(Uint8Array.from(bytes), 'r.gpx') });
        } catch (e) {
          return JSON.stringify({ error: (e as Error).message });
        }
      });
    }, cases.map(([, b]) => [...b]));
    expect(inPage).toEqual(cases.map(([, b]) => outcome(() => decodeRouteFile(b, 'r.gpx'))));
  });

  it('importRoute: the same route or message as in Node for 300 mutants', async () => {
    const rand = seeded(99);
    const pool = seeds();
    const texts = Array.from({ length: 300 }, () => mutate(rand, pool));
    const inPage = await page.evaluate((all) => {
      const imp = (window as unknown as { __imp: { importRoute(t: string, o: object): unknown } }).__imp;
      const rounded = (_k: string, v: unknown) => (typeof v === 'number' && Number.isFinite(v) ? Number(v.toPrecision(12)) : v);
      return all.map((t) => {
        try {
          return JSON.stringify({ ok: imp.importRoute(t, { fileName: 'm.gpx' }) }, rounded);
        } catch (e) {
          return JSON.stringify({ error: (e as Error).message });
        }
      });
    }, texts);
    const inNode = texts.map((t) => outcome(() => importRoute(t, { fileName: 'm.gpx' })));
    const at = (a: string, b: string) => [...a].findIndex((c, i) => c !== b[i]);
    const differ = inNode.flatMap((n, k) => (n === inPage[k] ? [] : [`#${k}\n node …${n.slice(at(n, inPage[k]) - 150, at(n, inPage[k]) + 50)}\n page …${inPage[k].slice(at(n, inPage[k]) - 150, at(n, inPage[k]) + 50)}`]));
    expect(differ).toEqual([]);
  });

  it("Chromium's DOMParser refuses what importRoute refuses as not well-formed, and accepts what it accepts", async () => {
    const rand = seeded(7);
    const pool = seeds();
    const texts = [...MALFORMED, ...Array.from({ length: 2000 }, () => mutate(rand, pool))].filter((t) => t.trimStart().startsWith('<'));
    const browserRefuses = await page.evaluate((all) => all.map((t) => new DOMParser().parseFromString(t, 'application/xml').getElementsByTagName('parsererror').length > 0), texts);
    const disagreements = texts
      .map((t, k) => {
        let refused = false;
        let why = '';
        try {
          importRoute(t, { fileName: 'm.gpx' });
        } catch (e) {
          why = (e as Error).message;
          refused = /: not well-formed XML|: encoding problem/.test(why);
        }
        if (refused === browserRefuses[k]) return undefined;
        if (refused && STRICTER_THAN_CHROMIUM.some((re) => re.test(why))) return undefined;
        return `${browserRefuses[k] ? 'Chromium refuses' : 'Chromium accepts'}, importRoute ${refused ? `refuses (${why})` : 'accepts'}: ${JSON.stringify(t.slice(0, 300))}`;
      })
      .filter(Boolean);
    expect(disagreements).toEqual([]);
    // Both sides of the line are exercised.
    expect(browserRefuses.filter(Boolean).length).toBeGreaterThan(500);
    expect(browserRefuses.filter((r) => !r).length).toBeGreaterThan(300);
  });
});
