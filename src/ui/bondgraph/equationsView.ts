/**
 * The derived equations on the page in MathML: the causal equations with parameter symbols
 * (what the derivation solves, in the direction the strokes give), the parameter values, and
 * ẋ = A·x + B·u, y = C·x + D·u with their numbers, as matrices and row by row, and beside them the
 * same equations in symbols (computed in the symbolic worker when that section is opened).
 * Entries that are round-off of an exact 0 are shown as 0 (symbolic/snap.ts states the tolerance).
 * Each render is announced on the container (EQUATIONS_RENDERED) for the analysis view.
 */
import { docToJson } from '../../sim/bondgraph/editableGraph.ts';
import type { StateSpace } from '../../sim/bondgraph/derive.ts';
import { variable, type Equation } from '../../sim/bondgraph/equationTerms.ts';
import { deriveSymbolicInWorker } from '../../sim/bondgraph/symbolic/client.ts';
import { ROUND_OFF_TOLERANCE, snapRoundOff } from '../../sim/bondgraph/symbolic/snap.ts';
import { SYMBOLIC_LIMITS } from '../../sim/bondgraph/symbolic/limits.ts';
import { causalEquations } from '../../sim/bondgraph/laws.ts';
import { outputEquationRows, stateEquationRows } from '../../sim/bondgraph/stateRows.ts';
import type { ViewAnalysis } from '../../sim/bondgraph/viewAnalysis.ts';
import { appendInChunks } from './chunked.ts';
import { fmt, h, m } from './dom.ts';
import { columnMath, equationRow, exprMath, math, matrixMath, numberMath, treeMath } from './mathml.ts';

/** Dispatched on the equations container after each render, detail: the ViewAnalysis shown. */
export const EQUATIONS_RENDERED = 'bg-equations-rendered';

/** A, B, C, D with round-off zeros snapped, and how many entries that touched. */
function snapped(ss: StateSpace): { ss: StateSpace; count: number; largest: number } {
  let count = 0;
  let largest = 0;
  const fix = (a: number[][]) => {
    const r = snapRoundOff(a);
    count += r.snapped.length;
    for (const x of r.snapped) largest = Math.max(largest, Math.abs(x.value));
    return r.matrix;
  };
  return { ss: { ...ss, A: fix(ss.A), B: fix(ss.B), C: fix(ss.C), D: fix(ss.D), effectiveInertia: fix(ss.effectiveInertia) }, count, largest };
}

const isIdentity = (a: number[][]) => a.every((r, i) => r.every((v, j) => v === (i === j ? 1 : 0)));
function nonzeros(a: number[][]): number {
  let n = 0;
  for (const r of a) for (const v of r) if (v !== 0) n++;
  return n;
}

/** Largest state, input or output count typeset as MathML matrices. */
export const MATRIX_MAX = 12;

/** Equation rows shown at first, and added per "Show more": MathML layout is the cost of a row. */
export const ROWS_SHOWN = 100;

/** Fills `list` with the first ROWS_SHOWN rows; returns the "Show more" button when there are more. */
function shownInPages(list: HTMLElement, eqs: Equation[], what: string): HTMLElement[] {
  let shown = 0;
  const more = h('button', { type: 'button', class: 'secondary', 'data-testid': 'bg-rows-more' });
  const step = () => {
    const end = Math.min(eqs.length, shown + ROWS_SHOWN);
    appendInChunks(list, eqs.slice(shown, end), (e) => math(equationRow(e), 'block'), 20);
    shown = end;
    list.dataset.shown = String(shown);
    more.textContent = `Show ${Math.min(ROWS_SHOWN, eqs.length - shown)} more of ${eqs.length} ${what}`;
    more.hidden = shown >= eqs.length;
  };
  more.addEventListener('click', step);
  step();
  return eqs.length > ROWS_SHOWN ? [more] : [];
}

/** Builds a details element's content the first time it is opened (a closed one costs nothing). */
function whenOpened(details: HTMLDetailsElement, build: () => void): void {
  let built = false;
  details.addEventListener('toggle', () => {
    if (details.open && !built) {
      built = true;
      build();
    }
  });
}

const lastRendered = new WeakMap<HTMLElement, ViewAnalysis>();

/** The analysis the container shows now (for a view mounted after the first render). */
export const renderedView = (container: HTMLElement): ViewAnalysis | undefined => lastRendered.get(container);

export function renderEquations(container: HTMLElement, view: ViewAnalysis): void {
  renderInto(container, view);
  lastRendered.set(container, view);
  container.dispatchEvent(new CustomEvent(EQUATIONS_RENDERED, { detail: view }));
}

