/**
 * Import time for a 200 000-point GPX 1.1 track (about 13 MB, one point a metre), plain
 * and with a comment, a CDATA section and a DOCTYPE (one parser, saxes, reads both).
 * Run: npx tsx bench/importBench.ts [points]. Targets: 200 000 points under 1 s,
 * 1 000 000 under 2 s. Wall time, so only meaningful on an idle machine; CPU time per
 * stage (parse, GPX handling, geodesy, grade, profile, thinning): bench/importStages.ts.
 */
import { pathToFileURL } from 'node:url';
import { importRoute } from '../src/sim/routeImport/importRoute.ts';

export function syntheticGpx(points: number): string {
  const parts: string[] = [];
  for (let k = 0; k < points; k++) {
    const lat = 41.4 + k * 9e-6;
    const lon = -81.7 + k * 1e-6;
    parts.push(`<trkpt lat="${lat.toFixed(7)}" lon="${lon.toFixed(7)}"><ele>${(200 + 10 * Math.sin(k / 500)).toFixed(2)}</ele></trkpt>`);
  }
  return `<?xml version="1.0" encoding="UTF-8"?>\n<gpx version="1.1" creator="importBench" xmlns="http://www.topografix.com/GPX/1/1">\n<trk><name>bench</name><trkseg>\n${parts.join('\n')}\n</trkseg></trk></gpx>\n`;
}

function time(label: string, run: () => number): void {
  const t0 = performance.now();
  const n = run();
  console.log(`${label}: ${(performance.now() - t0).toFixed(0)} ms for ${n} points`);
}

function main(): void {
  const points = Number(process.argv[2] ?? 200_000);
  const text = syntheticGpx(points);
  console.log(`GPX of ${points} points, ${(text.length / 1e6).toFixed(1)} MB`);
  for (let run = 1; run <= 3; run++) {
    time(`importRoute, run ${run}`, () => importRoute(text, { fileName: 'bench.gpx' }).points.length);
  }
  const decorated = text.replace('<trk>', '<!-- a comment --><trk><desc><![CDATA[a < b & c]]></desc>').replace('<gpx ', '<!DOCTYPE gpx>\n<gpx ');
  time('importRoute, with a comment, CDATA and a DOCTYPE', () => importRoute(decorated, { fileName: 'bench.gpx' }).points.length);
}

// The test imports syntheticGpx from here; only a direct run times anything.
if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) main();
