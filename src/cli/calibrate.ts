/**
 * npm run calibrate — fits the prototype preset to road test 1, predicts road tests 2 and 3 and measures
 * regeneration (src/sim/calibration), then writes docs/calibration.json, the road section of
 * docs/validation.md and src/sim/calibratedPrototype.ts. Deterministic: a rerun writes the same bytes.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { calibrate } from '../sim/calibration/calibrate.ts';
import { calibratedPrototypeSource, roadSection, withRoadSection } from '../sim/calibration/report.ts';
import { loadEbikeNode } from '../sim/node/loadWasm.ts';
import { flagsOrHelp } from './cliArgs.ts';

const USAGE = `usage: npm run calibrate

Fits the prototype preset (CdA, the rider's target speed, the battery's polarisation resistance) to road
test 1 on its reconstructed route, predicts road tests 2 and 3 without refitting, measures what
regeneration changes, and writes docs/calibration.json, the road section of docs/validation.md and
src/sim/calibratedPrototype.ts. Deterministic: a rerun writes the same bytes. Takes about a minute.
  --help     this text`;
flagsOrHelp(process.argv.slice(2), USAGE, [], 'calibrate');

const path = (rel: string) => fileURLToPath(new URL(`../../${rel}`, import.meta.url));

const json = `${JSON.stringify(calibrate(loadEbikeNode(), (line) => console.log(line)), null, 2)}\n`;
// Everything below is written from the JSON as committed (what tests/calibration.test.ts reads back).
const result = JSON.parse(json);
writeFileSync(path('docs/calibration.json'), json);
const report = path('docs/validation.md');
writeFileSync(report, withRoadSection(readFileSync(report, 'utf8'), roadSection(result)));
writeFileSync(path('src/sim/calibratedPrototype.ts'), calibratedPrototypeSource(result));
console.log('wrote docs/calibration.json, the road section of docs/validation.md, src/sim/calibratedPrototype.ts');
