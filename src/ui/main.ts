/**
 * The dashboard: wires the controls, the map, the profile and the live charts to
 * the ride Worker (src/sim/worker). Views only observe: every number comes from
 * the plant through snapshots.
 */
import './style.css';
import { DRIVE_MODES, outputId, type Settings } from '../sim/plant.ts';
import { LIBRARY_ROUTES } from '../sim/routeLibrary.ts';
import { summarizeOutputs, type RunSummary } from '../sim/run.ts';
import { importRoute } from '../sim/routeImport/importRoute.ts';
import { browserXmlParser } from '../sim/routeImport/xmlParser.ts';
import { SimClient } from '../sim/worker/simClient.ts';
import { routeToGeoJson, routeToGpx } from '../sim/routeImport/exportRoute.ts';
import { SERIES_COLUMNS } from '../sim/plantLayout.generated.ts';
import { seriesToCsv } from '../sim/seriesCsv.ts';
import { dragElevation } from '../sim/elevation/dragElevation.ts';
import type { SnapshotEvent, StatusEvent } from '../sim/schedulerProtocol.ts';
import { controls, readNumber, setStatus, writeControls } from './controlsForm.ts';
import { DEFAULT_STATE, encodeShare, loadState, saveState, type DashboardState } from './dashboardState.ts';
import { LiveCharts, type Sample } from './liveCharts.ts';
import { MapView } from './mapView.ts';
import { ProfileView } from './profileView.ts';
import { renderCompare, renderSummary } from './summaryView.ts';
import { UNITS } from './unitSystem.ts';
import { geoRoad, geoToStored, libraryRoad, storedToGeo, withElevation, type RideRoad } from './routeSource.ts';
import { publishSnapshot, publishStatus } from './snapshotBus.ts';
// panel imports: one line per panel (board, bond graph)
import { mountBoardPanel } from './board/boardPanel.ts';
import { mountBondGraphPanel } from './bondgraph/panel.ts';

const GRAVITY_MPS2 = 9.81;
const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

let state: DashboardState = loadState(location.hash);
let road: RideRoad | undefined;
/** road.geometry's distances, once per route: hover handlers search them on every pointer move. */
let geometryDistance_m = new Float64Array(0);
let integrator: 'fixed' | 'adaptive' = 'fixed';
let latest: RunSummary | undefined;
let kept: { summary: RunSummary; label: string } | undefined;
let lastSummaryPaint_ms = 0;

for (const r of LIBRARY_ROUTES) controls.route.add(new Option(r.label, r.id));
controls.route.add(new Option('Custom (drawn or imported)', 'custom'));
writeControls(state);

const units = () => UNITS[state.units];
const charts = new LiveCharts($('plot-live'));
const map = new MapView($('map'), $('map-note'), {
  onHover: (k) => profile.highlight(k < 0 || !road ? -1 : nearestByDistance(road.profile.distance_m, road.geometry[k].distance_m)),
  onRouteChanged: (points) => void useCustom(storedToGeo({ name: 'Drawn route', points: points.map((p) => [p.lat_deg, p.lon_deg, null]) }, 'drawn on the map'), []),
}, new URLSearchParams(location.search).get('tiles') ?? undefined);
const profile = new ProfileView($('plot-elevation'), units(), (k) => {
  if (!road || k < 0 || road.geometry.length === 0) return map.showHighlight(-1);
  map.showHighlight(nearestByDistance(geometryDistance_m, road.profile.distance_m[k]));
});

const client = new SimClient({ onSnapshot, onStatus, onError: (e) => setStatus(`${e.field ? `${e.field}: ` : ''}${e.message}`, true) });

function nearestByDistance(sorted: ArrayLike<number>, x: number): number {
  let lo = 0, hi = sorted.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (sorted[mid] <= x) lo = mid;
    else hi = mid;
  }
  return Math.abs(sorted[hi] - x) < Math.abs(sorted[lo] - x) ? hi : lo;
}

