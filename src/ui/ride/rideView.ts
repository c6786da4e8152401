/**
 * The Ride view: the settings, the map, the elevation profile, the live charts and the summary,
 * wired to the ride Worker through the view context (src/ui/shell/context.ts). It owns the
 * dashboard's state (src/ui/dashboardState.ts) and carries out the readout bar's Play and Pause,
 * since only it knows whether its fields allow a start. It only observes the plant: every number
 * comes from snapshots on the context's bus.
 */
import { Plotly } from '../plotly.ts';
import { outputId, type SettingName } from '../../sim/plant.ts';
import { LIBRARY_ROUTES } from '../../sim/routeLibrary.ts';
import { summarizeOutputs } from '../../sim/run.ts';
import { setLongText, shortText } from '../longText.ts';
import { tilesFromQuery } from '../tileSource.ts';
import { routeToGeoJson, routeToGpx } from '../../sim/routeImport/exportRoute.ts';
import { SERIES_COLUMNS } from '../../sim/plantLayout.generated.ts';
import { seriesToCsv } from '../../sim/seriesCsv.ts';
import { surfaceById } from '../../sim/surfaces.ts';
import type { SnapshotEvent, StatusEvent } from '../../sim/schedulerProtocol.ts';
import { defaultState, encodeShare, loadStateWithNotes, saveState, type DashboardState, type RouteFeatures } from '../dashboardState.ts';
import { downloadText } from '../dom.ts';
import { LiveCharts, type ChartMark, type Sample } from '../liveCharts.ts';
import { MapView } from '../mapView.ts';
import { ProfileView } from '../profileView.ts';
import { recordAtRest, renderCompare, renderSummary, type RunRecord } from '../summaryView.ts';
import { UNITS } from '../unitSystem.ts';
import { geoToStored, RouteSource, type RideRoad } from '../routeSource.ts';
import { isSuperseded, RESTORE_BUDGET_MS } from '../routeImportClient.ts';
import { BikeSection } from '../bike/bikeSection.ts';
import { baseValue, modelById, presetById, type ModelId } from '../bike/catalog.ts';
import { effectiveValues, plantSettings, presetEdits } from '../bike/rideSettings.ts';
import { presetChange } from '../bike/presetChange.ts';
import { riderEvents } from '../bike/riderState.ts';
import { actsAtReset, liveInputs, pendingAtReset } from '../bike/resetSettings.ts';
import { RouteFeaturesView } from '../bike/routeFeaturesView.ts';
import { simRoadOf } from '../bike/simRoad.ts';
import { RIDE_ROUTE_ID, rideSweepRoad } from '../explore/rideRoute.ts';
import { boardOwned } from '../bike/boardOwnership.ts';
import { checkSettingRules, type SettingViolation } from '../../sim/settingRules.ts';
import type { ViewContext } from '../shell/context.ts';
import { findControls, readNumber, writeControls } from './controls.ts';
import { RIDE_MARKUP } from './rideMarkup.ts';
import { rideStatusText, stepNote } from '../rideStatusText.ts';
import { changeText } from './changeText.ts';
import { valueText } from '../settingText.ts';
import { nearestByDistance, pointAt, samplesOf } from './rideRows.ts';
import { loadKeptRun, saveKeptRun } from '../state/keptRunStore.ts';
import { loadRideProgress, rideProgressNote, saveRideProgress } from '../state/rideProgressStore.ts';

