/**
 * A route drawn on the map with three clicks, at 1400×900 and 390×844: the elevations
 * it asks for lie along both legs at the documented spacing (30 m, on the great
 * circle), in requests of at most 100 points; the answers come from recorded
 * responses (tests/fixtures/elevation/drawn-route-terrain.json, through page.route:
 * nothing leaves the machine), and the fixture's hill between two clicks is in the
 * profile. Offline, the route is flat and one plain sentence says so. An elevation
 * edit lands at the handle that was dragged, in the page's units.
 *
 * Where to click: the map's tiles name their own z/x/y, so a tile's place on the
 * screen fixes the Web Mercator mapping from latitude and longitude to pixels.
 */
import { readFileSync } from 'node:fs';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { browserTestsEnabled, startBrowserHarness, type BrowserHarness } from './harness.ts';

interface Terrain {
  lattice: { lat: { from: number; to: number; step: number }; lon: { from: number; to: number; step: number } };
  hill: { lat: number; lon: number; height_m: number; sigma_m: number };
  responses: { request: { url: string }; status: number; body: { elevation: number[] } }[];
}
const terrain: Terrain = JSON.parse(readFileSync(new URL('../fixtures/elevation/drawn-route-terrain.json', import.meta.url), 'utf8'));

/** The recorded lattice, and bilinear interpolation between its nodes. */
const lattice = new Map<string, number>();
for (const r of terrain.responses) {
  const q = new URL(r.request.url).searchParams;
  const lat = q.get('latitude')!.split(',');
  const lon = q.get('longitude')!.split(',');
  lat.forEach((la, k) => lattice.set(`${Number(la)},${Number(lon[k])}`, r.body.elevation[k]));
}
function recordedHeight(lat: number, lon: number): number {
  const { lat: A, lon: O } = terrain.lattice;
  const i = Math.min(Math.floor((lat - A.from) / A.step), Math.round((A.to - A.from) / A.step) - 1);
  const j = Math.min(Math.floor((lon - O.from) / O.step), Math.round((O.to - O.from) / O.step) - 1);
  if (i < 0 || j < 0) throw new Error(`${lat}, ${lon} is outside the recorded lattice`);
  const node = (di: number, dj: number) => {
    const h = lattice.get(`${Number((A.from + (i + di) * A.step).toFixed(4))},${Number((O.from + (j + dj) * O.step).toFixed(4))}`);
    if (h === undefined) throw new Error(`no recorded node near ${lat}, ${lon}`);
    return h;
  };
  const t = (lat - (A.from + i * A.step)) / A.step;
  const u = (lon - (O.from + j * O.step)) / O.step;
  return (1 - t) * ((1 - u) * node(0, 0) + u * node(0, 1)) + t * ((1 - u) * node(1, 0) + u * node(1, 1));
}

/** y at x, linear between the points of an ascending x. */
function interpolate(xs: number[], ys: number[], x: number): number {
  let k = 1;
  while (k < xs.length - 1 && xs[k] < x) k++;
  const t = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
  return ys[k - 1] + Math.min(1, Math.max(0, t)) * (ys[k] - ys[k - 1]);
}

const R = 6_371_008.8;
const RAD = Math.PI / 180;
type LL = { lat: number; lon: number };
const dist_m = (a: LL, b: LL) => {
  const s1 = Math.sin(((b.lat - a.lat) * RAD) / 2);
  const s2 = Math.sin(((b.lon - a.lon) * RAD) / 2);
  return 2 * R * Math.asin(Math.sqrt(s1 * s1 + Math.cos(a.lat * RAD) * Math.cos(b.lat * RAD) * s2 * s2));
};
const unit = (p: LL) => [Math.cos(p.lat * RAD) * Math.cos(p.lon * RAD), Math.cos(p.lat * RAD) * Math.sin(p.lon * RAD), Math.sin(p.lat * RAD)];
/** Distance of p from the great circle through a and b: R·asin(|p · n̂|), n = a × b. */
function crossTrack_m(p: LL, a: LL, b: LL): number {
  const [u, v, w] = [unit(a), unit(b), unit(p)];
  const n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
  const len = Math.hypot(n[0], n[1], n[2]);
  return R * Math.asin(Math.abs((n[0] * w[0] + n[1] * w[1] + n[2] * w[2]) / len));
}

