/**
 * The differential fuzz of route import's XML reading: 100 000 seeded mutants of
 * real-world-style GPX and KML files (tests/fixtures/xml/corpus.ts), each imported by
 * importRoute (saxes, streamed) and by the DOM-based reference (xmldom + togeojson,
 * tests/xmlDifferentialReference.ts). For every mutant:
 *
 * - importRoute throws nothing but a RouteImportError naming the file, with no parser
 *   boilerplate in it;
 * - it refuses as not well-formed exactly what saxes's own namespace-aware mode
 *   refuses (the namespace checks of xmlReader.ts are equivalent to saxes's);
 * - where xmldom refuses the XML, importRoute refuses it too;
 * - where xmldom accepts a file importRoute refuses, the refusal is of a kind xmldom is
 *   known to let through (LENIENT, each kind checked against Chromium's parser in
 *   tests/routeImportChromium.test.ts);
 * - everywhere else both give the same route, or the same message, to the last bit.
 *
 * Deterministic (seeded), bounded (a count, not a time), and about 20-40 s here.
 */
import { SaxesParser } from 'saxes';
import { isDeepStrictEqual } from 'node:util';
import { describe, expect, it } from 'vitest';
import { RouteImportError } from '../src/sim/routeImport/geoRoute.ts';
import { importRoute } from '../src/sim/routeImport/importRoute.ts';
import { mutate, seeds } from './fixtures/xml/corpus.ts';
import { seeded } from './seeded.ts';
import { referenceImport } from './xmlDifferentialReference.ts';

export const MUTANTS = Number(process.env.XML_MUTANTS ?? 100_000);

