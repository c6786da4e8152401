/**
 * How the cost of a route grows (issue 11): the whole route job the page's Worker runs
 * (src/sim/worker/routeJob.ts: import, grade, merging, profile, thinning) on corpus
 * files (tests/corpus/generators.ts), in two sweeps:
 *   - length 1 km → 20 000 km at 10 000 points (the grade grid grows to its cap);
 *   - points 10 → 1 000 000 over 1 000 km (the import grows).
 * Prints CPU time per stage, µs per point and µs per grade-grid node, and one JSON
 * line. Linear means µs per point (or per node) flat across a sweep. Target: no file
 * over 2 s. Not a test: nothing fails. Run: npx tsx bench/routeScaling.ts
 */
import { flatElevation } from '../src/sim/elevation/applyElevations.ts';
import { gridFor } from '../src/sim/elevation/gradeFromElevation.ts';
import { gradeProfile } from '../src/sim/gradeProfile.ts';
import { routeGradeTable } from '../src/sim/routeImport/gradeTable.ts';
import { importRoute } from '../src/sim/routeImport/importRoute.ts';
import { thinRoute } from '../src/sim/routeImport/thinRoute.ts';
import { xmldomParser } from '../src/sim/routeImport/xmldomParser.ts';
import { corpusText, type CorpusSpec } from '../tests/corpus/generators.ts';

const cpuMs = (f: () => void): number => {
  const c0 = process.cpuUsage();
  f();
  const c = process.cpuUsage(c0);
  return (c.user + c.system) / 1000;
};

interface Row {
  sweep: string;
  points: number;
  length_km: number;
  nodes: number;
  rows: number;
  import_ms: number;
  grade_ms: number;
  profile_ms: number;
  total_ms: number;
  us_per_point: number;
  us_per_node: number;
}

function measure(sweep: string, spec: CorpusSpec): Row {
  const text = corpusText(spec);
  // Best of three below 100 000 points: the minimum is the least disturbed run on a shared machine.
  const reps = spec.points >= 100_000 ? 1 : 3;
  let best: Row | undefined;
  for (let r = 0; r < reps; r++) {
    let route!: ReturnType<typeof importRoute>;
    let grade!: ReturnType<typeof routeGradeTable>['grade'];
    const import_ms = cpuMs(() => {
      route = importRoute(text, { fileName: 'bench.gpx', xml: xmldomParser });
      if (route.needsElevation) route = flatElevation(route);
    });
    const grade_ms = cpuMs(() => (grade = routeGradeTable(route).grade));
    const profile_ms = cpuMs(() => {
      gradeProfile(grade, route.points[route.points.length - 1].distance_m);
      thinRoute(route);
    });
    const total_ms = import_ms + grade_ms + profile_ms;
    const nodes = Math.ceil(spec.length_m / gridFor(spec.length_m).step_m) + 1;
    const row = {
      sweep, points: spec.points, length_km: spec.length_m / 1000, nodes, rows: grade.distance_m.length,
      import_ms, grade_ms, profile_ms, total_ms, us_per_point: (1000 * total_ms) / spec.points, us_per_node: (1000 * (grade_ms + profile_ms)) / nodes,
    };
    if (!best || row.total_ms < best.total_ms) best = row;
  }
  return best!;
}

const rows: Row[] = [];
// Warm-up: V8 optimizes the hot loops on a mid-size file first.
measure('warm-up', { name: 'warm-up', points: 20_000, length_m: 100_000 });
for (const km of [1, 10, 100, 1000, 2000, 5000, 20_000]) rows.push(measure('length', { name: `${km} km`, points: 10_000, length_m: km * 1000 }));
for (const points of [10, 100, 1000, 10_000, 100_000, 1_000_000]) rows.push(measure('points', { name: `${points} points`, points, length_m: 1_000_000 }));

const f = (v: number, d = 0) => v.toFixed(d).padStart(9);
console.log('route job cost (CPU ms; import = parse + buildRoute, grade = resample + smooth + merge, profile = profile + thinning)');
console.log('sweep    points  length_km    nodes     rows   import    grade  profile    total  µs/point  µs/node');
for (const r of rows) {
  console.log(
    `${r.sweep.padEnd(6)}${f(r.points)}${f(r.length_km)}${f(r.nodes)}${f(r.rows)}${f(r.import_ms, 1)}${f(r.grade_ms, 1)}${f(r.profile_ms, 1)}${f(r.total_ms, 1)}${f(r.us_per_point, 3)}${f(r.us_per_node, 3)}`,
  );
}
const slowest = Math.max(...rows.map((r) => r.total_ms));
console.log(`slowest file: ${slowest.toFixed(0)} ms CPU (target ≤ 2000 ms)`);
console.log(JSON.stringify({ routeScaling: rows.map((r) => ({ sweep: r.sweep, points: r.points, length_km: r.length_km, rows: r.rows, total_ms: Number(r.total_ms.toFixed(1)), us_per_point: Number(r.us_per_point.toFixed(3)) })) }));
