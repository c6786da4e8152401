/**
 * The bond-graph panel: a graph selector, the drawing with its causality walkthrough, the live
 * bond values of the running plant, the element inspector, the state equations, the energy
 * ledger and the editor, mounted into <section id="bondgraph-panel">. It only observes the ride
 * (the view context's bus); every number shown comes from the bond-graph core or the plant's outputs.
 *
 * Analysis (parse, causality, derivation) of a small graph runs here, at once (it takes a few
 * milliseconds); a larger graph, every import and every graph restored from storage go to the
 * bond-graph worker, with a progress line and Cancel after 200 ms. A graph is shown only once its
 * analysis is back: a refusal (a limit, the budget, Cancel) leaves the graph on screen as it was,
 * and a saved graph that is refused is dropped, the panel starting on figure 4.15 and saying why.
 */
import { Plotly } from '../plotly.ts';
import { docFromGraph, docToJson, type EditableDoc } from '../../sim/bondgraph/editableGraph.ts';
import { parseBondGraph } from '../../sim/bondgraph/parse.ts';
import type { BondGraph } from '../../sim/bondgraph/types.ts';
import { roadLiveTarget } from '../../sim/bondgraph/roadBonds.ts';
import { buildRoadGraph, roadSettings } from '../../sim/bondgraph/roadGraph.ts';
import { BondGraphLimitError } from '../../sim/bondgraph/limits.ts';
import { analyseGraph, withMapping, type GraphAnalysis, type LiveTarget, type ViewAnalysis } from '../../sim/bondgraph/viewAnalysis.ts';
import { BondGraphClient, BondGraphRequestFailed } from '../../sim/worker/bondGraphClient.ts';
import type { Settings } from '../../sim/plant.ts';
import type { StatusEvent } from '../../sim/schedulerProtocol.ts';
import type { RideObservers } from '../snapshotBus.ts';
import type { MountView } from '../shell/context.ts';
import { downloadText } from '../dom.ts';
import { h } from './dom.ts';
import { GraphEditor } from './editor.ts';
import { mountAnalysisView } from './analysisView.ts';
import { renderEquations } from './equationsView.ts';
import { mountExercisesView } from './exercisesView.ts';
import { dropStoredEdit, EDITED, fetchShipped, loadStored, ROAD, ROAD_LABEL, saveStored, SHIPPED_GRAPHS, TEXTBOOK_OPTIONS, type StoredGraphs } from './graphStore.ts';
import { Inspector } from './inspector.ts';
import { LedgerChart } from './ledgerChart.ts';
import { LiveOverlay } from './liveOverlay.ts';
import { ProgressView } from './progressView.ts';
import { BondGraphSvg } from './svgView.ts';
import { WalkthroughController } from './walkthroughController.ts';
import { mountSimulateView } from './simulateView.ts';
import { simulationBlocker } from '../../sim/bondgraph/simulate/blocker.ts';

const download = (name: string, text: string) => downloadText(name, 'application/json', text);

/**
 * The view contract (src/ui/shell/context.ts): mounts at once (the shipped graphs load after), and
 * the returned function stops every observer and the analysis worker.
 */
export const mountBondGraphPanel: MountView = (section, ctx) => {
  const cleanup: (() => void)[] = [];
  void mountInto(section, ctx.bus, cleanup);
  return () => {
    for (const stop of cleanup.splice(0)) stop();
    // The ledger's responsive chart listens to the window's resize.
    for (const plot of section.querySelectorAll<HTMLElement>('.js-plotly-plot')) Plotly.purge(plot);
    section.replaceChildren();
  };
};