/** Well-formedness errors @xmldom/xmldom 0.9 does not report (by importRoute's wording of saxes's message). */
export const LENIENT: [string, RegExp][] = [
  ['bare & (no reference)', /'&' starts no entity or character reference/],
  ['character reference to a non-character (&#0; &#xD800; &#x110000;)', /a character reference names no XML character/],
  ['control or non-character code point (U+0001, U+FFFE)', /disallowed character(?! in)/],
  ['disallowed character in an attribute name', /disallowed character in attribute name/],
  ['attribute without a value', /attribute without value/],
  ['unquoted attribute value', /unquoted attribute value/],
  ['no white space between attributes', /no whitespace between attributes/],
  ['"]]>" in character data', /the string "\]\]>" is disallowed/],
  ['xmlns:p="" (undeclaring a prefix, XML 1.0)', /invalid attempt to undefine prefix/],
  ['xml or xmlns prefix bound wrongly', /(?:xml|xmlns) prefix must be bound|may not assign|default namespace may not be set/],
  ['colon misplaced in a name (NCName)', /malformed name/],
  ['unmatched closing tag after the root', /unmatched closing tag|text data outside of root node/],
  ['duplicate attribute by namespace', /duplicate attribute: \{/],
  ['"/ >" closing an empty-element tag', /forward-slash in opening tag not followed by >/],
];

const BOILERPLATE = /This page contains the following errors|Below is a rendering|parsererror|\[xmldom|@#\[line|element parse error/;

/** Refused by saxes itself in namespace-aware mode, the independent judge of xmlReader.ts's checks. */
function saxesRefuses(text: string): boolean {
  const parser = new SaxesParser({ xmlns: true, defaultXMLVersion: '1.0', forceXMLVersion: true });
  let refused = false;
  parser.on('error', () => {
    refused = true;
    throw new Error('stop');
  });
  try {
    parser.write(text.charCodeAt(0) === 0xfeff ? text.slice(1) : text).close();
  } catch {
    refused = true;
  }
  return refused;
}

type Outcome = { route: unknown } | { error: string };
const outcome = (f: () => unknown): Outcome => {
  try {
    return { route: f() };
  } catch (e) {
    return { error: e instanceof RouteImportError ? e.message : `${(e as Error).constructor.name}: ${(e as Error).message}` };
  }
};

describe('XML differential fuzz: importRoute (saxes) against xmldom + togeojson', () => {
  it(`${MUTANTS} seeded mutants: no disagreement, no uncaught error`, () => {
    const rand = seeded(20_261_216);
    const pool = seeds();
    const counts = { agreeRoute: 0, agreeError: 0, bothRefuse: 0, lenient: new Map<string, number>() };
    const problems: string[] = [];
    const t0 = performance.now();
    let run = 0;
    for (let i = 0; i < MUTANTS && problems.length < 5; i++, run++) {
      const text = mutate(rand, pool);
      const fileName = `mutant-${i}.${i % 2 ? 'gpx' : 'kml'}`;
      let mine: Outcome;
      try {
        mine = { route: importRoute(text, { fileName }) };
      } catch (e) {
        if (!(e instanceof RouteImportError) || !e.message.startsWith(`${fileName}: `) || BOILERPLATE.test(e.message)) {
          problems.push(`#${i}: uncaught or unclear error ${String(e)} for ${JSON.stringify(text.slice(0, 300))}`);
          continue;
        }
        mine = { error: e.message };
      }
      const refusedXml = 'error' in mine && /: not well-formed XML|: encoding problem/.test(mine.error);
      // Two gaps in saxes, closed in xmlReader.ts and refused by xmldom too: xmlns:4ml (a prefix that is no NCName), a malformed DOCTYPE.
      const saxesGap = refusedXml && /: malformed name: xmlns:|: malformed DOCTYPE/.test((mine as { error: string }).error);
      if (text.trimStart().startsWith('<') && refusedXml !== saxesRefuses(text) && !saxesGap) {
        problems.push(`#${i}: importRoute ${refusedXml ? 'refuses' : 'accepts'} XML saxes (xmlns) ${refusedXml ? 'accepts' : 'refuses'}: ${JSON.stringify(text.slice(0, 400))} ${JSON.stringify(mine).slice(0, 200)}`);
        continue;
      }
      const ref = outcome(() => referenceImport(text, { fileName }));
      if ('error' in ref && ref.error.startsWith('Error: xmldom:')) {
        if (refusedXml || ('error' in mine && /: not a GPX, KML or GeoJSON file|: the file is empty|: not valid JSON/.test(mine.error))) counts.bothRefuse++;
        else problems.push(`#${i}: xmldom refuses (${ref.error.slice(0, 120)}), importRoute does not: ${JSON.stringify(text.slice(0, 400))}`);
        continue;
      }
      if (refusedXml) {
        const kind = LENIENT.find(([, re]) => re.test((mine as { error: string }).error));
        if (kind) counts.lenient.set(kind[0], (counts.lenient.get(kind[0]) ?? 0) + 1);
        else problems.push(`#${i}: importRoute refuses what xmldom accepts, of no known kind: ${(mine as { error: string }).error} ${JSON.stringify(text.slice(0, 400))}`);
        continue;
      }
      if (!isDeepStrictEqual(mine, ref)) {
        problems.push(`#${i}: different results\n  mine ${JSON.stringify(mine).slice(0, 400)}\n  ref  ${JSON.stringify(ref).slice(0, 400)}\n  text ${JSON.stringify(text.slice(0, 1500))}`);
        continue;
      }
      if ('route' in mine) counts.agreeRoute++;
      else counts.agreeError++;
    }
    const seconds = (performance.now() - t0) / 1000;
    console.log(
      `xml differential: ${run} mutants in ${seconds.toFixed(1)} s: same route ${counts.agreeRoute}, same message ${counts.agreeError}, ` +
        `both refuse the XML ${counts.bothRefuse}, refused where xmldom is lenient ${[...counts.lenient.values()].reduce((a, b) => a + b, 0)} ` +
        `(${[...counts.lenient].map(([k, n]) => `${k}: ${n}`).join('; ')})`,
    );
    expect(problems).toEqual([]);
    // The corpus must exercise both readers, not only the refusal.
    expect(counts.agreeRoute).toBeGreaterThan(MUTANTS / 10);
    expect(counts.agreeError).toBeGreaterThan(MUTANTS / 100);
  }, 600_000);
});
