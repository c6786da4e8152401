/**
 * The panel's Simulate section: runs the graph on screen (shipped, edited or imported) in the
 * bond-graph worker (src/sim/bondgraph/simulate), with a progress line and Cancel; shows the bonds'
 * efforts, flows and powers live on the drawing as the run advances (a LiveOverlay fed by the
 * worker's progress instead of the plant), then the states over time (Plotly), the final values,
 * and whether the energy ledger closes. A refusal names the element and marks it on the drawing.
 * Export writes the same run as a Python (SciPy) or GNU Octave / MATLAB script (one .m file runs in both).
 *
 * Sources: each of the graph's sources gets a signal (constant, step, ramp, sine, table, or a plant
 * output recorded from the ride on the dashboard; before a ride is recorded, such a source holds the
 * level ride's effort, withoutRide in plantRun.ts, said in one line). Initial states and the end time are inputs too.
 * The view only observes: nothing here changes the graph or the ride.
 */
import { Plotly } from '../plotly.ts';
import type { EditableDoc } from '../../sim/bondgraph/editableGraph.ts';
import { PLANT_BOND_DOMAIN, type LiveMapping } from '../../sim/bondgraph/plantBonds.ts';
import { isPlantGraph, withoutRide } from '../../sim/bondgraph/simulate/plantRun.ts';
import type { SimulationBlocker } from '../../sim/bondgraph/simulate/blocker.ts';
import type { SourceSignal } from '../../sim/bondgraph/types.ts';
import { OUTPUTS } from '../../sim/plantLayout.generated.ts';
import { outputId } from '../../sim/plant.ts';
import { BondGraphClient, BondGraphRequestFailed } from '../../sim/worker/bondGraphClient.ts';
import type { WireSimulateOptions, WireSimulation } from '../../sim/worker/bondGraphProtocol.ts';
import type { RideObservers } from '../snapshotBus.ts';
import { parseDecimal, type DecimalResult } from '../decimalText.ts';
import { fmt, h, minus } from './dom.ts';
import { LiveOverlay } from './liveOverlay.ts';
import type { BondGraphSvg } from './svgView.ts';

export interface SimulateHost {
  /** The graph on screen and the name to report it by; undefined before one is shown. */
  graph(): { doc: EditableDoc; fileName: string } | undefined;
  svg: BondGraphSvg;
  /** The states of the graph on screen (integral-causality storages), for the initial-states hint. */
  states?(): readonly string[] | undefined;
  /** Why the graph on screen cannot be simulated at all (its causality), before any run. */
  runBlocker?(): SimulationBlocker | undefined;
  /** The page's ride, for plant-output sources. */
  bus: RideObservers;
}

const KINDS = ['constant', 'step', 'ramp', 'sine', 'table', 'plant'] as const;
type Kind = (typeof KINDS)[number];
const FIELDS: Record<Exclude<Kind, 'table' | 'plant'>, [string, string][]> = {
  constant: [['value', 'value']],
  step: [['at_s', 'at (s)'], ['before', 'before'], ['after', 'after']],
  ramp: [['at_s', 'from (s)'], ['start', 'start'], ['slope_per_s', 'slope (/s)']],
  sine: [['amplitude', 'amplitude'], ['frequency_hz', 'frequency (Hz)'], ['offset', 'offset']],
};
/** The ride is recorded for plant sources at most this many rows (thinned by half when full). */
const RIDE_ROWS = 8_000;
/** Graphs with more bonds than this show the run on the drawing only, repainted at most once a second. */
const LIVE_TABLE_BONDS = 100;
const LIVE_PAINT_MS = { small: 100, large: 1000 };
/** States drawn in the plot. */
const PLOTTED = 8;
/** Samples a run keeps for the plot. */
const SAMPLES = 1_000;

let messageIds = 0;

/** Plant outputs a source may replay: every bond effort and flow of the thesis plant. */
const PLANT_COLUMNS = (OUTPUTS as readonly string[]).filter((o) => /^[ef]\d+$/.test(o));

