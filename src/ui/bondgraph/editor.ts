/**
 * A small graph editor: change parameters, labels and positions, add and remove elements and
 * bonds, reverse a half-arrow, and export or import the graph as JSON. It edits a document
 * (src/sim/bondgraph/editableGraph.ts) and hands every new version to the panel, which re-runs
 * causality and derivation and says what is wrong, by name.
 */
import {
  addBond,
  addElement,
  nextBondNumber,
  removeBond,
  removeElement,
  reverseBond,
  setLabel,
  setParameter,
  setPosition,
  type EditableDoc,
} from '../../sim/bondgraph/editableGraph.ts';
import { ELEMENT_TYPES, REQUIRED_PARAMETER, type ElementType } from '../../sim/bondgraph/types.ts';
import { parseDecimal } from '../decimalText.ts';
import { appendInChunks } from './chunked.ts';
import { h } from './dom.ts';

const numberField = (value: string, label: string, testid?: string) =>
  h('input', { type: 'text', inputmode: 'decimal', size: 9, value, 'aria-label': label, 'data-testid': testid }) as HTMLInputElement;

/** The field's number, or the refusal naming the field; the field is marked until it reads. */
function readNumber(input: HTMLInputElement, label: string): number | string {
  const r = parseDecimal(input.value, navigator.language);
  const problem = !r.ok ? (r.reason === 'empty' ? 'is empty (give a number)' : `: ${r.reason}`) : Number.isFinite(r.value) ? undefined : `: "${input.value.trim()}" is not a finite number`;
  if (problem === undefined) {
    input.removeAttribute('aria-invalid');
    input.removeAttribute('title');
    return (r as { value: number }).value;
  }
  const message = `${label[0].toUpperCase()}${label.slice(1)}${problem.startsWith(':') ? problem : ` ${problem}`}; the graph keeps its value.`;
  input.setAttribute('aria-invalid', 'true');
  input.title = message;
  return message;
}

/** Rows per page of the element and bond tables. */
const PAGE = 50;

export interface EditorHandlers {
  edit(doc: EditableDoc, what: string): void;
  /** An edit the document refused (duplicate id…): shown, nothing changes. */
  refuse(message: string): void;
  importText(text: string, fileName: string): void;
  exportJson(): void;
  revert(): void;
}

export class GraphEditor {
  readonly el: HTMLDetailsElement;
  private readonly body = h('div', { class: 'bg-editor-body' });
  private doc: EditableDoc | undefined;

  constructor(private readonly on: EditorHandlers) {
    const importInput = h('input', { type: 'file', accept: '.json,application/json', 'data-testid': 'bg-import' });
    importInput.addEventListener('change', () => {
      const file = importInput.files?.[0];
      importInput.value = '';
      if (file) void file.text().then((t) => this.on.importText(t, file.name));
    });
    const exportButton = h('button', { type: 'button', class: 'secondary', 'data-testid': 'bg-export' }, 'Export JSON');
    exportButton.addEventListener('click', () => this.on.exportJson());
    const revertButton = h('button', { type: 'button', class: 'secondary', 'data-testid': 'bg-revert' }, 'Back to the shipped graph');
    revertButton.addEventListener('click', () => this.on.revert());
    this.el = h(
      'details',
      { class: 'bg-editor', 'data-testid': 'bg-editor' },
      h('summary', {}, 'Edit the graph (saved in this browser)'),
      h('div', { class: 'bg-editor-files' }, exportButton, h('label', { class: 'file' }, 'Import JSON', importInput), revertButton),
      this.body,
    );
    this.el.addEventListener('toggle', () => this.el.open && this.paint());
  }

  /** The tables are built only while the editor is open, and in slices: a large graph has thousands of inputs. */
  render(doc: EditableDoc): void {
    this.doc = doc;
    this.painted = undefined;
    if (this.el.open) this.paint();
  }

  private painted: EditableDoc | undefined;

  private paint(): void {
    const doc = this.doc;
    if (!doc || this.painted === doc) return;
    this.painted = doc;
    this.body.replaceChildren(this.elementTable(doc), this.addElementForm(), this.bondTable(doc), this.addBondForm(doc));
  }