/** The plant settings the dashboard controls; the stop rules follow the mode, as in chapter V. */
function plantSettings(s: DashboardState): Settings {
  const charging = s.drive_mode === 2;
  return {
    drive_mode: s.drive_mode,
    rider_weight_n: s.rider_mass_kg * GRAVITY_MPS2,
    gear_ratio: s.gear_ratio,
    pedal_torque_nm: s.pedal_torque_nm,
    start_voltage_v: s.start_voltage_v,
    model_variant: s.model_variant,
    stop_below_on: charging ? 0 : 1,
    stop_below_v: 40,
    stop_above_on: charging ? 1 : 0,
    stop_above_v: 50,
    max_distance_m: road?.length_m ?? 1e9,
  };
}

function remember(): void {
  saveState(state);
}

async function showRoad(next: RideRoad): Promise<void> {
  road = next;
  geometryDistance_m = Float64Array.from(next.geometry, (g) => g.distance_m);
  controls.routeInfo.textContent = [next.name, ...next.notes].join(' · ');
  map.setRoute(next.geometry);
  await profile.show(next.profile, units());
  await loadRide();
}

async function loadRide(): Promise<void> {
  if (!road) return;
  await charts.reset(units(), state.xAxis);
  latest = undefined;
  renderSummary($('summary'), undefined, units());
  try {
    await client.load(plantSettings(state), road.grade);
    await client.setWarp(state.warp);
    setStatus(`Ready: ${road.name}. Press Play, or To the end.`);
  } catch (e) {
    setStatus((e as Error).message, true);
  }
}

async function selectRoute(): Promise<void> {
  try {
    if (state.routeId === 'custom' && state.custom) {
      await useCustom(storedToGeo(state.custom, 'saved custom route'), []);
    } else {
      setStatus('Loading the route…');
      await showRoad(await libraryRoad(state.routeId));
    }
  } catch (e) {
    setStatus(`The route could not be loaded: ${(e as Error).message}`, true);
  }
}

async function useCustom(route: Parameters<typeof geoRoad>[0], notes: string[]): Promise<void> {
  const filled = await withElevation(route, (t) => setStatus(t));
  const next = geoRoad(filled.route, [...notes, ...filled.notes], state.grade_window_m);
  state = { ...state, routeId: 'custom', custom: geoToStored(filled.route) };
  controls.route.value = 'custom';
  remember();
  await showRoad(next);
}

async function importFile(file: File): Promise<void> {
  setStatus(`Importing ${file.name}…`);
  const t0 = performance.now();
  try {
    const text = await file.text();
    const route = importRoute(text, { fileName: file.name, xml: browserXmlParser() });
    await useCustom(route, [`Imported from ${file.name}.`]);
    // Read by npm run bench:ui: file chosen → route, profile and plant ready.
    controls.routeInfo.dataset.importMs = String(performance.now() - t0);
  } catch (e) {
    // The current route stays as it was.
    setStatus((e as Error).message, true);
  }
}

function samplesOf(snap: SnapshotEvent): Sample[] {
  const n = snap.columns.length;
  const c = (name: string) => snap.columns.indexOf(name as never);
  const [ct, cx, cv, cr, cu, ci] = ['time_s', 'distance_m', 'speed_mps', 'pedal_rpm', 'voltage_v', 'current_a'].map(c);
  const out: Sample[] = [];
  for (let r = 0; r < snap.rows; r++) {
    const row = snap.data.subarray(r * n, (r + 1) * n);
    out.push({ time_s: row[ct], distance_m: row[cx], speed_mps: row[cv], pedal_rpm: row[cr], voltage_v: row[cu], current_a: row[ci] });
  }
  return out;
}