/** The three clicks: the hill sits halfway along the first leg. */
const CLICKS: LL[] = [
  { lat: 41.465, lon: -81.69 },
  { lat: 41.5, lon: -81.6 },
  { lat: 41.46, lon: -81.56 },
];
const SPACING_M = 30;
/** Coordinates go out rounded to 4 decimals: up to 5.6 m north–south, 4.2 m east–west. */
const ROUNDING_M = 7;

/** Screen position of a place, from a map tile's z/x/y and where it is drawn (Web Mercator). */
async function screenOf(page: Page, places: LL[]): Promise<{ x: number; y: number }[]> {
  const tile = await page.evaluate(() => {
    for (const img of document.querySelectorAll<HTMLImageElement>('#map img.leaflet-tile')) {
      const m = /\/(\d+)\/(\d+)\/(\d+)\.png/.exec(img.src);
      const r = img.getBoundingClientRect();
      if (m && r.width > 0) return { z: +m[1], x: +m[2], y: +m[3], left: r.left, top: r.top, size: r.width };
    }
    return undefined;
  });
  if (!tile) throw new Error('no map tile on the page to place the clicks by');
  const world = 256 * 2 ** tile.z * (tile.size / 256);
  return places.map((p) => {
    const phi = p.lat * RAD;
    const wx = (world * (p.lon + 180)) / 360;
    const wy = (world * (1 - Math.log(Math.tan(phi) + 1 / Math.cos(phi)) / Math.PI)) / 2;
    return { x: tile.left + wx - tile.x * tile.size, y: tile.top + wy - tile.y * tile.size };
  });
}

async function draw(page: Page, clicks: LL[]): Promise<void> {
  await page.getByTestId('map').scrollIntoViewIfNeeded();
  const at = await screenOf(page, clicks);
  await page.locator('.leaflet-pm-icon-polyline').locator('xpath=..').click();
  // Geoman finishes a line on a second click on its last vertex.
  for (const p of [...at, at[at.length - 1]]) {
    await page.mouse.move(p.x, p.y, { steps: 3 });
    await page.mouse.down();
    await page.mouse.up();
  }
}

interface PlotState {
  x: number[];
  y: number[];
  handles: { x: number[]; y: number[]; visible: boolean };
  yRange: [number, number];
  yLabel: string;
}
const plotState = (page: Page): Promise<PlotState> =>
  page.evaluate(() => {
    const el = document.getElementById('plot-elevation') as unknown as {
      data: { x: number[]; y: number[]; visible?: boolean }[];
      _fullLayout: { yaxis: { range: [number, number]; title: { text: string } } };
    };
    const [line, , handles] = el.data;
    return { x: [...line.x], y: [...line.y], handles: { x: [...handles.x], y: [...handles.y], visible: handles.visible !== false }, yRange: [...el._fullLayout.yaxis.range] as [number, number], yLabel: el._fullLayout.yaxis.title.text };
  });