  private apply(change: (d: EditableDoc) => EditableDoc, what: string): void {
    if (!this.doc) return;
    try {
      this.on.edit(change(this.doc), what);
    } catch (e) {
      this.on.refuse((e as Error).message);
    }
  }

  /**
   * A number field of the tables. Text read whole (parseDecimal, as the Bike section reads its
   * fields): a number input hands "20,5" over as 205 and "1e400" as "", so an edit would use a value
   * the field does not show. Text that is no number is refused at the field (marked, with the
   * reason as its title and in the panel's message); the graph keeps its value.
   */
  private numberInput(value: number, label: string, onChange: (v: number) => void, testid?: string): HTMLInputElement {
    const input = numberField(String(value), label, testid);
    input.addEventListener('change', () => {
      const v = readNumber(input, label);
      if (typeof v === 'string') return this.on.refuse(v);
      onChange(v);
    });
    return input;
  }

  private elementTable(doc: EditableDoc): HTMLElement {
    const row = (e: EditableDoc['elements'][number]) => {
      const need = REQUIRED_PARAMETER[e.type];
      const label = h('input', { type: 'text', value: e.label ?? '', 'aria-label': `label of ${e.id}` });
      label.addEventListener('change', () => this.apply((d) => setLabel(d, e.id, label.value), `label of ${e.id}`));
      const remove = h('button', { type: 'button', class: 'secondary', 'data-testid': `bg-remove-element-${e.id}` }, 'Remove');
      remove.addEventListener('click', () => this.apply((d) => removeElement(d, e.id), `removed element ${e.id} and its bonds`));
      return h(
        'tr',
        { 'data-element-row': e.id },
        h('td', {}, e.id),
        h('td', {}, e.type),
        h('td', {}, need ? this.numberInput(e.parameters[need] ?? NaN, `${need} of ${e.id}`, (v) => this.apply((d) => setParameter(d, e.id, need, v), `${need} of ${e.id}`), `bg-param-${e.id}`) : '—'),
        h('td', {}, this.numberInput(e.position.x, `x of ${e.id}`, (v) => this.apply((d) => setPosition(d, e.id, v, e.position.y), `position of ${e.id}`))),
        h('td', {}, this.numberInput(e.position.y, `y of ${e.id}`, (v) => this.apply((d) => setPosition(d, e.id, e.position.x, v), `position of ${e.id}`))),
        h('td', {}, label),
        h('td', {}, remove),
      );
    };
    const table = h(
      'table',
      { class: 'bg-editor-table', 'data-testid': 'bg-element-table' },
      h('caption', {}, 'Elements'),
      h('tr', {}, ...['id', 'type', 'parameter', 'x', 'y', 'label', ''].map((t) => h('th', {}, t))),
    );
    return this.paged(table, doc.elements, row, 'elements');
  }

  /**
   * A table of at most PAGE rows with Previous/Next: a thousand rows of inputs would cost seconds
   * of layout, and nobody edits a large graph by scrolling through all of it at once.
   */
  private paged<T>(table: HTMLTableElement, items: readonly T[], row: (item: T) => HTMLElement, what: string): HTMLElement {
    const header = [...table.children];
    const wrap = h('div', { class: 'bg-editor-paged' }, table);
    if (items.length <= PAGE) {
      appendInChunks(table, items, row, 10);
      return wrap;
    }
    let start = 0;
    const info = h('span', { 'data-testid': `bg-page-${what}` });
    const prev = h('button', { type: 'button', class: 'secondary', 'data-testid': `bg-page-${what}-prev` }, 'Previous');
    const next = h('button', { type: 'button', class: 'secondary', 'data-testid': `bg-page-${what}-next` }, 'Next');
    const show = () => {
      table.replaceChildren(...header);
      appendInChunks(table, items.slice(start, start + PAGE), row, 10);
      info.textContent = `${what} ${start + 1}–${Math.min(items.length, start + PAGE)} of ${items.length}`;
      prev.disabled = start === 0;
      next.disabled = start + PAGE >= items.length;
    };
    prev.addEventListener('click', () => ((start = Math.max(0, start - PAGE)), show()));
    next.addEventListener('click', () => ((start = Math.min(items.length - 1, start + PAGE)), show()));
    show();
    wrap.prepend(h('div', { class: 'bg-editor-pager' }, info, ' ', prev, ' ', next));
    return wrap;
  }