function showReadouts(o: Float64Array): void {
  const u = units();
  const get = (name: Parameters<typeof outputId>[0]) => o[outputId(name)];
  $('readout-speed').textContent = `${u.speed(get('speed_mps')).toFixed(2)} ${u.speedLabel}`;
  $('readout-rpm').textContent = `${get('pedal_rpm').toFixed(0)} rpm`;
  $('readout-voltage').textContent = `${get('voltage_v').toFixed(2)} V`;
  $('readout-current').textContent = `${get('current_a').toFixed(3)} A`;
  $('readout-distance').textContent = `${u.distance(get('distance_m')).toFixed(3)} ${u.distanceLabel}`;
  $('readout-time').textContent = `${(get('time_s') / 60).toFixed(1)} min`;
}

/** Where along the route's geometry the bike is, by distance; undefined without geometry. */
function bikeAt(x_m: number): { lat_deg: number; lon_deg: number } | undefined {
  const g = road?.geometry;
  if (!g || g.length < 2) return undefined;
  let lo = 0, hi = g.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (g[mid].distance_m <= x_m) lo = mid;
    else hi = mid;
  }
  const a = g[lo], b = g[hi];
  const t = b.distance_m > a.distance_m ? Math.min(1, Math.max(0, (x_m - a.distance_m) / (b.distance_m - a.distance_m))) : 0;
  return { lat_deg: a.lat_deg + t * (b.lat_deg - a.lat_deg), lon_deg: a.lon_deg + t * (b.lon_deg - a.lon_deg) };
}

/*
 * Charts and the profile marker redraw at most CHART_HZ times a second with at most
 * CHART_ROWS_PER_FLUSH new rows: Plotly redraws a whole trace per update, so a
 * frame-rate stream of every row would cost more each second of a long ride.
 * The readouts and the bike marker follow every frame.
 */
const CHART_HZ = 8;
const CHART_ROWS_PER_FLUSH = 12;
let pending: Sample[] = [];
/** The ride so far for the CSV export: a row per simulated second at most. */
let rideRows: number[][] = [];
const CSV_ROW_INTERVAL_S = 1;
let lastFlush_ms = 0;
let chartQueue: Promise<void> = Promise.resolve();

function flushCharts(x_m: number, force: boolean, thin: boolean): void {
  const now = performance.now();
  if (!force && now - lastFlush_ms < 1000 / CHART_HZ) return;
  lastFlush_ms = now;
  const rows = pending;
  pending = [];
  const step = thin ? Math.max(1, Math.ceil(rows.length / CHART_ROWS_PER_FLUSH)) : 1;
  const thinned = rows.filter((_, k) => k % step === step - 1 || k === rows.length - 1);
  chartQueue = chartQueue.then(() => charts.append(thinned)).then(() => profile.showPosition(x_m));
}

function onSnapshot(snap: SnapshotEvent): void {
  integrator = snap.integrator;
  const samples = samplesOf(snap);
  const x = snap.outputs[outputId('distance_m')];
  latest = summarizeOutputs(snap.outputs, state.model_variant, integrator);
  const ended = latest.stop_reason !== 'running';
  if (snap.restart) {
    pending = [];
    rideRows = [];
    chartQueue = chartQueue.then(() => charts.reset(units(), state.xAxis));
  }
  pending.push(...samples);
  for (let r = 0; r < snap.rows; r++) {
    const row = Array.from(snap.data.subarray(r * snap.columns.length, (r + 1) * snap.columns.length));
    const last = rideRows[rideRows.length - 1];
    if (!last || row[0] >= last[0] + CSV_ROW_INTERVAL_S || (ended && r === snap.rows - 1)) rideRows.push(row);
  }
  // A "to the end" run arrives in one snapshot, already thinned by the scheduler.
  const whole = snap.integrator === 'adaptive';
  flushCharts(x, snap.restart || ended || whole, !whole);
  showReadouts(snap.outputs);
  map.showBike(bikeAt(x));
  publishSnapshot(snap);
  const now = performance.now();
  if (now - lastSummaryPaint_ms > 250 || ended) {
    lastSummaryPaint_ms = now;
    renderSummary($('summary'), latest, units());
    renderCompare($('compare'), kept?.summary, latest, units(), kept?.label ?? '', 'this run');
  }
}

