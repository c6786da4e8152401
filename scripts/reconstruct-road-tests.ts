/**
 * Writes the reconstructed road-test routes of chapter VII (public/routes/reconstructed-test-drive-{2,3}.json)
 * and the stop signs of test drive 1, from the figures the thesis states (Tables 7.1, 7.2, §7.2.3) and the
 * choices listed in each file's notes. Deterministic: rerunning rewrites the same bytes.
 *
 *   npx tsx scripts/reconstruct-road-tests.ts
 *
 * Geometry: street corners from general knowledge of Cleveland (not a GPS trace), joined by straight
 * pieces cut about 100 m apart; where a street is shared with test drive 1 its points are reused.
 * Elevation: linear between chosen landmark heights, each extreme held flat over 300 m so the default
 * 200 m grade smoothing keeps its height; test drive 2's extra up-and-down (Table 7.2 climbs 1232 ft in a
 * 758 ft range) is a sine ripple whose amplitude is solved so the smoothed climb meets the table.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { gradeFromElevation } from '../src/sim/elevation/gradeFromElevation.ts';
import { profileStats } from '../src/sim/elevation/profileStats.ts';
import { MAX_ANGLE_RAD } from '../src/sim/routes.ts';
import { cumulativeDistance_m } from '../src/sim/routeImport/geodesy.ts';
import { M_PER_FOOT, M_PER_MILE } from '../src/sim/units.ts';

type LatLon = [number, number];
type Point = [number, number, number];
const ROUTES = 'public/routes';

const round = (v: number, digits: number) => Number(v.toFixed(digits));

/** Straight pieces between corners, cut into near-equal steps of at most step_m. */
function densify(corners: LatLon[], step_m = 100): LatLon[] {
  const out: LatLon[] = [corners[0]];
  for (let k = 1; k < corners.length; k++) {
    const [a, b] = [corners[k - 1], corners[k]];
    const d = cumulativeDistance_m([a[0], b[0]], [a[1], b[1]])[1];
    const n = Math.max(1, Math.ceil(d / step_m));
    for (let j = 1; j <= n; j++) out.push([round(a[0] + ((b[0] - a[0]) * j) / n, 7), round(a[1] + ((b[1] - a[1]) * j) / n, 7)]);
  }
  return out;
}

const distances_m = (pts: LatLon[]) => cumulativeDistance_m(pts.map((p) => p[0]), pts.map((p) => p[1]));

/** Heights (ft) linear between landmarks at fractions of the route, each landmark held over plateau_m. */
function landmarkProfile(x_m: Float64Array, landmarks: [number, number][], plateau_m = 300): number[] {
  const L = x_m[x_m.length - 1];
  const knots: [number, number][] = [];
  for (const [f, h] of landmarks) {
    const c = f * L;
    knots.push([Math.max(0, c - plateau_m / 2), h], [Math.min(L, c + plateau_m / 2), h]);
  }
  return Array.from(x_m, (x) => {
    if (x <= knots[0][0]) return knots[0][1];
    for (let k = 1; k < knots.length; k++) {
      if (x <= knots[k][0]) {
        const [x0, h0] = knots[k - 1];
        const [x1, h1] = knots[k];
        return x1 === x0 ? h1 : h0 + ((h1 - h0) * (x - x0)) / (x1 - x0);
      }
    }
    return knots[knots.length - 1][1];
  });
}

const statsFt = (x_m: ArrayLike<number>, h_ft: number[]) => {
  const s = profileStats({ distance_m: x_m, elevation_m: h_ft.map((h) => h * M_PER_FOOT) });
  return { mi: s.distance_m / M_PER_MILE, min: s.min_m / M_PER_FOOT, max: s.max_m / M_PER_FOOT, up: s.climb_m / M_PER_FOOT, down: s.descent_m / M_PER_FOOT };
};