/** Mounts the Simulate section; the returned function stops its worker and observers. */
export function mountSimulateView(section: HTMLElement, host: SimulateHost): () => void {
  const client = new BondGraphClient();
  const tEnd = h('input', { type: 'text', inputmode: 'decimal', size: 10, value: '10', 'data-testid': 'bg-sim-tend', 'aria-label': 'End time (s)' });
  const initial = h('input', { type: 'text', size: 28, placeholder: 'NAME=value, e.g. p2=0', 'data-testid': 'bg-sim-initial', 'aria-label': 'Initial states' });
  const sourcesBox = h('div', { class: 'bg-sim-sources', 'data-testid': 'bg-sim-sources' });
  const run = h('button', { type: 'button', 'data-testid': 'bg-sim-run' }, 'Run');
  const cancel = h('button', { type: 'button', class: 'secondary', 'data-testid': 'bg-sim-cancel', disabled: '' }, 'Cancel');
  const exportPy = h('button', { type: 'button', class: 'secondary', 'data-testid': 'bg-sim-export-python' }, 'Export Python');
  const exportM = h('button', { type: 'button', class: 'secondary', 'data-testid': 'bg-sim-export-octave', title: 'A .m script for GNU Octave or MATLAB (R2016b+)' }, 'Export Octave / MATLAB');
  const bar = h('progress', { max: '1', value: '0', 'data-testid': 'bg-sim-bar' });
  const progress = h('span', { 'data-testid': 'bg-sim-progress', role: 'status' });
  const message = h('p', { class: 'bg-message', 'data-testid': 'bg-sim-message', role: 'alert' });
  const ledger = h('p', { class: 'hint', 'data-testid': 'bg-sim-ledger' });
  const rideNote = h('p', { class: 'hint', 'data-testid': 'bg-sim-ride-note' });
  const finals = h('table', { class: 'bg-live-table', 'data-testid': 'bg-sim-final' });
  const plot = h('div', { class: 'bg-sim-plot', 'data-testid': 'bg-sim-plot' });
  const overlay = new LiveOverlay(host.svg);
  // The bond-value table of a large graph is hundreds of rows rebuilt four times a second: the
  // drawing carries the values (and their tooltips), the table is kept for graphs up to LIVE_TABLE_BONDS.
  const liveTable = h('div', { class: 'bg-live' });
  // The field a refusal marked, and the run whose bonds are on the drawing.
  let marked: HTMLElement | undefined;
  let live: { numbers: number[]; mapping: LiveMapping } | undefined;
  const el = h(
    'section',
    { class: 'bg-simulate', 'data-testid': 'bg-simulate', 'aria-label': 'Simulate the graph' },
    h('h3', {}, 'Simulate'),
    h(
      'p',
      { class: 'hint' },
      'Runs the graph on screen with an adaptive Dormand–Prince 5(4) integrator in a worker: nonlinear laws as written on the elements, storages in derivative causality eliminated as in the equations. A source can replay a plant output recorded from the ride on the dashboard.',
    ),
    h('div', { class: 'bg-sim-row' }, h('label', { class: 'inline' }, 'End time (s) ', tEnd), ' ', h('label', { class: 'inline' }, 'Initial states ', initial)),
    sourcesBox,
    h('div', { class: 'bg-sim-row' }, run, ' ', cancel, ' ', bar, ' ', progress, ' ', exportPy, ' ', exportM),
    message,
    rideNote,
    ledger,
    plot,
    h('div', { class: 'bg-grid' }, finals, liveTable),
  );
  section.append(el);

  // The ride, for plant sources: time and every plant bond variable, thinned to a bounded table.
  const ride = { t_s: [] as number[], columns: Object.fromEntries(PLANT_COLUMNS.map((c) => [c, [] as number[]])) as Record<string, number[]> };
  const timeId = outputId('time_s');
  const colIds = PLANT_COLUMNS.map((c) => outputId(c as never));
  const offSnapshots = host.bus.observeSnapshots((snap) => {
    const t = snap.outputs[timeId];
    const last = ride.t_s[ride.t_s.length - 1];
    if (last !== undefined && !(t > last)) {
      if (t < last) for (const a of [ride.t_s, ...Object.values(ride.columns)]) a.length = 0; // a new ride
      else return;
    }
    ride.t_s.push(t);
    PLANT_COLUMNS.forEach((c, k) => ride.columns[c].push(snap.outputs[colIds[k]]));
    if (ride.t_s.length >= RIDE_ROWS) {
      for (const a of [ride.t_s, ...Object.values(ride.columns)]) {
        let j = 0;
        for (let i = 0; i < a.length; i += 2) a[j++] = a[i];
        a.length = j;
      }
    }
  });

  let shownFor: EditableDoc | undefined;
  let blocked: SimulationBlocker | undefined;
  let shownName: string | undefined;
  const rows = new Map<string, { kind: HTMLSelectElement; inputs: Map<string, HTMLInputElement>; table: HTMLTextAreaElement; column: HTMLSelectElement; box: HTMLElement }>();

  /** Rebuilds the source rows when the graph changes, keeping what the user typed for ids that stay. */
  function refresh(): void {
    const g = host.graph();
    if (!g || g.doc === shownFor) return;
    // A run's results belong to the graph it ran: another graph, or this one edited, starts blank.
    if (shownFor) {
      clearResults();
      unmark();
      message.textContent = '';
      message.classList.remove('error');
      delete el.dataset.state;
    }
    shownFor = g.doc;
    // A graph the simulator can only refuse (an algebraic loop, a causal conflict) says so here, and
    // Run stays off for it, instead of offering a run that fails.
    blocked = host.runBlocker?.();
    if (blocked) {
      message.textContent = `Run is off for this graph. ${blocked.message}.`;
      message.classList.add('error');
      host.svg.markProblem(blocked.subject);
      el.dataset.state = 'blocked';
    }
    if (el.dataset.state !== 'running') run.disabled = !!blocked;
    exportPy.disabled = exportM.disabled = !!blocked;
    if (g.doc.simulation?.t_end_s) tEnd.value = String(g.doc.simulation.t_end_s);
    // Another graph has other states: its own initial values (the plant's graphs start at the
    // thesis's 50 V), not the previous graph's. The same graph edited keeps what was typed.
    // The hint names this graph's states (figure 4.15's p3, q16 are no state of the DC motor).
    const states = host.states?.() ?? [];
    initial.placeholder = states.length ? states.slice(0, 3).map((x) => `${x}=0`).join(', ') + (states.length > 3 ? ', …' : '') : 'no states';
    const sameGraph = shownName === g.fileName;
    shownName = g.fileName;
    if (!sameGraph) {
      if (g.doc.simulation?.initial) initial.value = Object.entries(g.doc.simulation.initial).map(([k, v]) => `${k}=${v}`).join(', ');
      else if (isPlant(g.doc)) initial.value = `q16=${50 * g.doc.elements.find((e) => e.id === 'C16')!.parameters.capacitance}`;
      else initial.value = '';
    }
    const sources = g.doc.elements.filter((e) => e.type === 'Se' || e.type === 'MSe' || e.type === 'Sf');
    const keep = new Map(rows);
    rows.clear();
    sourcesBox.replaceChildren(
      h('p', { class: 'hint' }, sources.length ? 'Sources:' : 'The graph has no sources: it runs from its initial states.'),
      ...sources.map((e) => {
        const old = keep.get(e.id);
        if (old) {
          rows.set(e.id, old);
          return old.box;
        }
        const kind = h('select', { 'data-testid': `bg-sim-kind-${e.id}`, 'aria-label': `Signal of ${e.id}` }, ...KINDS.map((k) => h('option', { value: k }, k)));
        const inputs = new Map<string, HTMLInputElement>();
        const fields = h('span', {});
        const table = h('textarea', { rows: 2, cols: 24, placeholder: 't, value per line', 'data-testid': `bg-sim-table-${e.id}` });
        const column = h('select', { 'data-testid': `bg-sim-column-${e.id}` }, ...PLANT_COLUMNS.map((c) => h('option', { value: c }, c)));
        const sig = e.law ? undefined : e.source;
        const draw = () => {
          const k = kind.value as Kind;
          if (k === 'table') fields.replaceChildren(table);
          else if (k === 'plant') fields.replaceChildren(column, ' from the ride');
          else {
            fields.replaceChildren(
              ...FIELDS[k].flatMap(([name, label]) => {
                const input = inputs.get(`${k}.${name}`) ?? h('input', { type: 'text', inputmode: 'decimal', size: 9, value: '0', 'data-testid': `bg-sim-${e.id}-${name}`, 'aria-label': `${e.id} ${label}` });
                inputs.set(`${k}.${name}`, input);
                return [h('label', { class: 'inline' }, ` ${label} `, input)];
              }),
            );
          }
        };
        if (sig) {
          kind.value = sig.kind;
          draw();
          if (sig.kind === 'table') table.value = sig.t_s.map((t, i) => `${t}, ${sig.values[i]}`).join('\n');
          else if (sig.kind === 'plant') column.value = sig.output;
          else for (const [name] of FIELDS[sig.kind]) inputs.get(`${sig.kind}.${name}`)!.value = String((sig as Record<string, unknown>)[name] ?? 0);
        } else {
          if (isPlant(g.doc) && /^Se(1|4|8|12)$/.test(e.id)) {
            kind.value = 'plant';
            column.value = `e${e.id.slice(2)}`;
          }
          draw();
          if (kind.value === 'constant') inputs.get('constant.value')!.value = String(e.parameters.value ?? 0);
        }
        kind.addEventListener('change', draw);
        const box = h('div', { class: 'bg-sim-source', 'data-source': e.id }, h('span', {}, `${e.id}${e.label ? ` (${e.label})` : ''}: `), e.law ? h('span', {}, `its law, ${e.law}`) : kind, e.law ? '' : fields);
        rows.set(e.id, { kind, inputs, table, column, box });
        return box;
      }),
    );
  }
  // The panel redraws when it shows another graph or an edit: the source rows follow.
  const sectionChanges = new MutationObserver(() => refresh());
  sectionChanges.observe(section, { childList: true, subtree: true });
  refresh();

  /**
   * A field's number, or why it is none. The fields are text, read whole by parseDecimal: a number
   * input would hand "12,5" over as 125 and "abc" as "" (then Number("") = 0), so the run would use
   * a value the field does not show. An empty field is refused, not taken as 0.
   */
  const numberIn = (input: HTMLInputElement): DecimalResult => parseDecimal(input.value, navigator.language);
  const why = (r: DecimalResult & { ok: false }) => (r.reason === 'empty' ? 'empty (give a number; an empty field is not taken as 0)' : r.reason);

  /** The run's options from the form, or a message naming the field that is wrong (and the field). */
  function options(): (WireSimulateOptions & { rideNote?: string }) | { problem: string; field: HTMLElement } {
    const t = numberIn(tEnd);
    if (!t.ok) return { problem: `End time: ${why(t)}`, field: tEnd };
    if (!(t.value > 0) || !Number.isFinite(t.value)) return { problem: `End time must be a positive number of seconds (got "${tEnd.value}")`, field: tEnd };
    const init: Record<string, number> = {};
    for (const part of initial.value.split(/[,;\s]+/).filter(Boolean)) {
      const m = /^([pq]\d+)=(.+)$/.exec(part);
      if (!m || !Number.isFinite(Number(m[2]))) return { problem: `Initial states: "${part}" is not NAME=number (e.g. ${initial.placeholder.includes('=') ? initial.placeholder.split(',')[0] : 'p2=0'})`, field: initial };
      init[m[1]] = Number(m[2]);
    }
    const sources: Record<string, SourceSignal> = {};
    let usesRide = false;
    for (const [id, r] of rows) {
      if (!r.box.isConnected || !r.kind.isConnected) continue;
      const k = r.kind.value as Kind;
      if (k === 'table') {
        const pts = r.table.value.split('\n').map((l) => l.trim()).filter(Boolean).map((l) => l.split(/[,;\s]+/).map(Number));
        if (!pts.length || pts.some((p) => p.length !== 2 || !p.every(Number.isFinite))) return { problem: `Source ${id}: each table line is "t, value"`, field: r.table };
        sources[id] = { kind: 'table', t_s: pts.map((p) => p[0]), values: pts.map((p) => p[1]) };
      } else if (k === 'plant') {
        usesRide = true;
        sources[id] = { kind: 'plant', output: r.column.value };
      } else {
        const v: Record<string, number> = {};
        for (const [name, label] of FIELDS[k]) {
          const input = r.inputs.get(`${k}.${name}`)!;
          const x = numberIn(input);
          if (!x.ok) return { problem: `Source ${id}, ${label}: ${why(x)}`, field: input };
          if (!Number.isFinite(x.value)) return { problem: `Source ${id}, ${label}: "${input.value.trim()}" is not a finite number`, field: input };
          v[name] = x.value;
        }
        sources[id] = { kind: k, ...v } as SourceSignal;
      }
    }
    // A student opening the view first gets a run: the plant sources hold the level ride's efforts, said so beside the result.
    if (usesRide && ride.t_s.length < 2) {
      const g = host.graph();
      const held = withoutRide(g?.doc ?? { elements: [] }, sources);
      return { t_end_s: t.value, initial: init, sources: held.sources, samples: SAMPLES, rideNote: held.note };
    }
    return {
      t_end_s: t.value,
      initial: init,
      sources,
      samples: SAMPLES,
      ...(usesRide ? { plant: { t_s: [...ride.t_s].map((x) => x - ride.t_s[0]), columns: ride.columns } } : {}),
    };
  }

  /** A form value refused: said in the message, and the field that holds it marked and focused. */
  function unmark(): void {
    marked?.removeAttribute('aria-invalid');
    marked?.removeAttribute('aria-describedby');
    marked = undefined;
  }
  function refuse({ problem, field }: { problem: string; field: HTMLElement }): void {
    unmark();
    message.textContent = problem;
    message.classList.add('error');
    el.dataset.state = 'refused';
    field.setAttribute('aria-invalid', 'true');
    if (!message.id) message.id = `bg-sim-message-${++messageIds}`;
    field.setAttribute('aria-describedby', message.id);
    marked = field;
    field.focus();
  }
  // Editing the field that was refused clears its mark; the message stays until the next Run.
  el.addEventListener('input', (e) => {
    if (e.target === marked) unmark();
  });

  /** Final values, ledger line, ride note and plot of the last run: gone when they are not this graph's. */
  function clearResults(): void {
    finals.replaceChildren();
    ledger.textContent = '';
    ledger.classList.remove('error');
    delete ledger.dataset.residualRel;
    rideNote.textContent = '';
    progress.textContent = '';
    bar.value = 0;
    live = undefined;
    liveTable.replaceChildren();
    Plotly.purge(plot);
    plot.replaceChildren();
  }

  function fail(e: unknown): void {
    const err = e as BondGraphRequestFailed;
    if (err.reason === 'superseded') return;
    message.textContent = err.reason === 'cancelled' ? 'Simulation cancelled.' : err.message;
    message.classList.toggle('error', err.reason !== 'cancelled');
    host.svg.markProblem(err.subject);
    el.dataset.state = err.reason === 'cancelled' ? 'cancelled' : 'failed';
  }

  run.addEventListener('click', () => {
    refresh();
    const g = host.graph();
    if (!g) return;
    const opt = options();
    if ('problem' in opt) return refuse(opt);
    unmark();
    message.textContent = '';
    message.classList.remove('error');
    const { rideNote: note, ...wire } = opt;
    rideNote.textContent = note ?? '';
    host.svg.markProblem(undefined);
    el.dataset.state = 'running';
    run.disabled = true;
    cancel.disabled = false;
    bar.value = 0;
    progress.textContent = 'starting…';
    const plant = isPlant(g.doc);
    const numbers = g.doc.bonds.map((b) => b.number).sort((a, b) => a - b);
    const base = OUTPUTS.length;
    const mapping: LiveMapping = {
      live: true,
      signs: new Map(numbers.map((k) => [k, { effort: 1, flow: 1 }])),
      reversed: [],
      source: (v) => new Map(numbers.map((k, i) => [k, { effort: v[base + 2 * i], flow: v[base + 2 * i + 1] }])),
      domainOf: (k) => (plant ? PLANT_BOND_DOMAIN[k] : undefined),
    };
    live = { numbers, mapping };
    const large = numbers.length > LIVE_TABLE_BONDS;
    liveTable.replaceChildren(...(large ? [h('p', { class: 'hint' }, `${numbers.length} bonds: their values are on the drawing (hover a bond), not in a table.`)] : [overlay.table]));
    paintEvery_ms = large ? LIVE_PAINT_MS.large : LIVE_PAINT_MS.small;
    lastPaint = -Infinity;
    overlay.setMapping(mapping);
    client
      .simulate(g.doc, g.fileName, wire, {
        onProgress: (p) => {
          bar.value = p.t_s / p.t_end_s;
          progress.textContent = `t = ${fmt(p.t_s, 4)} of ${fmt(p.t_end_s)} s, ${p.steps.toLocaleString('en-US')} steps`;
          showBonds(p.t_s, p.effort, p.flow);
        },
      })
      .then(
        (r) => show(r),
        (e: unknown) => {
          if ((e as BondGraphRequestFailed).reason === 'superseded') return;
          // The results shown were another run's: they go, and the bar says how this one ended.
          clearResults();
          progress.textContent = (e as BondGraphRequestFailed).reason === 'cancelled' ? 'cancelled' : 'failed';
          fail(e);
        },
      )
      .finally(() => {
        run.disabled = !!blocked;
        cancel.disabled = true;
      });
  });
  cancel.addEventListener('click', () => client.cancel());

  let paintEvery_ms = LIVE_PAINT_MS.small;
  let lastPaint = -Infinity;
  function showBonds(t: number, effort: ArrayLike<number>, flow: ArrayLike<number>, final = false): void {
    if (!live) return;
    el.dataset.liveTimeS = String(t);
    const now = performance.now();
    if (!final && now - lastPaint < paintEvery_ms) return;
    lastPaint = now;
    const v = new Float64Array(OUTPUTS.length + 2 * effort.length);
    v[timeId] = t;
    for (let i = 0; i < effort.length; i++) {
      v[OUTPUTS.length + 2 * i] = effort[i];
      v[OUTPUTS.length + 2 * i + 1] = flow[i];
    }
    overlay.onSnapshot(v);
  }

  function show(r: WireSimulation): void {
    bar.value = 1;
    progress.textContent = `done: t = ${fmt(r.t_end_s)} s, ${r.stats.accepted.toLocaleString('en-US')} steps (${r.stats.rejected} rejected)`;
    // The final drawing and the plot each in a task of their own, after the numbers.
    setTimeout(() => showBonds(r.t_end_s, r.final.effort, r.final.flow, true), 0);
    const L = r.ledger;
    const closes = L.residualRel < 1e-6;
    ledger.textContent =
      `Energy ledger: sources delivered ${minus(fmt(L.sourcesTotal_j, 5))} J = dissipated ${minus(fmt(L.dissipatedTotal_j, 5))} J + stored ${minus(fmt(L.storedTotal_j, 5))} J; ` +
      `residual ${minus(L.residual_j.toExponential(2))} J (${L.residualRel.toExponential(1)} of the largest term): ${closes ? 'it closes' : 'it does NOT close (the run is not to be trusted)'}.`;
    ledger.dataset.residualRel = String(L.residualRel);
    ledger.classList.toggle('error', !closes);
    finals.replaceChildren(
      h('caption', {}, `Final values at t = ${fmt(r.t_end_s)} s`),
      h('tr', {}, h('th', {}, 'name'), h('th', {}, 'value')),
      ...[...Object.entries(r.final.states), ...Object.entries(r.final.outputs).filter(([k]) => !(k in r.final.states)), ...(r.final.voltage_v !== undefined ? [['C16 voltage (V)', r.final.voltage_v] as [string, number]] : [])].map(([k, v]) =>
        h('tr', { 'data-name': k, 'data-value': String(v) }, h('td', {}, k), h('td', {}, minus(fmt(v, 6)))),
      ),
    );
    // At most PLOTTED states: a plot of 75 lines is unreadable, and drawing it is a long task.
    const traces = r.states.slice(0, PLOTTED).map((name, i) => ({ x: r.t_s, y: r.stateSeries[i], name, type: 'scatter' as const, mode: 'lines' as const }));
    const title = r.states.length > PLOTTED ? `States of ${r.name} (the first ${PLOTTED} of ${r.states.length})` : `States of ${r.name}`;
    setTimeout(() => void Plotly.react(plot, traces, { title: { text: title }, xaxis: { title: { text: 't (s)' } }, height: 320, margin: { t: 40, r: 10, b: 40, l: 60 } }, { displaylogo: false, responsive: true }).then(() => {
      el.dataset.state = 'done';
    }), 0);
  }

  async function doExport(format: 'python' | 'octave'): Promise<void> {
    const g = host.graph();
    if (!g) return;
    const opt = options();
    if ('problem' in opt) return refuse(opt);
    try {
      const { rideNote: _note, ...wire } = opt;
      const text = await new BondGraphClient().exportScript(g.doc, g.fileName, format, wire);
      const name = `${g.fileName.replace(/\.json$|\s.*$/g, '') || 'graph'}.${format === 'python' ? 'py' : 'm'}`;
      const a = h('a', { href: URL.createObjectURL(new Blob([text], { type: 'text/plain' })), download: name, 'data-testid': 'bg-sim-export-link' });
      el.dataset.exported = name;
      a.click();
      setTimeout(() => URL.revokeObjectURL(a.href), 1000);
    } catch (e) {
      fail(e);
    }
  }
  exportPy.addEventListener('click', () => void doExport('python'));
  exportM.addEventListener('click', () => void doExport('octave'));
  return () => {
    offSnapshots();
    sectionChanges.disconnect();
    client.dispose();
  };
}

const isPlant = (doc: EditableDoc) => isPlantGraph(doc);