function renderInto(container: HTMLElement, view: ViewAnalysis): void {
  const snap = view.stateSpace ? snapped(view.stateSpace) : undefined;
  const ss = snap?.ss;
  const parts: Node[] = [h('h3', {}, 'State equations')];
  if (!ss || !view.graph || !view.causality) {
    parts.push(h('p', { class: 'error' }, `No equations: ${view.problem?.message ?? 'the graph could not be derived'}`));
    container.replaceChildren(...parts);
    return;
  }
  const names = (list: string[], els: string[]) => list.map((n, i) => `${n} (${els[i]})`).join(', ') || 'none';
  parts.push(
    h(
      'p',
      {},
      `States (storages in integral causality): ${names(ss.states, ss.stateElements)}. Inputs (sources, by bond number): ${names(ss.inputs, ss.inputElements)}.` +
        (view.causality.derivativeCausality.length ? ` Derivative causality: ${view.causality.derivativeCausality.join(', ')}, eliminated into the effective inertia M.` : ''),
    ),
  );
  const x = ss.states.map((s) => variable(s));
  const xdot = ss.states.map((s) => variable(s, true));
  const u = ss.inputs.map((s) => variable(s));
  const y = ss.outputs.map((s) => variable(s));
  // A matrix is typeset only while it is readable (and cheap: an n×n MathML table is n² cells);
  // a larger system is shown row by row, its rows added in slices.
  const typeset = Math.max(ss.states.length, ss.inputs.length, ss.outputs.length) <= MATRIX_MAX;
  if (typeset) {
    const stateForm = m('mrow', {}, columnMath(xdot), m('mo', {}, '='), matrixMath(ss.A, 'A'), columnMath(x));
    if (u.length) stateForm.append(m('mo', {}, '+'), matrixMath(ss.B, 'B'), columnMath(u));
    parts.push(h('div', { class: 'bg-math-block', 'data-testid': 'bg-state-matrices' }, math(stateForm, 'block', 'x dot = A x + B u')));
  } else {
    parts.push(
      h(
        'p',
        { 'data-testid': 'bg-state-sizes' },
        `ẋ = A·x + B·u with A ${ss.states.length}×${ss.states.length} (${nonzeros(ss.A).toLocaleString('en-US')} non-zeros) and B ${ss.states.length}×${ss.inputs.length}: ` +
          `too large to typeset as matrices (more than ${MATRIX_MAX} rows or columns), so row by row; Export JSON and the CLI give them whole.`,
      ),
    );
  }
  const rows = h('div', { class: 'bg-math-rows', 'data-testid': 'bg-state-rows' });
  parts.push(rows, ...shownInPages(rows, stateEquationRows(ss), 'state equations'));
  if (snap && snap.count) {
    parts.push(
      h(
        'p',
        { class: 'hint', 'data-testid': 'bg-snapped' },
        `${snap.count} ${snap.count === 1 ? 'entry' : 'entries'} (at most ${fmt(snap.largest, 2)}) within ${ROUND_OFF_TOLERANCE.toExponential(0)} of their matrix's largest ` +
          'entry are shown as 0: round-off of the elimination, not physics.',
      ),
    );
  }
  parts.push(symbolicSection(view, ss));
  if (!isIdentity(ss.effectiveInertia)) {
    parts.push(
      typeset
        ? h('p', {}, 'The dependent storages make the left-hand side M·ẋ (the thesis’s bt for p3): ', math(m('mrow', {}, m('mi', {}, 'M'), m('mo', {}, '='), matrixMath(ss.effectiveInertia, 'M'))))
        : h('p', {}, `The dependent storages make the left-hand side M·ẋ, M ${ss.states.length}×${ss.states.length} with ${nonzeros(ss.effectiveInertia).toLocaleString('en-US')} non-zeros.`),
    );
  }
  if (ss.outputs.length) {
    const outRows = h('details', {}, h('summary', {}, `Outputs y = C·x + D·u (${ss.outputs.length > MATRIX_MAX ? `${ss.outputs.length} outputs` : ss.outputs.join(', ')})`));
    if (typeset) {
      const outForm = m('mrow', {}, columnMath(y), m('mo', {}, '='), matrixMath(ss.C, 'C'), columnMath(x));
      if (u.length) outForm.append(m('mo', {}, '+'), matrixMath(ss.D, 'D'), columnMath(u));
      outRows.append(math(outForm, 'block'));
    }
    whenOpened(outRows, () => {
      const list = h('div', { class: 'bg-math-rows' });
      outRows.append(list, ...shownInPages(list, outputEquationRows(ss), 'output equations'));
    });
    parts.push(outRows);
  }

  const causal = h('details', { 'data-testid': 'bg-causal-equations' }, h('summary', {}, 'Causal equations, symbolically (what the derivation solves)'));
  const list = h('ul', { class: 'bg-causal-list' });
  const graph = view.graph;
  const causality = view.causality;
  const legend = h('p', { class: 'hint' }, 'Parameters: ');
  causal.append(list, legend, h('p', { class: 'hint' }, 'u_k is the value of the source on bond k; a dot is d/dt.'));
  whenOpened(causal, () => {
    appendInChunks(list, causalEquations(graph, causality, view.symbols), ({ element, equations }) =>
      equations.length ? h('li', {}, h('span', { class: 'bg-eq-element' }, element), ...equations.flatMap((e, i) => [i ? ', ' : ' ', math(equationRow(e))])) : undefined,
    );
    const withValue = graph.elements.flatMap((el) => {
      const sym = view.symbols.get(el.id);
      const value = el.parameters.inertance ?? el.parameters.capacitance ?? el.parameters.resistance ?? el.parameters.modulus;
      return sym && value !== undefined ? [{ el, sym, value }] : [];
    });
    appendInChunks(legend, withValue, ({ el, sym, value }, i) => {
      const frag = document.createDocumentFragment();
      frag.append(i ? '; ' : '', math(m('mrow', {}, exprMath({ kind: 'id', base: sym.base, ...(sym.sub ? { sub: sym.sub } : {}) }), m('mo', {}, '='), numberMath(value))), ` (${el.id})`);
      return frag;
    });
  });
  parts.push(causal);
  container.replaceChildren(...parts);
}