/** The distance (mi) along the route of the point nearest each named corner. */
function stopsAt(pts: LatLon[], corners: [string, LatLon][], x: ArrayLike<number> = distances_m(pts)): { names: string[]; mi: number[] } {
  const found = corners.map(([name, c]) => {
    let best = 0;
    let bestD = Infinity;
    pts.forEach((p, i) => {
      const d = cumulativeDistance_m([p[0], c[0]], [p[1], c[1]])[1];
      if (d < bestD) [best, bestD] = [i, d];
    });
    if (bestD > 150) throw new Error(`stop "${name}" is ${bestD.toFixed(0)} m from the route`);
    return { name, mi: round(x[best] / M_PER_MILE, 3) };
  });
  found.sort((a, b) => a.mi - b.mi);
  return { names: found.map((f) => `${f.name} (${f.mi} mi)`), mi: found.map((f) => f.mi) };
}

/** The project's route-file layout: two-space JSON with one point per line. */
function writeRoute(file: string, obj: Record<string, unknown>): void {
  const { points, ...rest } = obj as { points: Point[] };
  const head = JSON.stringify(rest, null, 2).replace(/\n}$/, '');
  const body = (points as Point[]).map((p) => `    ${JSON.stringify(p)}`).join(',\n');
  writeFileSync(`${ROUTES}/${file}`, `${head},\n  "points": [\n${body}\n  ]\n}\n`);
}

// ---- test drive 1: the existing file gains its stop signs ----------------------------------------------
const td1File = `${ROUTES}/reconstructed-test-drive-1.json`;
const td1 = JSON.parse(readFileSync(td1File, 'utf8'));
const td1Pts: LatLon[] = td1.points.map((p: Point) => [p[0], p[1]]);
/** Signalled or stop-signed corners on test drive 1's streets (general knowledge; a reconstruction). */
const TD1_STOPS: [string, LatLon][] = [
  ['Shaker Blvd at Shaker Square (N Moreland Blvd)', [41.4845, -81.5915]],
  ['Shaker Blvd at E 116th St / Fairhill Rd', [41.489375, -81.60025]],
  ['Fairhill Rd at MLK Jr Dr', [41.4935, -81.6055]],
  ['MLK Jr Dr at Cedar Rd', [41.499, -81.6075]],
  ['MLK Jr Dr at Euclid Ave', [41.503, -81.6072]],
  ['Euclid Ave at Stearns Rd / Cedar Glen Pkwy', [41.5062, -81.6005]],
  ['Cedar Glen Pkwy at Cedar Rd and Fairmount Blvd (top of Cedar Hill)', [41.5035, -81.5925]],
  ['Cedar Rd at Coventry Rd', [41.5012667, -81.5815]],
  ['Cedar Rd at Lee Rd', [41.5010818, -81.5691818]],
  ['Cedar Rd at Taylor Rd', [41.50065, -81.55675]],
  ['Cedar Rd at Warrensville Center Rd', [41.5000714, -81.5388571]],
  ['Warrensville Center Rd at Meadowbrook Blvd', [41.5113636, -81.5365]],
  ['Warrensville Center Rd at Mayfield Rd', [41.52, -81.5365]],
  ['Mayfield Rd at Taylor Rd', [41.51968, -81.55425]],
  ['Mayfield Rd at Lee Rd', [41.5192692, -81.5666154]],
  ['Mayfield Rd at Coventry Rd', [41.5169615, -81.5777692]],
  ['Mayfield Rd at Euclid Heights Blvd / Superior Rd', [41.5153, -81.58315]],
  ['Mayfield Rd at Murray Hill Rd (Little Italy)', [41.50902, -81.5987]],
  ['Mayfield Rd at Euclid Ave', [41.503, -81.6072]],
  ['Euclid Ave at E 100th St', [41.5027, -81.6135]],
];
// MLK at Euclid is passed twice (2.3 mi, 11.5 mi); the nearest-point search finds one, so the second
// pass is its own entry ('Mayfield Rd at Euclid Ave') searched after the route's 8th mile.
function td1Stops() {
  const x = distances_m(td1Pts);
  const late = td1Pts.map((p, i) => (x[i] > 8 * M_PER_MILE ? p : ([0, 0] as LatLon)));
  const early = td1Pts.map((p, i) => (x[i] <= 8 * M_PER_MILE ? p : ([0, 0] as LatLon)));
  const pick = (names: [string, LatLon][], pts: LatLon[]) => stopsAt(pts, names, x);
  const a = pick(TD1_STOPS.slice(0, 13), early);
  const b = pick(TD1_STOPS.slice(13), late);
  return { names: [...a.names, ...b.names], mi: [...a.mi, ...b.mi] };
}
const s1 = td1Stops();
const TD1_STOP_NOTE =
  ` Stop signs (a reconstruction): the thesis says only that there were "many stop signals in urban area" (§7.2.1). Its own figures give the time stood still: 1 h 18 min at a 10.1 mph average over 12 mi leaves 78 − 12/10.1·60 = 6.7 min not moving (the apps' average is over moving time). ${s1.mi.length} stops are placed at signalled or stop-signed corners of the chosen streets (general knowledge, not the ride's record): ${s1.names.join('; ')}. Twenty stops over 12 mi is one every 0.6 mi, an urban rate; with 6.7 min stood still it means about 20 s at each.`;
