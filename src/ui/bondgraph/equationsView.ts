/**
 * The derived equations on the page in MathML: the causal equations with parameter symbols
 * (what the derivation solves, in the direction the strokes give), the parameter values, and
 * ẋ = A·x + B·u, y = C·x + D·u with their numbers, as matrices and row by row.
 */
import { variable } from '../../sim/bondgraph/equationTerms.ts';
import { causalEquations } from '../../sim/bondgraph/laws.ts';
import { outputEquationRows, stateEquationRows } from '../../sim/bondgraph/stateRows.ts';
import type { ViewAnalysis } from '../../sim/bondgraph/viewAnalysis.ts';
import { h, m } from './dom.ts';
import { columnMath, equationRow, exprMath, math, matrixMath, numberMath } from './mathml.ts';

const isIdentity = (a: number[][]) => a.every((r, i) => r.every((v, j) => v === (i === j ? 1 : 0)));

export function renderEquations(container: HTMLElement, view: ViewAnalysis): void {
  const ss = view.stateSpace;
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
  const stateForm = m('mrow', {}, columnMath(xdot), m('mo', {}, '='), matrixMath(ss.A, 'A'), columnMath(x));
  if (u.length) stateForm.append(m('mo', {}, '+'), matrixMath(ss.B, 'B'), columnMath(u));
  parts.push(h('div', { class: 'bg-math-block', 'data-testid': 'bg-state-matrices' }, math(stateForm, 'block', 'x dot = A x + B u')));
  const rows = h('div', { class: 'bg-math-rows', 'data-testid': 'bg-state-rows' });
  for (const e of stateEquationRows(ss)) rows.append(math(equationRow(e), 'block'));
  parts.push(rows);
  if (!isIdentity(ss.effectiveInertia)) {
    parts.push(
      h('p', {}, 'The dependent storages make the left-hand side M·ẋ (the thesis’s bt for p3): ', math(m('mrow', {}, m('mi', {}, 'M'), m('mo', {}, '='), matrixMath(ss.effectiveInertia, 'M')))),
    );
  }
  if (ss.outputs.length) {
    const outForm = m('mrow', {}, columnMath(y), m('mo', {}, '='), matrixMath(ss.C, 'C'), columnMath(x));
    if (u.length) outForm.append(m('mo', {}, '+'), matrixMath(ss.D, 'D'), columnMath(u));
    const outRows = h('details', {}, h('summary', {}, `Outputs y = C·x + D·u (${ss.outputs.join(', ')})`), math(outForm, 'block'));
    for (const e of outputEquationRows(ss)) outRows.append(math(equationRow(e), 'block'));
    parts.push(outRows);
  }

  const causal = h('details', { 'data-testid': 'bg-causal-equations' }, h('summary', {}, 'Causal equations, symbolically (what the derivation solves)'));
  const list = h('ul', { class: 'bg-causal-list' });
  for (const { element, equations } of causalEquations(view.graph, view.causality, view.symbols)) {
    if (!equations.length) continue;
    list.append(h('li', {}, h('span', { class: 'bg-eq-element' }, element), ...equations.flatMap((e, i) => [i ? ', ' : ' ', math(equationRow(e))])));
  }
  causal.append(list);
  const legend = h('p', { class: 'hint' }, 'Parameters: ');
  let first = true;
  for (const el of view.graph.elements) {
    const sym = view.symbols.get(el.id);
    const value = el.parameters.inertance ?? el.parameters.capacitance ?? el.parameters.resistance ?? el.parameters.modulus;
    if (!sym || value === undefined) continue;
    legend.append(first ? '' : '; ', math(m('mrow', {}, exprMath({ kind: 'id', base: sym.base, ...(sym.sub ? { sub: sym.sub } : {}) }), m('mo', {}, '='), numberMath(value))), ` (${el.id})`);
    first = false;
  }
  causal.append(legend, h('p', { class: 'hint' }, 'u_k is the value of the source on bond k; a dot is d/dt.'));
  parts.push(causal);
  container.replaceChildren(...parts);
}