/**
 * ẋ = A(θ)·x + B(θ)·u in the parameter symbols, each row beside its numbers, from the symbolic
 * worker (mathjs; the cost of simplification is why it is off the main thread and only on request).
 */
function symbolicSection(view: ViewAnalysis, ss: StateSpace): HTMLElement {
  const details = h(
    'details',
    { 'data-testid': 'bg-symbolic' },
    h('summary', {}, 'State equations in symbols (mathjs), with the numbers beside them'),
  );
  const status = h('p', { class: 'hint', 'data-testid': 'bg-symbolic-status' }, 'Deriving in the background…');
  details.append(status);
  whenOpened(details, () => {
    if (ss.states.length > SYMBOLIC_LIMITS.states || (view.graph?.elements.length ?? 0) > SYMBOLIC_LIMITS.elements) {
      status.textContent = `Symbolic equations are written for up to ${SYMBOLIC_LIMITS.states} states and ${SYMBOLIC_LIMITS.elements} elements; this graph has ${ss.states.length} and ${view.graph?.elements.length}. The numeric form above stands.`;
      return;
    }
    // mathjs (to read the worker's trees back) is fetched only now, not with the page.
    void Promise.all([deriveSymbolicInWorker(docToJson(view.doc), view.graph!.fileName, []), import('../../sim/bondgraph/symbolic/protocol.ts')]).then(([reply, { reviveSpace }]) => {
      if (!reply.ok) {
        if (reply.error !== 'superseded') status.textContent = `No symbolic form: ${reply.error}`;
        return;
      }
      const sym = reviveSpace(reply);
      const names = new Map(sym.parameters.map((p) => [p.name, p.symbol]));
      const symbolOf = (k: string) => names.get(k);
      const table = h('table', { class: 'bg-symbolic-rows', 'data-testid': 'bg-symbolic-rows' });
      const isZero = (c: (typeof sym.A)[number][number]) => c.type === 'ConstantNode' && Number(c.toString()) === 0;
      sym.states.forEach((s, i) => {
        const row = m('mrow', {}, exprMath(variable(s, true)), m('mo', {}, '='));
        let first = true;
        const terms: [typeof sym.A[number][number], string][] = [...sym.A[i].map((c, j): [typeof c, string] => [c, sym.states[j]]), ...sym.B[i].map((c, j): [typeof c, string] => [c, sym.inputs[j]])];
        for (const [c, x] of terms) {
          if (isZero(c)) continue;
          if (!first) row.append(m('mo', {}, '+'));
          first = false;
          row.append(m('mrow', {}, m('mo', {}, '('), treeMath(c as never, symbolOf), m('mo', {}, ')')), m('mo', {}, '·'), exprMath(variable(x)));
        }
        if (first) row.append(m('mn', {}, '0'));
        table.append(h('tr', {}, h('td', {}, math(row, 'block')), h('td', { class: 'hint' }, math(equationRow(stateEquationRows(ss)[i])))));
      });
      const legend = sym.parameters.map((p) => `${p.symbol.base}${p.symbol.sub ? `_${p.symbol.sub}` : ''} = ${fmt(p.value)} (${p.element})`).join('; ');
      status.textContent = `Simplified by mathjs (rationalize) in the worker in ${fmt(reply.cpu_ms ?? 0, 3)} ms. Parameters: ${legend}.`;
      details.append(table);
      details.dataset.ready = 'true';
    });
  });
  return details;
}