td1.notes = td1.notes.replace(/ Stop signs \(a reconstruction\):.*$/, '') + TD1_STOP_NOTE;
td1.stops = { distance_unit: 'mi', distance: s1.mi };
{
  const { points, ...rest } = td1;
  writeRoute('reconstructed-test-drive-1.json', { ...rest, points });
}

// ---- test drive 2 (§7.2.2, Table 7.2) -------------------------------------------------------------------
const td1Slice = (from: number, to: number): LatLon[] => td1Pts.slice(from, to + 1);
/** Public Square → Euclid Ave → University Circle → Cedar Hill → Cedar Rd to Lee Rd → Lee Rd north →
 *  Mayfield Rd down through Little Italy → Euclid Ave west to E 55th St → E 55th St north to the lake. */
const td2Corners: LatLon[] = [
  [41.4995, -81.6937], // Public Square
  [41.5008, -81.6855], // Euclid Ave at E 9th St
  [41.5018, -81.672], // Euclid Ave at E 22nd St
  [41.5031, -81.6495], // Euclid Ave at E 55th St
  [41.5036, -81.631], // Euclid Ave at E 79th St
  [41.5027, -81.6135], // Euclid Ave at E 100th St
  [41.503, -81.6072], // Euclid Ave at MLK Jr Dr
];
const td2Pts: LatLon[] = [
  ...densify(td2Corners),
  ...td1Slice(37, 71), // Euclid Ave, Cedar Glen Pkwy and Cedar Rd to Lee Rd, as test drive 1 rides them
  ...densify([[41.5010818, -81.5691818], [41.5192692, -81.5666154]]).slice(1), // Lee Rd north to Mayfield Rd
  ...td1Slice(146, 185), // Mayfield Rd west and down the hill, as test drive 1
  ...densify([[41.503, -81.6072], [41.5027, -81.6135], [41.5036, -81.631], [41.5031, -81.6495], [41.509, -81.6508], [41.5215, -81.6526]]).slice(1),
];
{
  // Lakeside run east along the shore (Lakeshore Blvd towards Gordon Park) makes the route 14.19 mi.
  const x = distances_m(td2Pts);
  const short_m = 14.19 * M_PER_MILE - x[x.length - 1];
  const last = td2Pts[td2Pts.length - 1];
  const end: LatLon = [round(last[0] + (short_m / 1000) * 0.0045, 7), round(last[1] + (short_m / 1000) * 0.0108, 7)];
  const d = cumulativeDistance_m([last[0], end[0]], [last[1], end[1]])[1];
  const scaled: LatLon = [round(last[0] + ((end[0] - last[0]) * short_m) / d, 7), round(last[1] + ((end[1] - last[1]) * short_m) / d, 7)];
  td2Pts.push(...densify([last, scaled]).slice(1));
}
const td2X = distances_m(td2Pts);
/** Landmarks (fraction of the route, ft). Stated: 902 max, 144 min, end 192 ft below the start (1232 − 1424). */
const TD2_LANDMARKS: [number, number][] = [
  [0, 336], // Public Square; start = end + 192
  [0.07, 300], // a dip past E 9th St
  [0.14, 420], // Euclid Ave rolls east: a rise to E 40th St ...
  [0.19, 370], // ... and a dip past E 55th St
  [0.33, 560], // University Circle
  [0.4, 800], // top of Cedar Glen Pkwy
  [0.48, 902], // Cedar Rd at Lee Rd: Table 7.2's maximum
  [0.53, 820], // Lee Rd north, down ...
  [0.58, 780], // ... to Mayfield Rd
  [0.61, 860], // a rise on Mayfield Rd
  [0.74, 520], // foot of the Mayfield hill, Euclid Ave
  [0.82, 680], // Euclid Ave west rolls too
  [0.9, 450], // E 55th St
  [0.985, 144], // the lakeshore: Table 7.2's minimum
];
/** The ripple rides Euclid Ave eastbound only, where the base climbs gently, away from the extremes: [from, to, waves]. */
const TD2_RIPPLES: [number, number, number][] = [
  [0.075, 0.32, 7],
];
function td2Heights(amplitude_ft: number): number[] {
  const base = landmarkProfile(td2X, TD2_LANDMARKS);
  const L = td2X[td2X.length - 1];
  return base.map((h, i) => {
    const x = td2X[i];
    for (const [f0, f1, waves] of TD2_RIPPLES) {
      // whole waves, so the ripple adds no net height
      if (x > f0 * L && x < f1 * L) return h + amplitude_ft * Math.sin((2 * Math.PI * waves * (x - f0 * L)) / ((f1 - f0) * L));
    }
    return h;
  });
}
let lo = 0;
let hi = 200;
for (let k = 0; k < 60; k++) {
  const mid = (lo + hi) / 2;
  if (statsFt(td2X, td2Heights(mid)).up < 1232) lo = mid;
  else hi = mid;
}
const td2Ripple_ft = (lo + hi) / 2;
const td2H = td2Heights(td2Ripple_ft);
const td2Stats = statsFt(td2X, td2H);
const td2MaxGrade_rad = Math.max(
  ...gradeFromElevation({ distance_m: td2X, elevation_m: td2H.map((h) => h * M_PER_FOOT) }, MAX_ANGLE_RAD).grade.angle_rad.map(Math.abs),
);
const s2 = stopsAt(td2Pts, [
  ['Euclid Ave at E 9th St', [41.5008, -81.6855]],
  ['Euclid Ave at E 22nd St', [41.5018, -81.672]],
  ['Euclid Ave at E 40th St', [41.5025, -81.6608]],
  ['Euclid Ave at E 55th St', [41.5031, -81.6495]],
  ['Euclid Ave at E 79th St', [41.5036, -81.631]],
  ['Euclid Ave at E 100th St', [41.5027, -81.6135]],
  ['Euclid Ave at MLK Jr Dr', [41.503, -81.6072]],
  ['Cedar Glen Pkwy at Cedar Rd and Fairmount Blvd', [41.5035, -81.5925]],
  ['Cedar Rd at Coventry Rd', [41.5012667, -81.5815]],
  ['Cedar Rd at Lee Rd', [41.5010818, -81.5691818]],
  ['Lee Rd at Mayfield Rd', [41.5192692, -81.5666154]],
  ['Mayfield Rd at Coventry Rd', [41.5169615, -81.5777692]],
  ['Mayfield Rd at Murray Hill Rd', [41.50902, -81.5987]],
  ['E 55th St at Chester Ave', [41.509, -81.6508]],
  ['E 55th St at St Clair Ave', [41.5215, -81.6526]],
]);
const td2Points: Point[] = td2Pts.map((p, i) => [p[0], p[1], round(td2H[i] * M_PER_FOOT, 2)]);
writeRoute('reconstructed-test-drive-2.json', {
  format: 'ebike-route/1',
  id: 'reconstructed-test-drive-2',
  name: 'Thesis test drive 2, regenerative mode (reconstructed, §7.2.2, Table 7.2)',
  kind: 'points',
  reconstructed: true,
  source:
    'Kalolia (2012), MS thesis, §7.2.2, Table 7.2 (14.19 miles, 2 h 18 min, 8.2 mph average, 16.9 mph maximum, altitude 144–902 ft, total ascent 1232 ft, total descent 1424 ft, 51.5 V → 46 V)',
  licence: 'CC0-1.0: the project\'s own reconstruction; street names and positions are from general knowledge of Cleveland, not a recorded GPS trace',
  notes:
    `Reconstructed: the thesis states only Table 7.2's figures and that regeneration was applied at stop signals from the keypad, that pedalling was sometimes added, and that the bike was put in charging mode downhill; figure 7.11's map is not legible in the text, so the route itself is not given. Stated and kept: 14.19 mi, maximum 902 ft, minimum 144 ft, total ascent 1232 ft, total descent 1424 ft, so the ride ends 192 ft below its start. Note: 144 ft is below Lake Erie (571 ft), the lowest ground in Cleveland, and 758 ft of relief is more than the city has; the app's altitudes are GPS heights, not the ground's, so the absolute heights here are the app's and only their differences (the grades) matter to the model. Chosen geometry: Public Square east along the Euclid Ave bike lane (§7.2) to University Circle, Euclid Ave and Cedar Glen Pkwy up Cedar Hill and Cedar Rd to Lee Rd (test drive 1's points), Lee Rd north to Mayfield Rd, Mayfield Rd west and down through Little Italy (test drive 1's points), Euclid Ave west to E 55th St, E 55th St north to the lake and east along the shore to make up 14.19 mi: ${td2Pts.length} points about 100 m apart, street corners from general knowledge, not a GPS trace. Chosen heights (ft, at fractions of the route): ${TD2_LANDMARKS.map(([f, h]) => `${h} at ${f}`).join(', ')}; each held flat over 300 m, linear between. The landmarks alone climb ${statsFt(td2X, td2Heights(0)).up.toFixed(0)} ft; the rest of Table 7.2's ascent (and as much descent) is a ripple of ${td2Ripple_ft.toFixed(1)} ft amplitude on Euclid Ave (${TD2_RIPPLES.map(([a, b, n]) => `${n} waves between ${a} and ${b} of the route`).join(', ')}), solved so that the profile smoothed with the default 200 m window climbs 1232 ft: its pitches reach ${(100 * Math.tan(td2MaxGrade_rad)).toFixed(1)} % on the smoothed profile; whether that up-and-down was real rolling road or GPS noise the app counted is not known (the calibration's report treats both). Smoothed: ${td2Stats.mi.toFixed(2)} mi, ${td2Stats.min.toFixed(0)}–${td2Stats.max.toFixed(0)} ft, ascent ${td2Stats.up.toFixed(0)} ft, descent ${td2Stats.down.toFixed(0)} ft. Stop signs (a reconstruction, where the test regenerated): ${s2.mi.length} signalled corners, ${s2.names.join('; ')}. No "grade" table: parseRoute derives it from the points (default 200 m window).`,
  stops: { distance_unit: 'mi', distance: s2.mi },
  points: td2Points,
});

