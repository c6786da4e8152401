/**
 * The element inspector: what a clicked element is, its constitutive law (general, on its bonds,
 * and with its value), its parameter with units, its causality in the core's words, and which
 * entry of the plant's energy ledger it corresponds to, with that entry's value during a ride.
 * All text from the graph file (ids, labels) goes in through text nodes.
 */
import { LEDGER_BY_PLANT_BOND, ledgerBars, ledgerValue } from '../../sim/bondgraph/ledger.ts';
import { roadLedgerBars } from '../../sim/bondgraph/roadLedger.ts';
import { elementLaw, generalLaw } from '../../sim/bondgraph/laws.ts';
import { DIMENSIONLESS, parameterUnit, parameterUnitNote } from '../../sim/bondgraph/parameterUnits.ts';
import { DOMAIN_UNITS, liveBondValues, mappingDomain } from '../../sim/bondgraph/plantBonds.ts';
import { TYPE_NAMES } from '../../sim/bondgraph/symbols.ts';
import { REQUIRED_PARAMETER, type BondElement } from '../../sim/bondgraph/types.ts';
import type { ViewAnalysis } from '../../sim/bondgraph/viewAnalysis.ts';
import { fmt, h, minus } from './dom.ts';
import { equationRow, exprMath, math } from './mathml.ts';
import { hasRideState, NO_STATE } from './liveOverlay.ts';
import { Throttle } from './throttle.ts';

const J_PER_WH = 3600;

export class Inspector {
  readonly el = h('div', { class: 'bg-inspector', 'data-testid': 'bg-inspector', 'aria-live': 'polite' });
  private readonly liveBlock = h('div', { class: 'bg-inspector-live', 'data-testid': 'bg-inspector-live' });
  private view: ViewAnalysis | undefined;
  private element: BondElement | undefined;
  private latest: Float64Array | undefined;
  private readonly throttle = new Throttle(250, () => this.paintLive());

  constructor() {
    this.clear();
  }

  private clear(): void {
    this.el.removeAttribute('data-element');
    this.el.replaceChildren(h('h3', {}, 'Inspector'), h('p', { class: 'hint' }, 'Click an element of the graph to see its law, its parameter and its share of the energy ledger.'));
  }

  show(view: ViewAnalysis, id: string | undefined): void {
    this.view = view;
    const graph = view.graph;
    this.element = id === undefined ? undefined : (graph?.elements ?? view.doc.elements).find((e) => e.id === id);
    if (!this.element) return this.clear();
    const el = this.element;
    this.el.dataset.element = el.id;
    const parts: (Node | string)[] = [h('h3', {}, `${el.id} — ${TYPE_NAMES[el.type]}`)];
    if (el.label) parts.push(h('p', { class: 'bg-inspector-label', 'data-testid': 'bg-inspector-label' }, el.label));
    parts.push(this.lawBlock(el), this.parameterBlock(el), this.causalityBlock(el), this.liveBlock);
    this.el.replaceChildren(...parts);
    this.paintLive();
  }

  onSnapshot(outputs: Float64Array): void {
    // Before the ride's first step there is no state to show (liveOverlay.ts).
    this.latest = hasRideState(outputs) ? outputs : undefined;
    if (this.element) this.throttle.request();
  }

  private lawBlock(el: BondElement): HTMLElement {
    const block = h('div', { class: 'bg-inspector-law', 'data-testid': 'bg-inspector-law' }, h('h4', {}, 'Constitutive law'));
    const line = (title: string, eqs: ReturnType<typeof generalLaw>, testid: string) =>
      eqs.length ? h('p', { 'data-testid': testid }, `${title}: `, ...eqs.flatMap((e, i) => [i ? ', ' : '', math(equationRow(e))])) : undefined;
    const general = line(el.type === 'TF' || el.type === 'MTF' || el.type === 'GY' ? 'General (1 = bond in, 2 = bond out)' : 'General', generalLaw(el.type), 'bg-law-general');
    const g = this.view?.graph;
    const symbols = this.view?.symbols ?? new Map();
    if (general) block.append(general);
    if (g) {
      const own = line('On its bonds', elementLaw(g, el, symbols, false), 'bg-law-symbolic');
      const numeric = REQUIRED_PARAMETER[el.type] ? line('With its value', elementLaw(g, el, symbols, true), 'bg-law-numeric') : undefined;
      if (own) block.append(own);
      if (numeric) block.append(numeric);
      if (el.type === 'I' || el.type === 'C' || el.type === 'R' || el.type.startsWith('S')) {
        block.append(h('p', { class: 'hint' }, 'Signs: s = +1 where the half-arrow points into the element, −1 where it points out; u is the source value (an input of the state equations).'));
      }
    }
    return block;
  }