describe.runIf(browserTestsEnabled)('a route drawn on the map', () => {
  let harness: BrowserHarness;
  beforeAll(async () => {
    harness = await startBrowserHarness();
  });
  afterAll(async () => {
    await harness?.close();
  });

  for (const viewport of [{ width: 1400, height: 900 }, { width: 390, height: 844 }]) {
    it(`at ${viewport.width}×${viewport.height}: asks for elevations every 30 m along both legs, shows the recorded hill, and an edit lands at its handle`, async () => {
      const context = await harness.browser.newContext({ viewport });
      const { page, errors } = await harness.openPage({ context });
      const asked: { lat: number; lon: number }[][] = [];
      // Registered after the harness's refuse-everything route, so tried first.
      await page.route('https://api.open-meteo.com/v1/elevation?*', async (route) => {
        const q = new URL(route.request().url()).searchParams;
        const lat = q.get('latitude')!.split(',').map(Number);
        const lon = q.get('longitude')!.split(',').map(Number);
        asked.push(lat.map((la, k) => ({ lat: la, lon: lon[k] })));
        await route.fulfill({ status: 200, contentType: 'application/json', body: JSON.stringify({ elevation: lat.map((la, k) => recordedHeight(la, lon[k])) }) });
      });
      await draw(page, CLICKS);
      await expect.poll(() => page.locator('#route-info').innerText(), { timeout: 30_000 }).toContain('Elevations from Open-Meteo');
      await page.getByText('Ready').first().waitFor({ timeout: 30_000 });

      // Requests: at most 100 points each; together, the samples in order along the line.
      expect(asked.length).toBeGreaterThan(1);
      for (const batch of asked) expect(batch.length).toBeLessThanOrEqual(100);
      const pts = asked.flat();
      const first = pts[0];
      const last = pts[pts.length - 1];
      // The corner: the sample farthest from the great circle through the two ends.
      let corner = 1;
      pts.forEach((p, k) => {
        if (k > 0 && k < pts.length - 1 && crossTrack_m(p, first, last) > crossTrack_m(pts[corner], first, last)) corner = k;
      });
      // The vertices are where the clicks were (a pixel at zoom 11 is ~60 m).
      [first, pts[corner], last].forEach((v, k) => expect(dist_m(v, CLICKS[k])).toBeLessThan(150));
      const legs = [pts.slice(0, corner + 1), pts.slice(corner)];
      for (const leg of legs) {
        const a = leg[0];
        const b = leg[leg.length - 1];
        const d = dist_m(a, b);
        // ⌈d/30⌉ equal pieces of d/⌈d/30⌉ ≤ 30 m (d measured between rounded ends: ±1 piece).
        expect(Math.abs(leg.length - 1 - Math.ceil(d / SPACING_M))).toBeLessThanOrEqual(1);
        const piece = d / (leg.length - 1);
        expect(piece).toBeLessThanOrEqual(SPACING_M + (2 * ROUNDING_M) / (leg.length - 1));
        for (let k = 1; k < leg.length; k++) {
          expect(Math.abs(dist_m(leg[k - 1], leg[k]) - piece)).toBeLessThan(2 * ROUNDING_M);
          expect(Math.abs(dist_m(a, leg[k]) - k * piece)).toBeLessThan(2 * ROUNDING_M);
          expect(crossTrack_m(leg[k], a, b)).toBeLessThan(2 * ROUNDING_M); // both the point and the ends are rounded
        }
      }
      const info = await page.locator('#route-info').innerText();
      expect(info.match(/Elevations from Open-Meteo/g)).toHaveLength(1);
      expect(info).toContain(`every 30 m along the route: ${pts.length} points`);

      // The profile: the hill of the recording, between the first and second clicks.
      const plot = await plotState(page);
      expect(plot.yLabel).toBe('elevation (ft)');
      const toFt = (m: number) => m / 0.3048;
      const hill = { lat: terrain.hill.lat, lon: terrain.hill.lon };
      const hillAt_mi = (dist_m(first, hill) * (1 + 0)) / 1609.344;
      const cornerAt_mi = dist_m(first, pts[corner]) / 1609.344;
      const top = plot.y.indexOf(Math.max(...plot.y));
      expect(plot.x[top]).toBeGreaterThan(0.2 * cornerAt_mi);
      expect(plot.x[top]).toBeLessThan(0.8 * cornerAt_mi);
      expect(Math.abs(plot.x[top] - hillAt_mi)).toBeLessThan(0.15);
      // The recorded top, less what the 200 m grade smoothing takes off a σ = 400 m hill (~5 %).
      const recordedTop_ft = toFt(recordedHeight(hill.lat, hill.lon));
      expect(plot.y[top]).toBeGreaterThan(recordedTop_ft - toFt(0.1 * terrain.hill.height_m));
      expect(plot.y[top]).toBeLessThan(recordedTop_ft + 3);
      // At the clicks the profile is the ground the recording gives there.
      expect(Math.abs(plot.y[0] - toFt(recordedHeight(first.lat, first.lon)))).toBeLessThan(8);
      expect(Math.abs(plot.y[plot.y.length - 1] - toFt(recordedHeight(last.lat, last.lon)))).toBeLessThan(8);

      // Edit: drag the handle nearest the middle of the second leg up by 60 px.
      await page.getByTestId('profile-edit').check();
      await expect.poll(async () => (await plotState(page)).handles.visible).toBe(true);
      const before = await plotState(page);
      // The pointer works in the viewport: on a phone the plot must be scrolled to first.
      await page.getByTestId('plot-elevation').scrollIntoViewIfNeeded();
      const wanted_mi = (cornerAt_mi + plot.x[plot.x.length - 1]) / 2;
      let j = 0;
      before.handles.x.forEach((x, k) => (Math.abs(x - wanted_mi) < Math.abs(before.handles.x[j] - wanted_mi) ? (j = k) : 0));
      const grab = await page.evaluate((j) => {
        const el = document.getElementById('plot-elevation') as unknown as HTMLElement & {
          data: { x: number[]; y: number[] }[];
          _fullLayout: { xaxis: { l2p(v: number): number }; yaxis: { l2p(v: number): number; p2l(px: number): number }; _size: { l: number; t: number } };
        };
        const L = el._fullLayout;
        const box = el.querySelector('svg.main-svg')!.getBoundingClientRect();
        const px = L.xaxis.l2p(el.data[2].x[j]);
        const py = L.yaxis.l2p(el.data[2].y[j]);
        return { x: box.left + L._size.l + px, y: box.top + L._size.t + py, target: L.yaxis.p2l(py - 60) };
      }, j);
      await page.mouse.move(grab.x, grab.y, { steps: 2 });
      await page.mouse.down();
      await page.mouse.move(grab.x, grab.y - 60, { steps: 5 });
      await page.mouse.up();
      // Generous: the edit is two route jobs, and eight sessions share two cores.
      await expect.poll(() => page.locator('#route-info').innerText(), { timeout: 60_000 }).toMatch(/Elevation edited by hand at \d+\.\d\d mi\./);
      await expect.poll(async () => Math.max(...(await plotState(page)).y.slice(Math.floor(plot.y.length / 2))), { timeout: 30_000 }).toBeGreaterThan(Math.max(...plot.y.slice(Math.floor(plot.y.length / 2))) + 1);
      const after = await plotState(page);
      expect((await page.locator('#route-info').innerText())).toContain(`at ${before.handles.x[j].toFixed(2)} mi`);
      // Where the profile rose most is the handle's distance, and it rose to where the pointer let go.
      // The grade table's rows move with the edit: compare the two profiles at the new one's distances.
      const rise = after.x.map((x, k) => after.y[k] - interpolate(before.x, before.y, x));
      const most = rise.indexOf(Math.max(...rise));
      expect(Math.abs(after.x[most] - before.handles.x[j])).toBeLessThan(0.05);
      const lift = grab.target - before.handles.y[j];
      expect(lift).toBeGreaterThan(10);
      // The smoothing's rounding of the peak is made up for (dragElevation.ts): the profile passes through the pointer.
      expect(Math.abs(after.y[most] - grab.target)).toBeLessThan(0.02 * lift + 1);
      expect(errors).toEqual([]);
      await context.close();
    });

    it(`at ${viewport.width}×${viewport.height}: offline, the drawn route is flat and one plain sentence says so`, async () => {
      const context = await harness.browser.newContext({ viewport });
      const { page, errors } = await harness.openPage({ context });
      await draw(page, CLICKS);
      await expect.poll(() => page.locator('#route-info').innerText(), { timeout: 30_000 }).toContain('Drawn route');
      await page.getByText('Ready').first().waitFor({ timeout: 30_000 });
      const info = await page.locator('#route-info').innerText();
      expect(info.match(/elevation/gi)).toHaveLength(2); // "No elevations: the elevation service …", nothing else
      expect(info).toContain('No elevations: the elevation service could not be reached (no internet connection?), so this route is flat for now. Draw it again when online, or edit the profile by hand.');
      expect(info).not.toMatch(/API|fallback|needs elevation|Failed to fetch/);
      const plot = await plotState(page);
      expect(new Set(plot.y).size).toBe(1);
      // A flat route's axis still spans 150 ft, room for a real hill.
      expect(plot.yRange[1] - plot.yRange[0]).toBeGreaterThanOrEqual(150);
      expect(await page.getByTestId('route-select').inputValue()).toBe('custom');
      expect(errors).toEqual([]);
      await context.close();
    });
  }
});