// ---- test drive 3 (§7.2.3) ------------------------------------------------------------------------------
/** A loop from Cedar Rd at Lee Rd: flat on the Heights (Cedar Rd east, Warrensville Center Rd north, Mayfield
 *  Rd west: test drive 1's points), down the Mayfield hill, MLK Jr Dr north through Rockefeller Park and back,
 *  then up Cedar Glen Pkwy and Cedar Rd to the start (test drive 1's points). */
const mlkOut = densify([[41.503, -81.6072], [41.5085, -81.6118], [41.5155, -81.6168], [41.52012, -81.62122]]);
const td3Pts: LatLon[] = [
  ...td1Slice(71, 185),
  ...mlkOut.slice(1),
  ...[...mlkOut].reverse().slice(1),
  ...td1Slice(37, 71).slice(1),
];
const td3X = distances_m(td3Pts);
const L3 = td3X[td3X.length - 1];
const frac3 = (i: number) => td3X[i] / L3;
const i3 = {
  warrensville: 96 - 71,
  mayfieldLee: 145 - 71,
  euclid: 185 - 71,
  turn: 185 - 71 + mlkOut.length - 1,
  bottomBack: 185 - 71 + 2 * (mlkOut.length - 1),
  glenTop: 185 - 71 + 2 * (mlkOut.length - 1) + (52 - 37) - 1,
};
/** Heights (ft) at landmarks, from test drive 1's reconstruction where the streets are the same. */
const TD3_LANDMARKS: [number, number][] = [
  [0, 930], // Cedar Rd at Lee Rd, on the Heights
  [frac3(i3.warrensville), 963], // Cedar Rd at Warrensville Center Rd (Table 7.1's maximum)
  [frac3(i3.mayfieldLee), 935], // Mayfield Rd at Lee Rd
  [frac3(i3.euclid), 680], // foot of the Mayfield hill (test drive 1: 680 ft)
  [frac3(i3.turn), 620], // MLK Jr Dr at the north end of Rockefeller Park
  [frac3(i3.bottomBack), 680],
  [frac3(i3.glenTop), 880], // top of Cedar Glen Pkwy
  [1, 930],
];
const td3H = landmarkProfile(td3X, TD3_LANDMARKS, 200);
const td3Stats = statsFt(td3X, td3H);
const td3Points: Point[] = td3Pts.map((p, i) => [p[0], p[1], round(td3H[i] * M_PER_FOOT, 2)]);
writeRoute('reconstructed-test-drive-3.json', {
  format: 'ebike-route/1',
  id: 'reconstructed-test-drive-3',
  name: 'Thesis test drive 3, manual charging mode (reconstructed, §7.2.3)',
  kind: 'points',
  reconstructed: true,
  source:
    'Kalolia (2012), MS thesis, §7.2.3 (charging mode, pedalling only, 36.5 V → 50 V over 12 miles, about 10 mph average and 18 mph maximum on the "initial flat drive surface and downhill slope", uphill sections too slow to charge)',
  licence: 'CC0-1.0: the project\'s own reconstruction; street names and positions are from general knowledge of Cleveland, not a recorded GPS trace',
  notes:
    `Reconstructed: the thesis states the distance (12 mi), the start and end voltages (36.5 V, 50 V), about 10 mph average and 18 mph maximum, and the order of the terrain: an initial flat, a downhill slope, and uphill sections where the bike was too slow to charge. No altitudes are stated and figure 7.12 is not legible in the text, so every height here is chosen. Chosen: a loop (no net climb, as the thesis gives no ascent or descent) from Cedar Rd at Lee Rd: flat on the Heights (Cedar Rd east, Warrensville Center Rd north, Mayfield Rd west, test drive 1's points), down the Mayfield hill through Little Italy, flat-ish on MLK Jr Dr north through Rockefeller Park and back, then up Cedar Glen Pkwy and Cedar Rd to the start (test drive 1's points, in its direction): ${td3Pts.length} points about 100 m apart, street corners from general knowledge, not a GPS trace. Heights (ft) taken from test drive 1's reconstruction where the streets are the same: ${TD3_LANDMARKS.map(([f, h]) => `${h} at ${f.toFixed(3)}`).join(', ')} (fractions of the route), linear between, each held flat over 200 m. Smoothed: ${td3Stats.mi.toFixed(2)} mi, ${td3Stats.min.toFixed(0)}–${td3Stats.max.toFixed(0)} ft, ascent ${td3Stats.up.toFixed(0)} ft, descent ${td3Stats.down.toFixed(0)} ft. No stops: the text mentions none for this ride. No "grade" table: parseRoute derives it from the points (default 200 m window).`,
  points: td3Points,
});

console.log(
  JSON.stringify(
    { td1_stops: s1.mi.length, td2: { ...td2Stats, ripple_ft: td2Ripple_ft, stops: s2.mi.length, points: td2Pts.length }, td3: { ...td3Stats, points: td3Pts.length } },
    null,
    1,
  ),
);
