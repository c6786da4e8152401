/**
 * Linear analysis of the graph on screen: its modes (eigenvalues, time constants named by the
 * state each mostly moves), the transfer function from a chosen source to a chosen output as a
 * ratio of polynomials in s (numeric at once, symbolic from the symbolic worker), and its Bode
 * plot, unit-step response and pole-zero map (Plotly). On the plant's graphs (figures 4.15, 4.16)
 * the step plot also shows the C plant's own response to the same step, from two plant runs in a
 * worker (src/sim/bondgraph/simulate/plantStep.ts); elsewhere a line says why it is absent. A
 * linear graph's A, B, C, D hold at every operating point; the steady state for the sources'
 * nominal values ("value" parameters: e.g. a steady cruise) is shown when A is invertible.
 *
 * It only observes: the equations view announces each analysis on its container
 * (EQUATIONS_RENDERED), and nothing is computed while the section is closed. Bounds (stated on the
 * page): modes and plots for up to TRANSFER_LIMITS.responseStates states (O(n³) per frequency,
 * 120 frequencies), polynomials for up to leverrierStates, symbols for SYMBOLIC_LIMITS (in a worker).
 */
import { Plotly } from '../plotly.ts';
import type { NamedMode } from '../../sim/bondgraph/linearise.ts';
import type { StateSpace } from '../../sim/bondgraph/derive.ts';
import type { LinearisedGraph } from '../../sim/bondgraph/simulate/nonlinearModel.ts';
import { docToJson } from '../../sim/bondgraph/editableGraph.ts';
import { solve, SingularMatrixError } from '../../sim/bondgraph/linalg.ts';
import { deriveSymbolicInWorker } from '../../sim/bondgraph/symbolic/client.ts';
import { isPlantGraph } from '../../sim/bondgraph/simulate/plantRun.ts';
import { plantStepInWorker } from '../../sim/bondgraph/simulate/plantStepClient.ts';
import type { PlantStepReply } from '../../sim/bondgraph/simulate/plantStepProtocol.ts';
import type { ViewAnalysis } from '../../sim/bondgraph/viewAnalysis.ts';
import { fmt, h, m, minus } from './dom.ts';
import { EQUATIONS_RENDERED, renderedView } from './equationsView.ts';
import { math, numberMath, polynomialMath, treeMath } from './mathml.ts';

/**
 * The mathjs-based modules, fetched when the section is first opened: loaded with the panel they
 * would put mathjs's parse and set-up on the main thread while the page starts.
 */
async function loadAnalysis() {
  const [lin, tr, eig, proto, nl] = await Promise.all([
    import('../../sim/bondgraph/linearise.ts'),
    import('../../sim/bondgraph/transfer.ts'),
    import('../../sim/bondgraph/eigen.ts'),
    import('../../sim/bondgraph/symbolic/protocol.ts'),
    import('../../sim/bondgraph/simulate/nonlinearModel.ts'),
  ]);
  return { ...lin, ...tr, ...eig, ...proto, ...nl };
}
type Analysis = Awaited<ReturnType<typeof loadAnalysis>>;
let loaded: Promise<Analysis> | undefined;

const PLOT_CONFIG = { displaylogo: false, responsive: true };
const FREQUENCIES = 120;

/** Companion-matrix roots of a polynomial (highest power first), by eigen.ts. */
function roots(eigenvalues: Analysis['eigenvalues'], p: number[]): { re: number; im: number }[] {
  let k = 0;
  while (k < p.length - 1 && p[k] === 0) k++;
  const q = p.slice(k);
  const n = q.length - 1;
  if (n < 1) return [];
  const C = Array.from({ length: n }, (_, i) => Array.from({ length: n }, (_, j) => (i === 0 ? -q[j + 1] / q[0] : j === i - 1 ? 1 : 0)));
  return eigenvalues(C);
}