  private addElementForm(): HTMLElement {
    const id = h('input', { type: 'text', placeholder: 'id, e.g. R17', 'aria-label': 'new element id', 'data-testid': 'bg-new-id' });
    const type = h('select', { 'aria-label': 'new element type', 'data-testid': 'bg-new-type' }, ...ELEMENT_TYPES.map((t) => h('option', { value: t }, t)));
    const param = numberField('1', 'new element parameter', 'bg-new-param');
    const x = numberField('0', 'new element x', 'bg-new-x');
    const y = numberField('3', 'new element y', 'bg-new-y');
    const add = h('button', { type: 'button', 'data-testid': 'bg-add-element' }, 'Add element');
    add.addEventListener('click', () => {
      const t = type.value as ElementType;
      const need = REQUIRED_PARAMETER[t];
      const p = need ? readNumber(param, `the new element's ${need}`) : 0;
      const px = readNumber(x, "the new element's x");
      const py = readNumber(y, "the new element's y");
      const bad = [p, px, py].find((v): v is string => typeof v === 'string');
      if (bad) return this.on.refuse(bad);
      this.apply(
        (d) => addElement(d, { id: id.value.trim(), type: t, parameters: need ? { [need]: p as number } : {}, position: { x: px as number, y: py as number } }),
        `added element ${id.value.trim()}`,
      );
    });
    return h('div', { class: 'bg-editor-add' }, h('strong', {}, 'New element: '), id, type, param, x, y, add);
  }

  private bondTable(doc: EditableDoc): HTMLElement {
    const sorted = [...doc.bonds].sort((a, b) => a.number - b.number);
    const row = (b: EditableDoc['bonds'][number]) => {
        const reverse = h('button', { type: 'button', class: 'secondary', 'data-testid': `bg-reverse-bond-${b.number}` }, 'Reverse');
        reverse.addEventListener('click', () => this.apply((d) => reverseBond(d, b.number), `reversed bond ${b.number}`));
        const remove = h('button', { type: 'button', class: 'secondary', 'data-testid': `bg-remove-bond-${b.number}` }, 'Remove');
        remove.addEventListener('click', () => this.apply((d) => removeBond(d, b.number), `removed bond ${b.number}`));
        return h('tr', { 'data-bond-row': b.number }, h('td', {}, String(b.number)), h('td', {}, `${b.from} → ${b.to}`), h('td', {}, reverse), h('td', {}, remove));
    };
    const table = h(
      'table',
      { class: 'bg-editor-table', 'data-testid': 'bg-bond-table' },
      h('caption', {}, 'Bonds (power positive from → to)'),
      h('tr', {}, ...['bond', 'from → to', '', ''].map((t) => h('th', {}, t))),
    );
    return this.paged(table, sorted, row, 'bonds');
  }

  private addBondForm(doc: EditableDoc): HTMLElement {
    const options = () => doc.elements.map((e) => h('option', { value: e.id }, e.id));
    const number = numberField(String(nextBondNumber(doc)), 'new bond number', 'bg-new-bond-number');
    const from = h('select', { 'aria-label': 'new bond from', 'data-testid': 'bg-new-bond-from' }, ...options());
    const to = h('select', { 'aria-label': 'new bond to', 'data-testid': 'bg-new-bond-to' }, ...options());
    const add = h('button', { type: 'button', 'data-testid': 'bg-add-bond' }, 'Add bond');
    add.addEventListener('click', () => {
      const k = readNumber(number, 'the new bond number');
      if (typeof k === 'string') return this.on.refuse(k);
      this.apply((d) => addBond(d, { number: k, from: from.value, to: to.value }), `added bond ${k}`);
    });
    return h('div', { class: 'bg-editor-add' }, h('strong', {}, 'New bond: '), number, from, ' → ', to, add);
  }
}