async function mountInto(section: HTMLElement, bus: RideObservers, cleanup: (() => void)[]): Promise<void> {
  const select = h('select', { 'data-testid': 'bg-graph-select', 'aria-label': 'Bond graph' });
  const notes = h('p', { class: 'hint bg-notes', 'data-testid': 'bg-notes' });
  const message = h('p', { class: 'bg-message', 'data-testid': 'bg-message', role: 'alert' });
  const equations = h('div', { class: 'bg-equations', 'data-testid': 'bg-equations' });
  let selectedElement: string | undefined;
  let view: ViewAnalysis | undefined;
  const analyser = new BondGraphClient();
  cleanup.push(() => analyser.dispose());
  const progress = new ProgressView(() => analyser.cancel());

  const svg = new BondGraphSvg((id) => {
    selectedElement = id;
    svg.select(id);
    if (view) inspector.show(view, id);
  });
  const walkthrough = new WalkthroughController((stroked, current, derivative) => svg.showCausality(stroked, current, derivative));
  const overlay = new LiveOverlay(svg);
  const inspector = new Inspector();
  const ledger = new LedgerChart();
  const editor = new GraphEditor({
    edit: (doc, what) => applyEdit(doc, what),
    refuse: (text) => say(text, true),
    importText: (text, fileName) => importGraph(text, fileName),
    exportJson: () => current && download(`${current.key === EDITED ? `${stored.edited?.basedOn ?? 'graph'}-edited` : current.key}.json`, docToJson(current.doc)),
    revert: () => revert(),
  });

  const diagram = h('div', { class: 'bg-diagram' }, svg.zoomBar, svg.el);
  // Layout and paint containment (CSSOM, so the CSP needs no inline styles): a layout forced
  // elsewhere on the page does not walk a large drawing that has not changed.
  diagram.style.contain = 'content';
  section.replaceChildren(
    h('div', { class: 'bg-head' }, h('h2', {}, 'Bond graph'), h('label', { class: 'inline' }, 'Graph ', select)),
    notes,
    message,
    progress.el,
    overlay.status,
    diagram,
    h('div', { class: 'bg-grid' }, walkthrough.el, inspector.el, h('div', { class: 'bg-live' }, overlay.table), ledger.el, equations),
    editor.el,
  );
  mountExercisesView(section);
  mountAnalysisView(equations);
  // While the panel is scrolled out of view it draws nothing (a ride at 1000× streams snapshots at
  // frame rate and the page's other views need the main thread); the latest snapshot is drawn as
  // soon as any of it is visible again.
  let visible = true;
  let unseen: Float64Array | undefined;
  const forward = (outputs: Float64Array) => {
    overlay.onSnapshot(outputs);
    ledger.onSnapshot(outputs);
    inspector.onSnapshot(outputs);
  };
  cleanup.push(bus.observeSnapshots((snap) => {
    if (visible) forward(snap.outputs);
    else unseen = snap.outputs;
  }));
  // The empty ledger chart (so the panel's layout does not jump) is drawn when the panel is first
  // seen, not while the page loads with the panel hidden.
  let ledgerInit = false;
  const seen = new IntersectionObserver((entries) => {
    visible = entries[entries.length - 1].isIntersecting;
    if (visible && !ledgerInit) {
      ledgerInit = true;
      void ledger.init();
    }
    if (visible && unseen) {
      forward(unseen);
      unseen = undefined;
    }
  });
  seen.observe(section);
  cleanup.push(() => seen.disconnect());

  // Set once the graphs are loaded; a status that comes earlier is kept and applied then.
  let ready = false;
  let early: StatusEvent | undefined;
  let ride: { settings: Settings; road: boolean } | undefined;
  let roadGraph = buildRoadGraph();
  let roadJson = docToJson(docFromGraph(roadGraph));

  /** What was dropped at start: kept on screen until the panel has something else to say. */
  let startNotice: string | undefined;
  function say(text: string, error = false): void {
    if (text === '' && startNotice) {
      text = startNotice;
      error = true;
    } else if (text !== startNotice) startNotice = undefined;
    message.textContent = text;
    message.classList.toggle('error', error);
  }

  // The ride's model and settings: a road ride makes the road graph the live one (switching from
  // the thesis plant's graphs, not from one the user is studying or editing), and a change of
  // which elements are on redraws it.
  cleanup.push(bus.observeStatus((status) => {
    if (ready) onStatus(status);
    else early = status;
  }));
  function onStatus(status: StatusEvent): void {
    // What the plant will use from its next step: an input waits there until then.
    const settings = { ...status.settings, ...status.pendingInputs } as Settings;
    const road = settings.model_variant === 2;
    const changedModel = ride?.road !== road;
    ride = { settings, road };
    ledger.setRoad(road ? roadSettings(settings) : undefined);
    roadGraph = buildRoadGraph(settings);
    const json = docToJson(docFromGraph(roadGraph));
    const changedGraph = json !== roadJson;
    roadJson = json;
    const key = current?.key;
    if (changedModel && road && (key === 'fig4-15' || key === 'fig4-16')) showKey(ROAD);
    else if (changedModel && !road && key === ROAD) showKey('fig4-15');
    else if (key === ROAD && changedGraph) showKey(ROAD);
    // Only what is live changed: the analysis stands, the mapping is redone (no re-derivation).
    else if (changedModel && current && analysed) present(current.key, analysed);
  }

  const shipped = new Map<string, BondGraph>();
  try {
    for (const g of SHIPPED_GRAPHS) shipped.set(g.id, parseBondGraph(await fetchShipped(g.id), `${g.id}.json`));
    // The textbook files come with their module (a separate chunk, shared with the exercises).
    const { TEXTBOOK_GRAPHS } = await import('../../sim/bondgraph/textbook/index.ts');
    for (const g of TEXTBOOK_GRAPHS) shipped.set(g.id, parseBondGraph(g.json, `${g.id}.json`));
  } catch (e) {
    say(`The bond graphs could not be loaded: ${(e as Error).message}`, true);
    return;
  }
  // The thesis plant is figure 4.15 with fig4-15.json's bond directions (docs/model.md); the
  // road model's graph is built from the ride's settings, which its status reports.
  const plant = shipped.get('fig4-15');
  const loaded = loadStored();
  let stored: StoredGraphs = { selected: loaded.selected, ...(loaded.edited ? { edited: loaded.edited } : {}) };
  let current: { key: string; doc: EditableDoc } | undefined;
  /** The analysis on screen, for redrawing when only the live target changes. */
  let analysed: GraphAnalysis | undefined;

  const basedOn = (key: string) => (key === EDITED ? (stored.edited?.basedOn ?? 'fig4-15') : key);

  /** What a graph is live against: the ride's model decides which graph is the running plant. */
  function targetFor(key: string): LiveTarget | BondGraph | string | undefined {
    if (basedOn(key) === ROAD) {
      if (ride && !ride.road) return 'the ride uses a thesis model; the road graph is live on a ride with the road model';
      return roadLiveTarget(roadGraph, roadSettings(ride?.settings));
    }
    if (ride?.road) return `the ride uses the road model; choose “${ROAD_LABEL}” for its live graph`;
    return plant;
  }

  function fillSelect(): void {
    select.replaceChildren(
      h('optgroup', { label: 'Thesis figures' }, ...SHIPPED_GRAPHS.map((g) => h('option', { value: g.id }, g.label))),
      h('optgroup', { label: 'Road model' }, h('option', { value: ROAD }, ROAD_LABEL)),
      h('optgroup', { label: 'Textbook graphs' }, ...TEXTBOOK_OPTIONS.map((g) => h('option', { value: g.id }, g.label))),
    );
    if (stored.edited) select.append(h('option', { value: EDITED }, `Edited: ${stored.edited.doc.name}`));
    select.value = current?.key ?? stored.selected;
  }

  const fileNameFor = (key: string, base = stored.edited?.basedOn) => (key === EDITED ? `${base ?? 'graph'} (edited)` : key === ROAD ? roadGraph.fileName : `${key}.json`);

  /** Graphs up to this size are analysed here, synchronously: a few milliseconds (docs/bondgraph.md). */
  const IN_PAGE_ELEMENTS = 100;
  const IN_PAGE_BONDS = 150;
  let generation = 0;

  /**
   * Analyses a document or a file's text and hands the result to `done`, or the refusal to
   * `failed`. In the page for a small document unless `worker` is asked for; otherwise in the
   * worker. Only the latest request's answer is delivered: a newer one supersedes it.
   */
  function analyse(source: EditableDoc | string, fileName: string, worker: boolean, done: (a: GraphAnalysis) => void, failed: (e: BondGraphRequestFailed) => void): void {
    const mine = ++generation;
    const small = typeof source !== 'string' && source.elements.length <= IN_PAGE_ELEMENTS && source.bonds.length <= IN_PAGE_BONDS;
    if (small && !worker) {
      if (analyser.busy) analyser.cancel();
      progress.stop();
      let a: GraphAnalysis;
      try {
        a = analyseGraph(source, fileName);
      } catch (e) {
        failed(new BondGraphRequestFailed((e as Error).message, e instanceof BondGraphLimitError ? 'limit' : 'error', (e as BondGraphLimitError).limit));
        return;
      }
      done(a);
      return;
    }
    progress.start(`Analysing ${fileName}`);
    analyser.analyse(source, fileName, { onProgress: (stage, d, t) => mine === generation && progress.update(`Analysing ${fileName}`, stage, d, t) }).then(
      (a) => {
        if (mine !== generation) return;
        progress.stop();
        done(a);
      },
      (e: BondGraphRequestFailed) => {
        if (mine !== generation || e.reason === 'superseded') return;
        progress.stop();
        failed(e);
      },
    );
  }

  /** Draws an analysed graph: the only place the panel's views change. */
  function present(key: string, analysis: GraphAnalysis): void {
    analysed = analysis;
    const doc = analysis.doc;
    current = { key, doc };
    view = withMapping(analysis, targetFor(key));
    const strokes = view.causality ? new Map(view.causality.bonds.map((b) => [b.number, b.strokeAt])) : undefined;
    const shown = view;
    if (selectedElement && !doc.elements.some((e) => e.id === selectedElement)) selectedElement = undefined;
    // What marks the drawing waits for it: a large graph is drawn over several tasks.
    svg.render(doc, strokes, doc.name, () => {
      if (view !== shown) return;
      walkthrough.load(shown.steps);
      overlay.setMapping(shown.mapping, shown.problem?.message);
      svg.select(selectedElement);
      // A graph Simulate cannot run marks the element that stops it (simulateView says why).
      svg.markProblem(shown.problem?.subject ?? (shown.causality ? simulationBlocker(fileNameFor(key), shown.causality)?.subject : undefined));
    });
    notes.textContent = doc.notes;
    // A large graph's equations are typeset in a task of their own, after the drawing's first slice.
    if (doc.elements.length <= IN_PAGE_ELEMENTS) renderEquations(equations, view);
    else setTimeout(() => view === shown && renderEquations(equations, shown), 0);
    inspector.show(view, selectedElement);
    if (doc.elements.length <= IN_PAGE_ELEMENTS) editor.render(doc);
    else setTimeout(() => view === shown && editor.render(doc), 0);
    select.value = key;
    section.dataset.graphElements = String(doc.elements.length);
  }

  const problemText = () => (view?.problem ? view.problem.message : '');

  function showKey(key: string, restoring = false): void {
    const edited = key === EDITED && stored.edited;
    const target = edited ? EDITED : key;
    const doc = edited ? stored.edited!.doc : docFromGraph(key === ROAD ? roadGraph : (shipped.get(key) ?? shipped.get('fig4-15')!));
    const shownKey = key === EDITED && !stored.edited ? 'fig4-15' : target;
    analyse(
      doc,
      fileNameFor(shownKey),
      restoring && shownKey === EDITED,
      (a) => {
        // Written only when it changes: a restored 500-element graph is 100 kB to store again.
        if (stored.selected !== shownKey) {
          stored = { ...stored, selected: shownKey };
          saveStored(stored);
        }
        present(shownKey, a);
        say(problemText(), !!view?.problem);
      },
      (e) => {
        if (restoring) return dropRestored(e.message);
        if (current) select.value = current.key;
        say(`${e.message}. The graph shown is unchanged.`, true);
      },
    );
  }

  /** A saved graph that cannot be shown is forgotten, and the panel starts on the default. */
  function dropRestored(why: string): void {
    dropStoredEdit();
    stored = { selected: 'fig4-15' };
    fillSelect();
    startNotice = `The saved edited graph was dropped: ${why}. The panel shows the default graph instead.`;
    showKey('fig4-15');
    say(startNotice, true);
  }

  function storeEdited(doc: EditableDoc): void {
    const base = current?.key === EDITED ? (stored.edited?.basedOn ?? 'fig4-15') : (current?.key ?? 'fig4-15');
    stored = { selected: EDITED, edited: { basedOn: base, doc } };
    saveStored(stored);
    fillSelect();
  }

  const editedBase = () => (current?.key === EDITED ? (stored.edited?.basedOn ?? 'fig4-15') : (current?.key ?? 'fig4-15'));

  function applyEdit(doc: EditableDoc, what: string): void {
    const What = `${what[0].toUpperCase()}${what.slice(1)}`;
    analyse(
      doc,
      fileNameFor(EDITED, editedBase()),
      false,
      (a) => {
        storeEdited(doc);
        present(EDITED, { ...a, doc });
        if (view?.problem) say(`${What}; causality re-run: ${view.problem.message}`, true);
        else say(`${What}; causality re-run and equations re-derived.`);
      },
      (e) => say(`${What} ${e.reason === 'cancelled' ? 'cancelled' : 'refused'}: ${e.message}. The graph shown is unchanged.`, true),
    );
  }

  function importGraph(text: string, fileName: string): void {
    // Always in the worker: the text is a file of any size until the limits have seen it.
    analyse(
      text,
      fileName,
      true,
      (a) => {
        if (a.problem?.kind === 'parse' || !a.graph) {
          // The graph on screen (and in storage) stays as it was.
          say(`Import failed: ${a.problem?.message ?? `${fileName}: not a bond graph`}. The graph shown is unchanged.`, true);
          return;
        }
        storeEdited(a.doc);
        present(EDITED, a);
        say(`Imported ${fileName}.${view?.problem ? ` ${view.problem.message}` : ''}`, !!view?.problem);
      },
      (e) => say(`Import ${e.reason === 'cancelled' ? 'cancelled' : 'failed'}: ${e.message}. The graph shown is unchanged.`, true),
    );
  }

  function revert(): void {
    const base = stored.edited?.basedOn ?? (current?.key !== EDITED ? current?.key : undefined) ?? 'fig4-15';
    stored = { selected: base };
    saveStored(stored);
    fillSelect();
    showKey(base);
    say(`Back to the shipped ${base}.json; the edited graph is discarded.`);
  }

  select.addEventListener('change', () => showKey(select.value));
  fillSelect();
  if (loaded.dropped) {
    startNotice = `${loaded.dropped[0].toUpperCase()}${loaded.dropped.slice(1)}. The panel shows the default graph instead.`;
    // At once, not after the next analysis: the next start must not meet the refused state again.
    saveStored(stored);
  }
  const start = () => {
    // For the browser test's long-task window: the restore of a saved graph starts here.
    performance.mark('bondgraph-restore');
    showKey(stored.selected, true);
    if (startNotice) say(startNotice, true);
    ready = true;
    if (early) onStatus(early);
  };
  // A saved edited graph (possibly large) is restored once the page's own start-up has settled,
  // so the two do not add up to one slow start; the shipped graphs are shown at once.
  if (stored.selected === EDITED && typeof requestIdleCallback === 'function') requestIdleCallback(start, { timeout: 1000 });
  else start();
  cleanup.push(mountSimulateView(section, { graph: () => (current ? { doc: current.doc, fileName: fileNameFor(current.key) } : undefined), states: () => view?.stateSpace?.states, runBlocker: () => (current && view?.causality ? simulationBlocker(fileNameFor(current.key), view.causality) : undefined), svg, bus }));
}