const complexText = (z: { re: number; im: number }) => (z.im === 0 ? minus(fmt(z.re, 5)) : `${minus(fmt(z.re, 5))} ${z.im < 0 ? '−' : '+'} ${fmt(Math.abs(z.im), 5)}j`);

export function mountAnalysisView(equations: HTMLElement): void {
  const body = h('div', { class: 'bg-analysis-body' });
  const details = h('details', { class: 'bg-analysis', 'data-testid': 'bg-analysis' }, h('summary', {}, 'Linear analysis: modes, transfer function, Bode, step response, poles and zeros'), body);
  // Full width below the panel's grid: the plots need the room, and a grid cell would sit under the ledger's legend.
  (equations.closest('.bg-grid') ?? equations).after(details);
  let view: ViewAnalysis | undefined = renderedView(equations);
  let drawnFor: ViewAnalysis | undefined;
  equations.addEventListener(EQUATIONS_RENDERED, (ev) => {
    view = (ev as CustomEvent<ViewAnalysis>).detail;
    if (details.open) draw();
  });
  let A: Analysis | undefined;
  // Each call of plots() numbers its drawing, so an answer for a superseded choice is dropped.
  let plotSeq = 0;
  let plantCache: { view: ViewAnalysis; key: string; reply: PlantStepReply } | undefined;
  // The operating point the user typed, for the graph on screen (a new graph forgets it).
  let userX0: number[] | undefined;
  let userX0For: ViewAnalysis['graph'];
  function linearised(v: ViewAnalysis, x0: number[] | undefined): { ok: true; value: LinearisedGraph } | { ok: false; message: string } {
    if (userX0For !== v.graph) {
      userX0For = v.graph;
      userX0 = x0 = undefined;
    }
    try {
      return { ok: true, value: A!.lineariseGraph(v.graph!, v.stateSpace!, { x0 }) };
    } catch (e) {
      return { ok: false, message: (e as Error).message };
    }
  }
  details.addEventListener('toggle', () => {
    if (!details.open) return;
    if (A) return draw();
    body.textContent = 'Loading the analysis…';
    void (loaded ??= loadAnalysis()).then((mod) => {
      A = mod;
      draw();
    });
  });

  function draw(): void {
    if (!view || view === drawnFor || !A) return;
    drawnFor = view;
    const { carriedStorages, namedModes, TRANSFER_LIMITS, hasLaws } = A;
    const derived = view.stateSpace;
    if (!derived || !view.graph) {
      body.replaceChildren(h('p', { class: 'error' }, `No linear analysis: ${view.problem?.message ?? 'the graph has no equations'}`));
      return;
    }
    const n = derived.states.length;
    if (n > TRANSFER_LIMITS.responseStates) {
      body.replaceChildren(h('p', { 'data-testid': 'bg-analysis-limit' }, `${n} states: the linear analysis is drawn for up to ${TRANSFER_LIMITS.responseStates} states (each frequency costs an n×n complex solve).`));
      return;
    }
    const graph = view.graph;
    let ss = derived;
    let about: HTMLElement;
    if (hasLaws(graph)) {
      const lin = linearised(view, userX0);
      if (!lin.ok) {
        body.replaceChildren(h('p', { class: 'error', 'data-testid': 'bg-operating-point' }, `No linearisation: ${lin.message}`));
        return;
      }
      ss = lin.value.stateSpace;
      about = linearisedNote(lin.value, (x0) => {
        userX0 = x0;
        drawnFor = undefined;
        draw();
      });
    } else about = operatingPoint(view);
    let carried = new Map<string, string[]>();
    try {
      carried = view.causality ? carriedStorages(graph, view.causality) : carried;
    } catch {
      // Only the mode names lose the note; the analysis stands.
    }
    const modes = n ? namedModes(ss.A, ss.states, ss.stateElements, graph.elements, carried) : [];
    const inputSel = h('select', { 'data-testid': 'bg-analysis-input', 'aria-label': 'Input' });
    ss.inputs.forEach((u, j) => inputSel.append(h('option', { value: j }, `${u} (${ss.inputElements[j]})`)));
    const outputSel = h('select', { 'data-testid': 'bg-analysis-output', 'aria-label': 'Output' });
    ss.outputs.forEach((y, i) => outputSel.append(h('option', { value: i }, y)));
    // The speed (a flow of the mass) is the natural first output of the plant's graphs.
    const preferred = ss.outputs.indexOf(ss === derived ? 'f7' : (derived.outputs.find((y) => ss.outputs.includes(y)) ?? 'f7'));
    if (preferred >= 0) outputSel.value = String(preferred);
    const tfBox = h('div', { class: 'bg-math-block', 'data-testid': 'bg-tf' });
    const symBox = h('div', { class: 'bg-math-block', 'data-testid': 'bg-tf-symbolic' });
    const bode = h('div', { class: 'bg-plot', 'data-testid': 'bg-bode' });
    const step = h('div', { class: 'bg-plot', 'data-testid': 'bg-step' });
    const pz = h('div', { class: 'bg-plot', 'data-testid': 'bg-pz' });
    const status = h('p', { class: 'hint', 'data-testid': 'bg-analysis-status' });
    const plantLine = h('p', { class: 'hint', 'data-testid': 'bg-plant-step' });
    body.replaceChildren(
      modesTable(modes),
      about,
      h('p', {}, h('label', { class: 'inline' }, 'From ', inputSel), ' ', h('label', { class: 'inline' }, 'to ', outputSel)),
      tfBox,
      symBox,
      bode,
      step,
      plantLine,
      pz,
      status,
    );
    const shown = view;
    const linearisedSpace = ss === derived ? undefined : ss;
    const update = () => void plots(shown, linearisedSpace, Number(inputSel.value), Number(outputSel.value), modes, { tfBox, symBox, bode, step, pz, status, plantLine });
    inputSel.addEventListener('change', update);
    outputSel.addEventListener('change', update);
    if (ss.inputs.length && ss.outputs.length) update();
    else status.textContent = 'The graph has no sources or no outputs: no transfer function.';
  }

  async function plots(
    v: ViewAnalysis,
    linearisedSpace: StateSpace | undefined,
    input: number,
    output: number,
    modes: NamedMode[],
    el: { tfBox: HTMLElement; symBox: HTMLElement; bode: HTMLElement; step: HTMLElement; pz: HTMLElement; status: HTMLElement; plantLine: HTMLElement },
  ): Promise<void> {
    const seq = ++plotSeq;
    const { TRANSFER_LIMITS, transferFunction, logspace, frequencyResponse, stepHorizon, stepResponse, eigenvalues } = A!;
    const ss = linearisedSpace ?? v.stateSpace!;
    const n = ss.states.length;
    const yName = ss.outputs[output];
    const uName = ss.inputs[input];
    let zeros: { re: number; im: number }[] = [];
    el.symBox.replaceChildren();
    delete el.symBox.dataset.ready;
    delete el.bode.dataset.drawn;
    delete el.step.dataset.plant;
    el.plantLine.textContent = '';
    if (n <= TRANSFER_LIMITS.leverrierStates) {
      const tf = transferFunction(ss.A, ss.B, ss.C, ss.D, input, output);
      zeros = roots(eigenvalues, tf.numerator);
      el.tfBox.replaceChildren(
        math(
          m('mrow', {}, m('mfrac', {}, m('mi', {}, yName), m('mi', {}, uName)), m('mo', {}, '='), m('mfrac', {}, polynomialMath(tf.numerator, numberTerm, (c) => c === 1), polynomialMath(tf.denominator, numberTerm, (c) => c === 1))),
          'block',
          `${yName}/${uName} numeric transfer function`,
        ),
      );
      if (linearisedSpace) el.symBox.textContent = 'No symbolic transfer function: the graph has nonlinear laws, and its linearisation is numeric (it holds about x₀ only).';
      else {
        el.symBox.textContent = 'Symbolic transfer function: deriving in the background…';
        void symbolic(v, input, output, el.symBox);
      }
    } else {
      el.tfBox.replaceChildren(h('p', {}, `${n} states: the polynomial form is given for up to ${TRANSFER_LIMITS.leverrierStates} states; the plots below are exact.`));
    }
    // A free mode's |λ| is round-off (1e-18 on figure 4.15), not a frequency to plot down to.
    const slow = Math.min(...modes.filter((mo) => !mo.neutral).map((mo) => mo.naturalFrequency_radps).filter((w) => w > 0), Infinity);
    const fast = Math.max(...modes.map((mo) => mo.naturalFrequency_radps), 0);
    const lo = Number.isFinite(slow) ? slow / 100 : 1e-3;
    const hi = fast > 0 ? fast * 100 : 1e3;
    const omegas = logspace(lo, Math.max(hi, lo * 10), FREQUENCIES);
    let fr;
    try {
      fr = frequencyResponse(ss.A, ss.B, ss.C, ss.D, input, output, omegas);
    } catch (e) {
      el.status.textContent = (e as Error).message;
      return;
    }
    // A free mode (λ = 0 within round-off, as namedModes decides) ramps; the decaying ones set the horizon.
    const neutral = modes.map((mo) => mo.neutral);
    const horizon = stepHorizon(modes.map((mo) => mo.timeConstant_s), 10, neutral);
    const stalled = modes.some((mo, i) => !neutral[i] && !Number.isFinite(mo.timeConstant_s));
    let sr: ReturnType<typeof stepResponse>;
    try {
      const bal = A!.balanced(ss);
      sr = stepResponse(bal.A, bal.B, bal.C, ss.D, input, horizon, 300);
    } catch (e) {
      el.status.textContent = `No step response: ${(e as Error).message}`;
      return;
    }
    el.status.textContent =
      `Bode over ${fmt(lo, 3)}–${fmt(omegas.at(-1)!, 3)} rad/s; unit step on ${uName} over ${fmt(horizon, 3)} s ` +
      (stalled || neutral.every((x) => x) ? '(a mode does not decay, so a fixed 10 s).' : neutral.some((x) => x) ? '(5 slowest decaying time constants; the free mode, λ = 0, ramps).' : '(5 slowest time constants).');
    const font = { size: 11 };
    await Plotly.react(
      el.bode,
      [
        { x: omegas, y: fr.map((p) => p.magnitude_db), name: '|G| (dB)', type: 'scatter', mode: 'lines', yaxis: 'y' },
        { x: omegas, y: fr.map((p) => p.phase_deg), name: 'phase (°)', type: 'scatter', mode: 'lines', yaxis: 'y2' },
      ],
      {
        title: { text: `Bode: ${yName}/${uName}`, font },
        xaxis: { type: 'log', title: { text: 'ω (rad/s)' } },
        yaxis: { title: { text: 'magnitude (dB)' }, domain: [0.55, 1] },
        yaxis2: { title: { text: 'phase (°)' }, domain: [0, 0.45], anchor: 'x' },
        height: 360,
        margin: { l: 60, r: 20, t: 30, b: 40 },
        showlegend: false,
      },
      PLOT_CONFIG,
    );
    const linearTrace = { x: sr.t_s, y: sr.y[output], name: `${yName} (linear model)`, type: 'scatter', mode: 'lines' } as const;
    const stepLayout = {
      title: { text: `Unit step on ${uName}: ${yName}(t) from rest`, font },
      xaxis: { title: { text: 't (s)' } },
      yaxis: { title: { text: yName } },
      height: 300,
      margin: { l: 60, r: 20, t: 30, b: 40 },
      legend: { orientation: 'h', y: -0.25 },
    } as const;
    await Plotly.react(el.step, [linearTrace], stepLayout, PLOT_CONFIG);
    void plantOverlay(v, linearisedSpace, input, output, sr.t_s, seq, el.step, el.plantLine, linearTrace, stepLayout);
    const poles = modes.map((mo) => mo.eigenvalue);
    await Plotly.react(
      el.pz,
      [
        { x: poles.map((p) => p.re), y: poles.map((p) => p.im), name: 'poles', type: 'scatter', mode: 'markers', marker: { symbol: 'x', size: 11 }, text: modes.map((mo) => mo.kind) },
        { x: zeros.map((z) => z.re), y: zeros.map((z) => z.im), name: 'zeros', type: 'scatter', mode: 'markers', marker: { symbol: 'circle-open', size: 11 } },
      ],
      { title: { text: `Poles and zeros of ${yName}/${uName}`, font }, xaxis: { title: { text: 'Re s (1/s)' }, zeroline: true }, yaxis: { title: { text: 'Im s (rad/s)' }, zeroline: true }, height: 300, margin: { l: 60, r: 20, t: 30, b: 40 } },
      PLOT_CONFIG,
    );
    el.bode.dataset.drawn = el.step.dataset.drawn = el.pz.dataset.drawn = `${input}:${output}`;
  }

  /**
   * The C plant's own response to the same step, over the linear model's (plantStep.ts, in a
   * worker), where the graph is the plant's; otherwise the line says why there is none.
   */
  async function plantOverlay(
    v: ViewAnalysis,
    linearisedSpace: StateSpace | undefined,
    input: number,
    output: number,
    t_s: number[],
    seq: number,
    stepPlot: HTMLElement,
    line: HTMLElement,
    linearTrace: object,
    layout: object,
  ): Promise<void> {
    const ss = v.stateSpace!;
    const none = (why: string) => {
      line.textContent = `No C-plant overlay: ${why}.`;
      stepPlot.dataset.plant = 'none';
    };
    if (!isPlantGraph(v.graph!)) return none("the graph is not the thesis plant's (figures 4.15 and 4.16: sources Se1, Se4, Se8, Se12 and the battery C16), the only plant run for it");
    if (linearisedSpace) return none('the graph has nonlinear laws of its own, which the C plant does not have');
    const element = ss.inputElements[input];
    const yName = ss.outputs[output];
    line.textContent = `Running the C plant twice (with and without the step on ${element})…`;
    let reply: PlantStepReply;
    const key = `${element}`;
    if (plantCache?.view === v && plantCache.key === key) reply = plantCache.reply;
    else {
      reply = await plantStepInWorker(docToJson(v.doc), v.graph!.fileName, element, t_s, ss.outputs);
      if (!reply.ok && reply.reason === 'superseded') return;
      plantCache = { view: v, key, reply };
    }
    if (seq !== plotSeq) return;
    if (!reply.ok) return none(reply.reason);
    const r = reply.result;
    const y = r.y[yName];
    if (!y) return none(`the plant has no output matching ${yName}`);
    await Plotly.react(
      stepPlot,
      [linearTrace, { x: r.t_s, y, name: `${yName} (C plant: Δ${yName}/δ)`, type: 'scatter', mode: 'lines', line: { dash: 'dot', width: 3 } }],
      layout,
      PLOT_CONFIG,
    );
    if (seq !== plotSeq) return;
    stepPlot.dataset.plant = 'drawn';
    line.textContent =
      `Dotted: the C plant (thesis variant, this graph's parameters) run from ${r.operatingPoint}, once as it is and once with ${element} raised by δ = ${fmt(r.size, 3)} ${r.unit} (${r.posed}); ` +
      `plotted is the difference over δ. Linear while the bike moves forward with the current unclamped, so it lies on the linear model's curve.` +
      (r.leftLinear ? ` Warning: at t = ${fmt(r.leftLinear.t_s, 4)} s ${r.leftLinear.why}, so from there the plant is not linear in this step and the curves part.` : '') +
      ` ${fmt(reply.cpu_ms, 3)} ms in a worker.`;
    line.classList.toggle('warning', r.leftLinear !== undefined);
  }

  async function symbolic(v: ViewAnalysis, input: number, output: number, box: HTMLElement): Promise<void> {
    const reply = await deriveSymbolicInWorker(docToJson(v.doc), v.graph!.fileName, [[input, output]]);
    if (view !== v && drawnFor !== v) return;
    if (!reply.ok) {
      if (reply.error !== 'superseded') box.textContent = `No symbolic transfer function: ${reply.error}`;
      return;
    }
    const t = reply.transfers?.[0];
    if (!t || t.error) {
      box.textContent = `No symbolic transfer function: ${t?.error ?? 'not computed'}`;
      return;
    }
    const tf = A!.reviveTransfer(t);
    const names = new Map((reply.parameters ?? []).map((p) => [p.name, p.symbol]));
    const coef = (c: (typeof tf.numerator)[number]) => (c.type === 'ConstantNode' && Number(c.toString()) === 0 ? undefined : treeMath(c as never, (k) => names.get(k)));
    const ss = v.stateSpace!;
    box.replaceChildren(
      math(
        m('mrow', {}, m('mfrac', {}, m('mi', {}, ss.outputs[output]), m('mi', {}, ss.inputs[input])), m('mo', {}, '='), m('mfrac', {}, polynomialMath(tf.numerator, coef, oneNode), polynomialMath(tf.denominator, coef, oneNode))),
        'block',
        'symbolic transfer function',
      ),
      h('span', { class: 'hint' }, ` in symbols (mathjs rationalize), ${fmt(reply.cpu_ms ?? 0, 3)} ms in the worker`),
    );
    box.dataset.ready = `${input}:${output}`;
  }
}