  private parameterBlock(el: BondElement): HTMLElement {
    const block = h('div', { 'data-testid': 'bg-inspector-parameter' }, h('h4', {}, 'Parameter'));
    const name = REQUIRED_PARAMETER[el.type];
    if (!name) {
      const what = el.type === '0' || el.type === '1' ? 'A junction has no parameter: it only constrains its bonds.' : 'A source has no parameter: its value is an input u of the state equations.';
      block.append(h('p', {}, what));
      return block;
    }
    const value = el.parameters[name];
    const g = this.view?.graph;
    const live = this.view?.mapping?.live;
    // The thesis plant's mapping is the one without its own domains (the road model brings its own).
    const mapping = this.view?.mapping;
    const opt = { thesisPlant: !!(mapping?.live && !mapping.domainOf) };
    const unit = g && live ? parameterUnit(g, el, (k) => mappingDomain(mapping, k), opt) : undefined;
    const note = g && live ? parameterUnitNote(el, opt) : undefined;
    const symbol = this.view?.symbols.get(el.id);
    block.append(
      h(
        'p',
        {},
        `${name} `,
        symbol ? math(exprMath({ kind: 'id', base: symbol.base, ...(symbol.sub ? { sub: symbol.sub } : {}) })) : '',
        ' = ',
        h('span', { class: 'bg-value', 'data-testid': 'bg-parameter-value' }, value === undefined ? 'missing' : minus(String(value))),
        ' ',
        h('span', { 'data-testid': 'bg-parameter-unit' }, unit ?? ''),
        unit === DIMENSIONLESS ? h('span', { class: 'hint', 'data-testid': 'bg-parameter-dimensionless' }, ' (dimensionless)') : '',
      ),
    );
    if (note) block.append(h('p', { class: 'hint', 'data-testid': 'bg-parameter-note' }, note));
    if (unit === undefined) block.append(h('p', { class: 'hint' }, 'The file gives numbers only; the unit follows from the bond domains, known for the plant’s graphs (see the label).'));
    return block;
  }

  private causalityBlock(el: BondElement): HTMLElement {
    const block = h('div', { 'data-testid': 'bg-inspector-causality' }, h('h4', {}, 'Causality'));
    const c = this.view?.causality;
    if (!c) {
      block.append(h('p', {}, 'Not assigned: the graph has errors.'));
      return block;
    }
    if (el.type === 'I' || el.type === 'C') {
      const derivative = c.derivativeCausality.includes(el.id);
      block.append(h('p', { 'data-causality': derivative ? 'derivative' : 'integral' }, derivative ? 'Derivative causality: a dependent storage, eliminated from the state equations.' : 'Integral causality: its energy variable is a state.'));
    }
    const entries = c.log.filter((s) => s.element === el.id);
    for (const s of entries) block.append(h('p', { class: s.step === 'conflict' ? 'error' : '' }, h('strong', {}, `bond ${s.bond}, ${s.step}: `), s.explanation));
    const bonds = c.bonds.filter((b) => b.from === el.id || b.to === el.id);
    block.append(
      h('ul', {}, ...bonds.map((b) => h('li', {}, `bond ${b.number}: ${b.from} → ${b.to} (half-arrow ${b.to === el.id ? 'into' : 'out of'} ${el.id}), causal stroke at ${b.strokeAt}`))),
    );
    return block;
  }