function onStatus(s: StatusEvent): void {
  controls.run.disabled = s.playing || s.plantStatus !== 'running' && s.plantStatus !== 'stalled';
  controls.pause.disabled = !s.playing;
  if (s.plantStatus !== 'running') setStatus(`Ride ended: ${s.plantStatus} after ${(s.time_s / 60).toFixed(1)} min.`);
  else if (s.playing) setStatus(`Riding at ${s.warp}× …`);
  else if (s.time_s > 0) setStatus(`Paused at ${(s.time_s / 60).toFixed(1)} min.`);
  if (latest) renderSummary($('summary'), latest, units());
  publishStatus(s);
}

/** A mid-ride input: validated here for the message, by the plant for the truth. */
function onInput(): void {
  const fields: [HTMLInputElement, string, keyof DashboardState][] = [
    [controls.mass, 'Rider mass', 'rider_mass_kg'],
    [controls.gear, 'Gear ratio', 'gear_ratio'],
    [controls.pedal, 'Pedal torque', 'pedal_torque_nm'],
    [controls.voltage, 'Start voltage', 'start_voltage_v'],
  ];
  const next = { ...state, drive_mode: Number(controls.mode.value), model_variant: Number(controls.model.value) };
  for (const [input, label, key] of fields) {
    const v = readNumber(input, label);
    if (typeof v === 'string') {
      controls.inputError.textContent = v;
      return;
    }
    (next as Record<string, unknown>)[key] = v;
  }
  controls.inputError.textContent = '';
  state = next;
  remember();
  const { start_voltage_v: _start, ...live } = plantSettings(state);
  void client.setInputs(live).catch((e: Error) => (controls.inputError.textContent = e.message));
}

for (const el of [controls.mode, controls.mass, controls.gear, controls.pedal, controls.voltage, controls.model]) el.addEventListener('change', onInput);
controls.route.addEventListener('change', () => {
  if (controls.route.value === 'custom' && !state.custom) {
    setStatus('Draw a route on the map (the line tool) or import a file.');
    return;
  }
  state = { ...state, routeId: controls.route.value };
  remember();
  void selectRoute();
});
controls.units.addEventListener('change', () => {
  state = { ...state, units: controls.units.value as DashboardState['units'] };
  remember();
  if (road) void profile.show(road.profile, units());
  void charts.redraw(units(), state.xAxis);
  if (latest) renderSummary($('summary'), latest, units());
});
controls.xAxis.addEventListener('change', () => {
  state = { ...state, xAxis: controls.xAxis.value as DashboardState['xAxis'] };
  remember();
  void charts.redraw(units(), state.xAxis);
});
controls.warp.addEventListener('change', () => {
  state = { ...state, warp: Number(controls.warp.value) };
  remember();
  void client.setWarp(state.warp);
});
controls.run.addEventListener('click', () => void client.setWarp(state.warp).then(() => client.play()));
controls.pause.addEventListener('click', () => void client.pause());
controls.step.addEventListener('click', () => void client.step());
// A fresh ride with the settings as they are now (the scheduler's own reset replays the loaded ones).
controls.reset.addEventListener('click', () => void loadRide());
controls.toEnd.addEventListener('click', () => {
  setStatus('Running to the end…');
  void client.runToEnd();
});
controls.keep.addEventListener('click', () => {
  if (!latest) return;
  const label = `kept: ${DRIVE_MODES[state.drive_mode]}, ${state.rider_mass_kg} kg, g ${state.gear_ratio}`;
  kept = { summary: latest, label };
  void charts.keep(label);
  renderCompare($('compare'), kept.summary, latest, units(), label, 'this run');
});
controls.importFile.addEventListener('change', () => {
  const file = controls.importFile.files?.[0];
  if (file) void importFile(file);
  controls.importFile.value = '';
});
const mapEl = $('map');
mapEl.addEventListener('dragover', (e) => {
  e.preventDefault();
  mapEl.classList.add('drop-target');
});
mapEl.addEventListener('dragleave', () => mapEl.classList.remove('drop-target'));
mapEl.addEventListener('drop', (e) => {
  e.preventDefault();
  mapEl.classList.remove('drop-target');
  const file = e.dataTransfer?.files[0];
  if (file) void importFile(file);
});
controls.share.addEventListener('click', () => {
  const url = `${location.origin}${location.pathname}${encodeShare(state)}`;
  history.replaceState(null, '', url);
  void navigator.clipboard?.writeText(url).then(
    () => setStatus('Share link copied.'),
    () => setStatus(`Share link: ${url}`),
  );
});
controls.defaults.addEventListener('click', () => {
  state = { ...DEFAULT_STATE };
  history.replaceState(null, '', location.pathname);
  writeControls(state);
  remember();
  void selectRoute();
});