const numberTerm = (c: number) => (c === 0 ? undefined : numberMath(c));
const oneNode = (c: { type: string; toString(): string }) => c.type === 'ConstantNode' && c.toString() === '1';

function modesTable(modes: NamedMode[]): HTMLElement {
  if (!modes.length) return h('p', {}, 'No states: the graph is purely algebraic, it has no modes.');
  const table = h(
    'table',
    { class: 'bg-modes', 'data-testid': 'bg-modes' },
    h('thead', {}, h('tr', {}, h('th', {}, 'eigenvalue λ (1/s)'), h('th', {}, 'time constant τ'), h('th', {}, 'ωn (rad/s)'), h('th', {}, 'ζ'), h('th', {}, 'what it is'))),
  );
  const tbody = h('tbody');
  for (const mo of modes) {
    tbody.append(
      h(
        'tr',
        {},
        h('td', {}, complexText(mo.eigenvalue)),
        h('td', {}, Number.isFinite(mo.timeConstant_s) ? `${fmt(mo.timeConstant_s, 4)} s` : '—'),
        h('td', {}, fmt(mo.naturalFrequency_radps, 4)),
        h('td', {}, Number.isFinite(mo.dampingRatio) ? fmt(mo.dampingRatio, 3) : '—'),
        h('td', {}, `${mo.kind}, mostly ${mo.state}${mo.carries.length ? `, carrying ${mo.carries.join(', ')} (derivative causality)` : ''}`),
      ),
    );
  }
  table.append(tbody);
  return table;
}