  private paintLive(): void {
    const el = this.element;
    const view = this.view;
    if (!el || !view) return;
    const mapping = view.mapping;
    const block: (Node | string)[] = [h('h4', {}, 'Energy ledger and live values')];
    if (!mapping?.live) {
      block.push(h('p', { 'data-testid': 'bg-inspector-ledger' }, 'Not live: this graph is not the running plant, so it has no ledger entry.'));
      this.liveBlock.replaceChildren(...block);
      return;
    }
    const bonds = view.doc.bonds.filter((b) => b.from === el.id || b.to === el.id);
    const ledger = bonds.length === 1 ? (mapping.ledger ?? LEDGER_BY_PLANT_BOND)[bonds[0].number] : undefined;
    const ledgerP = h('div', { 'data-testid': 'bg-inspector-ledger' });
    if (!ledger) {
      ledgerP.append(h('p', {}, el.type === '0' || el.type === '1' || el.type === 'TF' || el.type === 'MTF' || el.type === 'GY'
        ? 'Conserves power (what flows in flows out), so it has no ledger entry.'
        : 'No ledger entry corresponds to this element.'));
    } else {
      ledgerP.append(h('p', {}, `Ledger: ${ledger.meaning}.`));
      const totals = this.latest ? (mapping.ledger ? roadLedgerBars(this.latest) : ledgerBars(this.latest)) : undefined;
      for (const key of ledger.entries) {
        const v = this.latest ? ledgerValue(this.latest, key) : undefined;
        const share = v !== undefined && totals && totals.sources_j > 0 ? ` (${((100 * Math.abs(v)) / totals.sources_j).toFixed(1)} % of the energy supplied)` : '';
        ledgerP.append(
          h('p', { 'data-ledger': key }, h('code', {}, key), v === undefined ? `: ${NO_STATE} (no ride yet)` : `: ${minus(fmt(v / 1000, 4))} kJ = ${minus(fmt(v / J_PER_WH, 4))} Wh${share}`),
        );
      }
    }
    block.push(ledgerP);
    if (this.latest) {
      for (const v of liveBondValues(mapping, this.latest, (k) => bonds.some((b) => b.number === k))) {
        const d = mappingDomain(mapping, v.bond);
        const u = d ? DOMAIN_UNITS[d] : { effort: '', flow: '' };
        block.push(h('p', { 'data-bond': v.bond }, `bond ${v.bond}: e = ${minus(fmt(v.effort, 4))} ${u.effort}, f = ${minus(fmt(v.flow, 4))} ${u.flow}, e·f = ${minus(fmt(v.power_w, 4))} W`));
        // The law above is linear in the file's value; the road model's drag, rolling, losses are not.
        if (el.type === 'R' && bonds.length === 1) block.push(secantNote(el, v.effort, v.flow));
      }
    }
    this.liveBlock.replaceChildren(...block);
  }
}

/** How far an R's file value is from e/f on its bond right now (relative), above which the page says so. */
const SECANT_NOTE_REL = 1e-3;

/**
 * An R's live e/f beside its parameter: a student checks "e = R·f" against the live numbers, and for
 * the road model's drag (½ρCdA·v|v|: secant 1.43 N·s/m at 5 m/s, 1.24 at 4.4 m/s) they differ; the
 * line says it is the law, not the numbers, that is linearised. Nothing is said while f is 0.
 */
function secantNote(el: BondElement, effort: number, flow: number): HTMLElement {
  const R = el.parameters.resistance;
  const p = h('p', { class: 'hint', 'data-testid': 'bg-inspector-secant' });
  if (!(Math.abs(flow) > 0) || R === undefined) return p;
  const ratio = Math.abs(effort / flow);
  p.dataset.ratio = String(ratio);
  p.textContent =
    Math.abs(ratio - R) <= SECANT_NOTE_REL * Math.max(R, ratio)
      ? `Live |e/f| = ${fmt(ratio, 5)}: the law e = R·f with R = ${fmt(R, 5)} holds.`
      : `Live |e/f| = ${fmt(ratio, 5)}, not R = ${fmt(R, 5)}: this element's law is nonlinear, and R is its secant at the graph's nominal point (the notes above), the value the state equations use; the live numbers are the model's own.`;
  return p;
}
