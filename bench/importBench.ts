/**
 * Import time for a 200 000-point GPX 1.1 track (about 13 MB, one point a metre):
 * the default path (fast scanner) and, for comparison, xmldom + togeojson.
 * Run: npx tsx bench/importBench.ts [points]. The target is under 1 s for the default path.
 */
import { pathToFileURL } from 'node:url';
import { importRoute } from '../src/sim/routeImport/importRoute.ts';
import { xmldomParser } from '../src/sim/routeImport/xmldomParser.ts';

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
    time(`default path (scanner), run ${run}`, () => importRoute(text, { fileName: 'bench.gpx', xml: xmldomParser }).points.length);
  }
  time('xmldom + togeojson', () => importRoute(text, { fileName: 'bench.gpx', xml: xmldomParser, gpxFastPath: false }).points.length);
}

// The test imports syntheticGpx from here; only a direct run times anything.
if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) main();