/** The steady state for the sources' nominal values, when A is invertible (a linear graph is its own linearisation). */
function operatingPoint(v: ViewAnalysis): HTMLElement {
  const ss = v.stateSpace!;
  const graph = v.graph!;
  const u = ss.inputElements.map((id) => graph.elements.find((e) => e.id === id)?.parameters.value ?? 0);
  const p = h('p', { class: 'hint', 'data-testid': 'bg-operating-point' }, 'The graph is linear, so A, B, C, D are its linearisation about every operating point. ');
  if (!ss.states.length) return p;
  try {
    const x = solve(ss.A, ss.B.map((row) => [-row.reduce((s, b, j) => s + b * u[j], 0)]), 1).map((r) => r[0]);
    p.append(`Steady state for the sources' nominal values (${ss.inputs.map((n, j) => `${n} = ${fmt(u[j], 4)}`).join(', ') || 'none'}): ${ss.states.map((s, i) => `${s} = ${fmt(x[i], 5)}`).join(', ')}.`);
  } catch (e) {
    if (!(e instanceof SingularMatrixError)) throw e;
    p.append('A is singular (a free mode, λ = 0), so the steady state is not unique: it depends on where the run starts.');
  }
  return p;
}

/**
 * "Linearised about x0 = ...": where the operating point came from (steady state for the file's
 * sources at t0, or the user's), the kinks, and a field to give another x0.
 */