export function mountRideView(el: HTMLElement, ctx: ViewContext): () => void {
  el.classList.add('layout');
  el.innerHTML = RIDE_MARKUP;
  const controls = findControls(el);
  const client = ctx.client;
  const say = (text: string, error = false) => ctx.bus.say(text, error);
  /** Unsubscribers of the bus, run by dispose. */
  const off: (() => void)[] = [];
  let disposed = false;

  /** This view's route work (its own worker and progress line); the bar shows the progress under its status. */
  const routes = new RouteSource();
  ctx.ride.showRouteProgress = (after) => routes.showProgressAfter(after);

  const loaded = loadStateWithNotes(location.hash);
  let state: DashboardState = loaded.state;
  let road: RideRoad | undefined;
  /** road.geometry's distances, once per route: hover handlers search them on every pointer move. */
  let geometryDistance_m = new Float64Array(0);
  let integrator: 'fixed' | 'adaptive' = 'fixed';
  let latest: RunRecord | undefined;
  let kept: { record: RunRecord; label: string } | undefined;
  let lastSummaryPaint_ms = 0;
  /** What the present ride was loaded with, and what changed since (for the summary and the chart marks). */
  let rideSettings: Record<string, number> = {};
  let rideChanges: string[] = [];
  let rideRouteName = '';
  let lastRow = { time_s: 0, distance_m: 0 };
  let lastRiderState = 0;
  /** The plant's status was "stalled" at the last snapshot: the rest is marked once, when it starts. */
  let wasAtRest = false;
  /** The board is in the loop (the last status said so). */
  let boardAttached = false;
  /** Play, Step or To the end went to this ride (or it has rows past t = 0): reset-time settings now wait for a reset. */
  let rideStarted = false;
  const hasStarted = () => rideStarted || lastRow.time_s > 0;
  /** Rider events of the start state (a walk up a steep first metre): shown once the ride runs, not before. */
  let heldMarks: ChartMark[] = [];

  for (const r of LIBRARY_ROUTES) controls.route.add(new Option(r.label, r.id));
  controls.route.add(new Option('Custom (drawn or imported)', 'custom'));
  writeControls(controls, state);
  // Stored or shared values that did not check out: said once, by name, and replaced by their defaults.
  controls.stateNotes.textContent = loaded.notes.length ? `Not restored: ${loaded.notes.join('; ')}.` : '';

  const units = () => UNITS[state.units];
  const charts = new LiveCharts(controls.plotLive);
  charts.setRoadChannels(state.model === 'road');
  // What a reload keeps beyond the settings (docs/app-shell.md, "What a reload keeps"): the kept run, and where the ride had got.
  const keptLoad = loadKeptRun();
  if (keptLoad.kept) {
    kept = { record: keptLoad.kept.record, label: keptLoad.kept.label };
    charts.restoreKept(keptLoad.kept.samples, keptLoad.kept.label);
  }
  const progressBefore = loadRideProgress();
  showReloadNotes([
    ...(keptLoad.kept ? [`Restored after the reload: the run kept for compare (${keptLoad.kept.label}).`] : []),
    ...(keptLoad.note ? [keptLoad.note] : []),
    ...(progressBefore ? [rideProgressNote(progressBefore, units())] : []),
  ], keptLoad.note !== undefined);

  function showReloadNotes(lines: string[], error: boolean): void {
    controls.reloadNotes.textContent = lines.join(' ');
    controls.reloadNotes.classList.toggle('error', error);
  }
  // A shared link's ?tiles= is checked (https only; an unknown host only if the user agrees): tileSource.ts.
  const tiles = tilesFromQuery(location.search, (question) => window.confirm(question));
  if (tiles.note) controls.stateNotes.textContent = [controls.stateNotes.textContent, tiles.note].filter(Boolean).join(' ');
  const map = new MapView(controls.map, controls.mapNote, {
    onHover: (k) => profile.highlight(k < 0 || !road ? -1 : nearestByDistance(road.profile.distance_m, road.geometry[k].distance_m)),
    onRouteChanged: (points) => void useCustom(routes.pointsRoad({ name: 'Drawn route', points: points.map((p) => [p.lat_deg, p.lon_deg, null]) }, 'drawn on the map', state.grade_window_m)).catch(routeFailed),
    onRouteClick: (k) => {
      if (road && k >= 0) features.placeAt(road.geometry[k].distance_m);
    },
  }, tiles.url);
  const profile = new ProfileView(controls.plotElevation, units(), (k) => {
    if (!road || k < 0 || road.geometry.length === 0) return map.showHighlight(-1);
    map.showHighlight(nearestByDistance(geometryDistance_m, road.profile.distance_m[k]));
  });
  profile.onPick((x_m) => void features.placeAt(x_m));

  const bike = new BikeSection(controls.bikeSection, { model: chooseModel, preset: choosePreset, setting: changeSetting });
  const features = new RouteFeaturesView(controls.routeFeatures, { change: changeFeatures, setting: changeSetting });

  /** A message at its field when the field is on the page, else in the status line. */
  function showError(field: string | undefined, message: string): void {
    if (field && bike.fieldError(field, message, true)) return;
    say(`${field ? `${field}: ` : ''}${message}`, true);
  }

  function remember(): void {
    saveState(state);
  }

  const featureKey = () => state.routeId;
  const routeFeatures = (): RouteFeatures | undefined => state.features[featureKey()];

  function renderBike(): void {
    bike.render(state, state.units);
    renderFeatures();
    showRuleViolations();
  }

  /** A setting's value as its field shows it (a rider in lb on an imperial page), for the rules' messages. */
  const inFieldUnits = (name: string, value_si: number) => valueText(name, value_si, state.units);

  /** The last load was refused by a cross-field rule: the worker holds no ride for these settings. */
  let rideBlocked = false;

  /** Fields that show a cross-field refusal now (src/sim/settingRules.ts), so a fixed one can be cleared. */
  let ruleFields = new Set<string>();

  /** What the settings as they stand would make meaningless, shown at each field to fix. */
  function showRuleViolations(): SettingViolation[] {
    const found = checkSettingRules(modelById(state.model), plantSettings(state, road?.length_m), inFieldUnits);
    const next = new Set(found.map((v) => v.field));
    for (const f of ruleFields) if (!next.has(f)) bike.fieldError(f, '');
    for (const v of found) bike.fieldError(v.field, `${v.message}; the ride cannot start until this is changed`);
    ruleFields = next;
    return found;
  }

  /**
   * Play, Step and To the end start nothing while a field holds a refused value: the field would show one
   * value and the ride use another. Focus goes to the first bad field, and the status line names it as
   * its label does. Play may come from the bar on another view: the Ride view is shown first, since a
   * field in a hidden view can take no focus and its message would be nowhere on screen.
   */
  function refuseWhileInvalid(): boolean {
    const rules = showRuleViolations();
    const field = bike.firstInvalid();
    const gradeBad = controls.gradeWindow.getAttribute('aria-invalid') === 'true';
    if (!field && !gradeBad && rules.length === 0) return false;
    const target = field?.input ?? (gradeBad ? controls.gradeWindow : undefined);
    if (target) {
      if (el.hidden) ctx.show('ride');
      const group = target.closest('details');
      if (group) group.open = true;
      target.focus();
    }
    const label = target?.labels?.[0]?.textContent?.trim();
    const what = label ? `“${label}”` : gradeBad ? 'the grade smoothing window' : rules[0].field;
    say(`Not started: fix ${what} first (its message is beside the field).`, true);
    return true;
  }

  function renderFeatures(): void {
    features.render(state, routeFeatures(), { hasGeometry: (road?.geometry.length ?? 0) >= 2, length_m: road?.length_m });
    const f = routeFeatures() ?? { stops_m: [], surfaces: [] };
    // The route file's own stop signs too: the rider stops at those as well.
    const stops_m = [...(road?.stops_m ?? []), ...f.stops_m];
    void profile.showFeatures(stops_m, f.surfaces.map((s) => ({ from_m: s.from_m, label: surfaceById(s.surface)?.label ?? s.surface })));
    map.setMarks(stops_m.map((x) => bikeAt(x)).filter((p) => p !== undefined).map((p, k) => ({ ...p, label: `stop sign ${k + 1}` })));
  }

  function chooseModel(id: ModelId): void {
    state = { ...state, model: id };
    remember();
    charts.setRoadChannels(id === 'road');
    renderBike();
    void loadRide();
  }

  function choosePreset(id: string): void {
    const change = presetChange(state, id);
    if (!change) return;
    state = change.state;
    remember();
    renderBike();
    if (!hasStarted()) {
      void loadRide();
      return;
    }
    // Mid-ride: the new bike's values at once, one batch the plant takes as one change (plant_set_many),
    // marked on the charts as one; its start charge and winding temperature wait for the next reset.
    const inputs = liveInputs(modelById(state.model).settings, change.inputs);
    void client.setInputs(inputs, id).then(
      () => Object.assign(rideSettings, inputs),
      (e: Error & { field?: string }) => showError(e.field, e.message),
    );
    showPending();
  }

  /** The thesis's charging runs (chapter V) stop at 50 V instead of 40 V: choosing manual mode there sets that rule, visibly. */
  function modeStopRules(mode: number): Partial<Record<SettingName, number>> {
    if (state.model === 'road') return {};
    const charging = mode === 2;
    return { stop_below_on: charging ? 0 : 1, stop_above_on: charging ? 1 : 0 };
  }

  /** An edit, checked by its field against the table; the plant has the last word, and a refusal puts the old value back. */
  function changeSetting(name: SettingName, value: number): void {
    const before = state;
    const extra = name === 'drive_mode' ? modeStopRules(value) : {};
    const edits = { ...state.settings[state.model], [name]: value, ...extra };
    const rows = modelById(state.model).settings;
    // An edit back to the base value is no edit: the preset reads unmodified again.
    for (const [n, v] of Object.entries(edits)) {
      const row = rows.find((r) => r.name === n);
      if (row && v === baseValue(state.model, state.preset, row)) delete edits[n as SettingName];
    }
    const wasModified = presetEdits(state).length > 0;
    state = { ...state, settings: { ...state.settings, [state.model]: edits } };
    remember();
    // A combination that means nothing never reaches the ride: it waits at its field until it is fixed.
    if (showRuleViolations().length > 0) {
      rideBlocked = true;
      return;
    }
    if (rideBlocked) {
      rideBlocked = false;
      renderBike();
      // Not started yet: a fresh load with everything as it now stands. Mid-ride: whatever was held back.
      if (!hasStarted()) {
        void loadRide();
        return;
      }
      const now = plantSettings(state, road?.length_m) as Record<string, number>;
      const held = liveInputs(rows, Object.fromEntries(Object.entries(now).filter(([n, v]) => rideSettings[n] !== v && n !== 'max_distance_m')));
      void client.setInputs(held).then(
        () => Object.assign(rideSettings, held),
        (e: Error & { field?: string }) => showError(e.field, e.message),
      );
      showPending();
      return;
    }
    // The plant reads a reset-time setting (start charge, start speed …) only at a reset: before the
    // ride has started the ride is reset with it, as Reset ride would; once it has, it waits for one.
    if (rows.some((r) => r.name === name && actsAtReset(r))) {
      // The same value again (a field's change event on blur) is no new start: a reload would drop a Step in flight.
      if (!hasStarted()) {
        if (effectiveValues(before)[name] !== value) void loadRide();
      } else showPending();
      if (wasModified !== presetEdits(state).length > 0) renderBike();
      return;
    }
    const inputs = { [name]: value, ...extra };
    client.setInputs(inputs).then(
      () => {
        // The worker marks the change at the ride time it took effect (snapshot.marks).
        for (const [n, v] of Object.entries(inputs)) rideSettings[n] = v;
        if (Object.keys(extra).length || wasModified !== presetEdits(state).length > 0) renderBike();
      },
      (e: Error & { field?: string }) => {
        // The user's text stays in the field with the plant's reason, not the old value in its place.
        const text = bike.field(name)?.input.value;
        state = before;
        remember();
        renderBike();
        const message = `${e.message}; the ride keeps the old value`;
        if (text !== undefined) bike.refuse(name, text, message);
        if (text === undefined || (e.field && e.field !== name)) showError(e.field ?? name, message);
      },
    );
  }

  /** Reset-time settings changed since this ride started (name → the value the next reset takes). */
  const pendingNow = () => pendingAtReset(modelById(state.model).settings, rideSettings, effectiveValues(state));

  /** Says at each field, and in the summary and compare table, which reset-time changes wait for a reset. */
  function showPending(): void {
    const pending = pendingNow();
    bike.setNotes(new Map(Object.entries(pending).map(([n, v]) => [
      n,
      `Applies at the next reset (Reset ride): this ride started with ${inFieldUnits(n, rideSettings[n])}; ${inFieldUnits(n, v)} from the next reset.`,
    ])));
    if (!latest) return;
    latest = { ...latest, pending };
    renderSummary(controls.summary, latest, units());
    renderCompare(controls.compare, kept?.record, latest, units(), kept?.label ?? '', 'this run');
  }

  function changeFeatures(f: RouteFeatures): void {
    state = { ...state, features: { ...state.features, [featureKey()]: f } };
    remember();
    renderFeatures();
    void loadRide();
  }

  async function showRoad(next: RideRoad): Promise<void> {
    // A route job that finishes after dispose has no view left to show it in.
    if (disposed) return;
    road = next;
    geometryDistance_m = Float64Array.from(next.geometry, (g) => g.distance_m);
    setLongText(controls.routeInfo, next.name, next.notes.map((n) => ` · ${n}`).join(''));
    timed('route:map', () => map.setRoute(next.geometry));
    await profile.show(next.profile, units());
    timed('route:bike', renderBike);
    await loadRide();
  }

  /** A named span on the Performance timeline (DevTools, and tests/browser/import.test.ts): what a route change costs, part by part. */
  function timed<T>(name: string, fn: () => T): T {
    const t0 = performance.now();
    try {
      return fn();
    } finally {
      performance.measure(name, { start: t0, end: performance.now() });
    }
  }

  /*
   * Loads run one after another, and one superseded before it starts is skipped: a model
   * chosen while the first route is still loading must end up as the ride the worker holds.
   */
  let loadChain: Promise<void> = Promise.resolve();
  let loadGeneration = 0;
  /** The load during which a route job's failure was said (routeFailed): that load keeps the message up. */
  let failedDuringLoad = -1;

  function loadRide(): Promise<void> {
    const generation = ++loadGeneration;
    // Until this load is in, the page must not read "Ready" from the last one.
    say('Loading the ride…');
    // A load that fails says so in its own catch; the chain itself never rejects, or every later load would be skipped.
    loadChain = loadChain.then(() => (generation === loadGeneration ? loadNow(generation) : undefined)).catch((e: Error) => say(e.message, true));
    return loadChain;
  }

  async function loadNow(generation: number): Promise<void> {
    if (!road) return;
    await charts.reset(units(), state.xAxis);
    latest = undefined;
    lastRow = { time_s: 0, distance_m: 0 };
    lastRiderState = 0;
    rideStarted = false;
    heldMarks = [];
    renderSummary(controls.summary, undefined, units());
    const settings = plantSettings(state, road.length_m);
    if (showRuleViolations().length > 0) {
      rideBlocked = true;
      if (generation === loadGeneration) say('The ride cannot start with these settings: see the message beside the field.', true);
      return;
    }
    rideBlocked = false;
    try {
      const ride = simRoadOf(road, routeFeatures());
      // Before the load: its first snapshot already belongs to this ride.
      rideSettings = { ...(settings as Record<string, number>) };
      rideRouteName = road.name;
      bike.setNotes(new Map());
      await client.loadRide({
        ...ride,
        settings,
        model: state.model,
        ...(state.model === 'road' ? { preset: state.preset } : {}),
        route: { id: state.routeId, name: road.name, ...(road.length_m !== undefined ? { length_m: road.length_m } : {}) },
      });
      await client.setWarp(state.warp);
      if (generation === loadGeneration && failedDuringLoad !== generation) say(`Ready: ${shortText(road.name)}. Press Play, or To the end.`);
    } catch (e) {
      const err = e as Error & { field?: string };
      if (generation === loadGeneration) showError(err.field, err.message);
    }
  }

  async function selectRoute(): Promise<void> {
    const saved = state.routeId === 'custom' ? state.custom : undefined;
    try {
      if (saved) {
        await useCustom(routes.pointsRoad(saved, 'saved custom route', state.grade_window_m, RESTORE_BUDGET_MS), true);
      } else {
        say('Loading the route…');
        await showRoad(await routes.libraryRoad(state.routeId));
      }
    } catch (e) {
      if (isSuperseded(e)) return;
      if (!saved) return say(`The route could not be loaded: ${(e as Error).message}`, true);
      // A saved route that fails or runs out of time is dropped, said, and the page starts on the default route.
      const { custom: _dropped, ...others } = state.features;
      state = { ...state, routeId: defaultState().routeId, custom: undefined, features: others };
      controls.route.value = state.routeId;
      remember();
      controls.stateNotes.textContent = `Not restored: the saved custom route "${saved.name}" (${saved.points.length} points): ${(e as Error).message}; the default route is used.`;
      await selectRoute();
    }
  }

  /** A drawn or imported route; a new one starts without the stop signs and surfaces placed on the last. */
  async function useCustom(prepared: Promise<RideRoad>, keepFeatures = false): Promise<void> {
    const next = await prepared;
    const { custom: _old, ...others } = state.features;
    state = { ...state, routeId: 'custom', custom: next.geo ? timed('route:stored', () => geoToStored(next.geo!)) : undefined, features: keepFeatures ? state.features : others };
    controls.route.value = 'custom';
    timed('route:save', remember);
    // Saving a long route (JSON into localStorage) and drawing it are tasks of their own.
    await new Promise((resolve) => setTimeout(resolve));
    await showRoad(next);
  }

  /** A route job that failed: said in the status line; the route the page had stays. */
  function routeFailed(e: unknown): void {
    if (isSuperseded(e)) return;
    say((e as Error).message, true);
    // A ride still loading from the last route change must not cover this with its "Ready".
    failedDuringLoad = loadGeneration;
  }

  async function importFile(file: File): Promise<void> {
    say(`Importing ${file.name}…`);
    const t0 = performance.now();
    try {
      await useCustom(routes.importedRoad(file, state.grade_window_m));
      // Read by npm run bench:ui: file chosen → route, profile and plant ready.
      controls.routeInfo.dataset.importMs = String(performance.now() - t0);
    } catch (e) {
      routeFailed(e);
    }
  }

  /** Where along the route's geometry the bike is, by distance; undefined without geometry. */
  const bikeAt = (x_m: number) => pointAt(road?.geometry, x_m);

  /*
   * Charts and the profile marker redraw at most CHART_HZ times a second with at most
   * CHART_ROWS_PER_FLUSH new rows: Plotly redraws a whole trace per update, so a
   * frame-rate stream of every row would cost more each second of a long ride.
   */
  // Each update redraws every subplot (about 55 ms for the road model's six in the profile of
  // bench:ui), so 4 Hz, with as many rows a second as 8 Hz gave, halves the frames it blocks.
  const CHART_HZ = 4;
  const CHART_ROWS_PER_FLUSH = 24;
  let pending: Sample[] = [];
  let pendingMarks: ChartMark[] = [];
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
    const marks = pendingMarks;
    pending = [];
    pendingMarks = [];
    const step = thin ? Math.max(1, Math.ceil(rows.length / CHART_ROWS_PER_FLUSH)) : 1;
    const thinned = rows.filter((_, k) => k % step === step - 1 || k === rows.length - 1);
    chartQueue = chartQueue.then(() => charts.append(thinned)).then(() => charts.addMarks(marks)).then(() => profile.showPosition(x_m));
  }

  function record(outputs: Float64Array): RunRecord {
    const model = modelById(state.model);
    const edited = presetEdits(state).length > 0;
    const preset = state.model === 'road' ? presetById(state.preset) : undefined;
    return {
      summary: summarizeOutputs(outputs, model.variant, integrator),
      outputs: outputs.slice(),
      model: model.id,
      preset: preset ? `${preset.label}${edited ? ' (modified)' : ''}` : undefined,
      route: rideRouteName,
      // A copy: mid-ride changes update rideSettings, and a kept run must keep what it used.
      settings: { ...rideSettings },
      pending: pendingNow(),
      changes: rideChanges.slice(),
      road: model.id === 'road',
      board: boardAttached,
    };
  }

  function onSnapshot(snap: SnapshotEvent): void {
    timed('snapshot', () => takeSnapshot(snap));
  }

  function takeSnapshot(snap: SnapshotEvent): void {
    integrator = snap.integrator;
    const samples = samplesOf(snap);
    const x = snap.outputs[outputId('distance_m')];
    if (snap.restart) rideChanges = [];
    // A change before the ride has started is the ride's setting, not a change made mid-ride.
    const changes: ChartMark[] = (snap.marks ?? []).filter((m) => m.time_s > 0).map((m) => {
      const text = changeText(m, state.units);
      rideChanges.push(text.entry);
      return { time_s: m.time_s, distance_m: m.distance_m, label: text.mark, kind: 'change' };
    });
    latest = record(snap.outputs);
    const ended = latest.summary.stop_reason !== 'running';
    if (snap.restart) {
      pending = [];
      pendingMarks = [];
      rideRows = [];
      lastRiderState = 0;
      wasAtRest = false;
      heldMarks = [];
      chartQueue = chartQueue.then(() => charts.reset(units(), state.xAxis));
    }
    pending.push(...samples);
    const found = riderEvents(samples, lastRiderState);
    lastRiderState = found.last;
    if (samples.length && samples[samples.length - 1].time_s > 0) rideStarted = true;
    // The start state's own events (walking from the first metre) wait until the ride runs, as the readouts do.
    const released = heldMarks.length > 0 && (hasStarted() || ended);
    if (!hasStarted() && !ended) heldMarks.push(...found.events);
    else {
      pendingMarks.push(...heldMarks, ...found.events);
      heldMarks = [];
    }
    pendingMarks.push(...changes);
    // The bike comes to rest: one mark, worded as the status line and the summary word it (held, standing or stalled).
    // Not before the ride runs (a board's power-on stands the bike at t = 0, as the readouts show nothing yet).
    const atRestNow = latest.summary.stop_reason === 'stalled' && hasStarted();
    if (atRestNow && !wasAtRest) pendingMarks.push({ time_s: latest.summary.duration_s, distance_m: x, label: recordAtRest(latest).word, kind: 'rest' });
    wasAtRest = atRestNow;
    if (samples.length) lastRow = { time_s: samples[samples.length - 1].time_s, distance_m: samples[samples.length - 1].distance_m };
    for (let r = 0; r < snap.rows; r++) {
      const row = Array.from(snap.data.subarray(r * snap.columns.length, (r + 1) * snap.columns.length));
      const last = rideRows[rideRows.length - 1];
      if (!last || row[0] >= last[0] + CSV_ROW_INTERVAL_S || (ended && r === snap.rows - 1)) rideRows.push(row);
    }
    // A "to the end" run arrives in one snapshot, already thinned by the scheduler.
    const whole = snap.integrator === 'adaptive';
    // Released start-state marks are drawn now: a single Step brings no later snapshot to carry them.
    flushCharts(x, snap.restart || ended || whole || released, !whole);
    for (const name of ['drive_mode', 'gear_ratio'] as const) if (bike.isOwned(name)) bike.showOwnedValue(name, snap.outputs[outputId(name)]);
    map.showBike(bikeAt(x));
    const now = performance.now();
    // A hundred characters a snapshot: cheap enough to say exactly where the ride was whenever the page goes.
    saveRideProgress({ routeName: rideRouteName, time_s: snap.outputs[outputId('time_s')], distance_m: x });
    if (now - lastSummaryPaint_ms > 250 || ended) {
      lastSummaryPaint_ms = now;
      renderSummary(controls.summary, latest, units());
      renderCompare(controls.compare, kept?.record, latest, units(), kept?.label ?? '', 'this run');
    }
  }

  function onStatus(s: StatusEvent): void {
    timed('status', () => takeStatus(s));
  }

  function takeStatus(s: StatusEvent): void {
    bike.setOwned(boardOwned(s));
    boardAttached = s.firmware !== undefined;
    const line = rideStatusText({ ...s, soc: latest?.road ? latest.outputs[outputId('soc')] : undefined });
    if (line !== undefined) say(line, s.plantStatus === 'numeric-error');
    if (latest) renderSummary(controls.summary, latest, units());
  }

  controls.route.addEventListener('change', () => {
    if (controls.route.value === 'custom' && !state.custom) {
      say('Draw a route on the map (the line tool) or import a file.');
      return;
    }
    state = { ...state, routeId: controls.route.value };
    remember();
    void selectRoute();
  });
  controls.units.addEventListener('change', () => {
    state = { ...state, units: controls.units.value as DashboardState['units'] };
    remember();
    renderBike();
    if (road) void profile.show(road.profile, units()).then(renderFeatures);
    void charts.redraw(units(), state.xAxis);
    if (latest) renderSummary(controls.summary, latest, units());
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
  off.push(ctx.bus.observeCommands((command) => {
    if (command === 'pause') return void client.pause();
    if (refuseWhileInvalid()) return;
    rideStarted = true;
    void client.setWarp(state.warp).then(() => client.play());
  }));
  controls.step.addEventListener('click', () => {
    if (refuseWhileInvalid()) return;
    rideStarted = true;
    void client.step().then((st) => say(stepNote(st)));
  });
  // A fresh ride with the settings as they are now (the scheduler's own reset replays the loaded ones).
  controls.reset.addEventListener('click', () => void loadRide());
  controls.toEnd.addEventListener('click', () => {
    if (refuseWhileInvalid()) return;
    rideStarted = true;
    say('Running to the end…');
    void client.runToEnd();
  });
  controls.keep.addEventListener('click', () => {
    if (!latest) return;
    const label = `kept: ${latest.model}${latest.preset ? `, ${latest.preset}` : ''}, ${latest.summary.mode}`;
    const record = latest;
    kept = { record, label };
    void charts.keep(label).then((samples) => {
      const problem = saveKeptRun({ record, label, samples, integrator });
      showReloadNotes(problem ? [problem] : [], problem !== undefined);
    });
    renderCompare(controls.compare, kept.record, latest, units(), label, 'this run');
  });
  controls.importFile.addEventListener('change', () => {
    const file = controls.importFile.files?.[0];
    if (file) void importFile(file);
    controls.importFile.value = '';
  });
  const mapEl = controls.map;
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
      () => say('Share link copied.'),
      () => say(`Share link: ${url}`),
    );
  });
  /** Another whole state: the defaults, or a run opened from the explorer. */
  function useState(next: DashboardState): void {
    state = next;
    bike.clearRefused();
    controls.stateNotes.textContent = '';
    charts.setRoadChannels(state.model === 'road');
    history.replaceState(null, '', location.pathname + location.search);
    writeControls(controls, state);
    remember();
    void selectRoute();
  }
  controls.defaults.addEventListener('click', () => useState(defaultState()));

  const fileStem = () => (road?.name ?? 'route').replace(/[^\w.-]+/g, '-').slice(0, 60);
  controls.exportGpx.addEventListener('click', () => {
    if (!road?.geo) return say('This route has no map geometry to export; draw or import one.', true);
    downloadText(`${fileStem()}.gpx`, 'application/gpx+xml', routeToGpx(road.geo));
  });
  controls.exportGeoJson.addEventListener('click', () => {
    if (!road?.geo) return say('This route has no map geometry to export; draw or import one.', true);
    downloadText(`${fileStem()}.geojson`, 'application/geo+json', routeToGeoJson(road.geo));
  });
  controls.exportCsv.addEventListener('click', () => {
    if (rideRows.length === 0) return say('Ride first: there is nothing to export yet.', true);
    const columns = SERIES_COLUMNS;
    downloadText(`${fileStem()}-ride.csv`, 'text/csv', seriesToCsv({ columns, rows: rideRows.length, data: Float64Array.from(rideRows.flat()) }));
  });
  controls.gradeWindow.addEventListener('change', () => {
    const v = readNumber(controls.gradeWindow, 'Grade smoothing window');
    if (typeof v === 'string') {
      controls.inputError.textContent = v;
      controls.gradeWindow.setAttribute('aria-invalid', 'true');
      return;
    }
    controls.inputError.textContent = '';
    controls.gradeWindow.removeAttribute('aria-invalid');
    state = { ...state, grade_window_m: v };
    remember();
    if (road?.geo) void routes.regradedRoad(road.geo, road.notes.slice(0, 1), v).then(showRoad, routeFailed);
  });

  const profileEdit = controls.profileEdit;
  profileEdit.addEventListener('change', () => {
    if (profileEdit.checked && !road?.geo) {
      profileEdit.checked = false;
      say('Only a route with map geometry has elevations to edit; draw or import one.', true);
      return;
    }
    profile.enableDrag(profileEdit.checked, (edit) => {
      if (!road?.geo) return;
      void routes.draggedRoad(road.geo, road.notes.slice(0, 1), state.grade_window_m, edit).then((next) => {
        state = { ...state, routeId: 'custom', custom: geoToStored(next.geo!) };
        controls.route.value = 'custom';
        remember();
        return showRoad(next);
      }, routeFailed);
    });
  });

  renderCompare(controls.compare, kept?.record, undefined, units(), kept?.label ?? '', '');
  off.push(ctx.bus.observeSnapshots(onSnapshot), ctx.bus.observeStatus(onStatus), ctx.bus.observeErrors((e) => showError(e.field, e.message)));
  // Leaflet and Plotly measured a hidden box (or none) while another view was shown.
  off.push(ctx.bus.observeShown((view) => {
    if (view === 'ride') map.invalidateSize();
  }));
  const sweepRoad = () => (state.routeId === RIDE_ROUTE_ID && road ? rideSweepRoad(road.name, simRoadOf(road, routeFeatures())) : undefined);
  Object.assign(ctx.ride, { state: () => state, open: (next: DashboardState) => (useState(next), ctx.show('ride')), charts, keepButton: controls.keep, sweepRoad });
  // In a task of its own: the page's start-up (module evaluation, the panels) is one long task
  // whatever the route; the saved route's rebuild and redraws follow in tasks of their own.
  const firstRoute = setTimeout(() => void selectRoute());

  return () => {
    disposed = true;
    clearTimeout(firstRoute);
    for (const stop of off.splice(0)) stop();
    routes.dispose();
    for (const k of ['state', 'open', 'charts', 'keepButton', 'showRouteProgress', 'sweepRoad'] as const) delete ctx.ride[k];
    map.dispose();
    Plotly.purge(controls.plotLive);
    Plotly.purge(controls.plotElevation);
    el.replaceChildren();
  };
}