function download(name: string, type: string, text: string): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

const fileStem = () => (road?.name ?? 'route').replace(/[^\w.-]+/g, '-').slice(0, 60);
controls.exportGpx.addEventListener('click', () => {
  if (!road?.geo) return setStatus('This route has no map geometry to export; draw or import one.', true);
  download(`${fileStem()}.gpx`, 'application/gpx+xml', routeToGpx(road.geo));
});
controls.exportGeoJson.addEventListener('click', () => {
  if (!road?.geo) return setStatus('This route has no map geometry to export; draw or import one.', true);
  download(`${fileStem()}.geojson`, 'application/geo+json', routeToGeoJson(road.geo));
});
controls.exportCsv.addEventListener('click', () => {
  if (rideRows.length === 0) return setStatus('Ride first: there is nothing to export yet.', true);
  const columns = SERIES_COLUMNS;
  download(`${fileStem()}-ride.csv`, 'text/csv', seriesToCsv({ columns, rows: rideRows.length, data: Float64Array.from(rideRows.flat()) }));
});
controls.gradeWindow.addEventListener('change', () => {
  const v = readNumber(controls.gradeWindow, 'Grade smoothing window');
  if (typeof v === 'string') {
    controls.inputError.textContent = v;
    return;
  }
  controls.inputError.textContent = '';
  state = { ...state, grade_window_m: v };
  remember();
  if (road?.geo) void showRoad(geoRoad(road.geo, road.notes.slice(0, 1), v));
});

const profileEdit = $<HTMLInputElement>('profile-edit');
profileEdit.addEventListener('change', () => {
  if (profileEdit.checked && !road?.geo) {
    profileEdit.checked = false;
    setStatus('Only a route with map geometry has elevations to edit; draw or import one.', true);
    return;
  }
  profile.enableDrag(profileEdit.checked, (k, elevation_m) => {
    if (!road?.geo) return;
    // The route point nearest the dragged profile point moves; its neighbours anchor the change.
    const xs = road.geo.points.map((p) => p.distance_m);
    const j = nearestByDistance(xs, road.profile.distance_m[k]);
    const delta = elevation_m - road.profile.elevation_m[k];
    const edited = dragElevation(road.geo, xs[Math.max(0, j - 1)], xs[j], xs[Math.min(xs.length - 1, j + 1)], delta);
    state = { ...state, routeId: 'custom', custom: geoToStored(edited) };
    controls.route.value = 'custom';
    remember();
    void showRoad(geoRoad(edited, road.notes.slice(0, 1), state.grade_window_m));
  });
});

renderCompare($('compare'), undefined, undefined, units(), '', '');
// panel mounts: one line per panel (board, bond graph)
mountBoardPanel($('board-panel'), { client, charts });
void mountBondGraphPanel($('bondgraph-panel'));
void selectRoute();