function linearisedNote(lin: LinearisedGraph, relinearise: (x0: number[] | undefined) => void): HTMLElement {
  const ss = lin.stateSpace;
  const pairs = (names: string[], values: number[]) => names.map((s, i) => `${s} = ${minus(fmt(values[i], 6))}`).join(', ');
  const p = h('div', { class: 'hint', 'data-testid': 'bg-operating-point' });
  const where = lin.steady
    ? lin.steady.converged
      ? `the steady state for the file's sources at t = ${fmt(lin.t0_s, 4)} s (${pairs(ss.inputElements, lin.u0) || 'no sources'}), found in ${lin.steady.iterations} Newton steps`
      : `the file's initial state: no steady state was found for the sources at t = ${fmt(lin.t0_s, 4)} s (residual ${fmt(lin.steady.residual, 3)}${lin.steady.held.length ? `; ${lin.steady.held.join(', ')} held, nothing restores them` : ''}), so A, B describe the motion through this point`
    : `the state you gave, with the sources at t = ${fmt(lin.t0_s, 4)} s (${pairs(ss.inputElements, lin.u0) || 'no sources'})`;
  p.append(
    h('p', { 'data-testid': 'bg-linearised-about' }, `The graph has nonlinear laws: modes, transfer functions and plots are of its linearisation about x0 = (${pairs(ss.states, lin.x0)}), ${where}.`),
  );
  if (lin.kinks.length) {
    p.append(
      h('p', { class: 'warning', 'data-testid': 'bg-kinks' }, `A law has a kink or jump at x0 in ${lin.kinks.join(', ')}: the slopes there are central differences across it, not derivatives, and the linear model holds on neither side.`),
    );
  }
  if (lin.steady?.held.length && lin.steady.converged) p.append(h('p', {}, `${lin.steady.held.join(', ')}: nothing restores them, so they are held at their start.`));
  const input = h('input', { type: 'text', size: 40, 'aria-label': 'Operating point x0', 'data-testid': 'bg-x0', value: lin.x0.map((v) => String(v)).join(', ') }) as HTMLInputElement;
  const message = h('span', { class: 'error', 'data-testid': 'bg-x0-error' });
  const apply = h('button', { type: 'button' }, 'Linearise here');
  const steady = h('button', { type: 'button' }, 'Steady state');
  apply.addEventListener('click', () => {
    const parts = input.value.split(/[,\s]+/).filter((t) => t !== '');
    const x = parts.map(Number);
    if (parts.length !== ss.states.length || x.some((v) => !Number.isFinite(v))) {
      message.textContent = ` Give ${ss.states.length} numbers (${ss.states.join(', ')}), separated by commas.`;
      return;
    }
    relinearise(x);
  });
  steady.addEventListener('click', () => relinearise(undefined));
  p.append(h('p', {}, h('label', { class: 'inline' }, `x0 (${ss.states.join(', ')}) `, input), ' ', apply, ' ', steady, message));
  return p;
}

