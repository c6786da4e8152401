/**
 * The editor's working copy of a graph file and the edits it allows. Edits keep the document
 * well typed (ids are strings, parameters and positions numbers, every bond end an existing
 * element) but not necessarily a valid graph: removing a bond can leave a one-port without one.
 * That is deliberate, so an edit in two steps is possible; the parser then names the problem and
 * the view shows it. Each edit returns a new document and never mutates the old one.
 */
import { BondGraphError } from './errors.ts';
import { ELEMENT_TYPES, REQUIRED_PARAMETER, type Bond, type BondElement, type BondGraph, type ElementType } from './types.ts';

export interface EditableDoc {
  format: 'ebike-bondgraph/1';
  name: string;
  notes: string;
  elements: BondElement[];
  bonds: Bond[];
  outputs?: string[];
  simulation?: BondGraph['simulation'];
}

/** The simulation fields of an element (law, lawOf, source), kept as they are: the parser checks them. */
function simulationFields(e: Record<string, unknown>): Partial<BondElement> {
  return {
    ...(typeof e.law === 'string' ? { law: e.law } : {}),
    ...(e.lawOf === 'e' || e.lawOf === 'f' ? { lawOf: e.lawOf } : {}),
    ...(isObject(e.source) ? { source: e.source as unknown as BondElement['source'] } : {}),
  };
}

export function docFromGraph(g: BondGraph): EditableDoc {
  return {
    format: 'ebike-bondgraph/1',
    name: g.name,
    notes: g.notes,
    elements: g.elements.map((e) => ({ ...e, parameters: { ...e.parameters }, position: { ...e.position } })),
    bonds: g.bonds.map((b) => ({ ...b })),
    ...(g.outputs ? { outputs: [...g.outputs] } : {}),
    ...(g.simulation ? { simulation: g.simulation } : {}),
  };
}

/** The file text the editor exports: the graph file format, two-space indented. */
export function docToJson(doc: EditableDoc): string {
  const out = {
    format: doc.format,
    name: doc.name,
    notes: doc.notes,
    elements: doc.elements.map((e) => ({
      id: e.id,
      type: e.type,
      parameters: e.parameters,
      position: e.position,
      ...(e.label !== undefined ? { label: e.label } : {}),
      ...simulationFields(e as unknown as Record<string, unknown>),
    })),
    bonds: doc.bonds.map((b) => ({ number: b.number, from: b.from, to: b.to })),
    ...(doc.outputs ? { outputs: doc.outputs } : {}),
    ...(doc.simulation ? { simulation: doc.simulation } : {}),
  };
  return `${JSON.stringify(out, null, 2)}\n`;
}

const isObject = (v: unknown): v is Record<string, unknown> => typeof v === 'object' && v !== null && !Array.isArray(v);
const finite = (v: unknown): v is number => typeof v === 'number' && Number.isFinite(v);

/**
 * A stored working copy read back (localStorage): the shape is checked, not the graph rules, so
 * a saved half-finished edit comes back with its problem. Undefined if the shape is wrong.
 */
export function toEditable(raw: unknown): EditableDoc | undefined {
  if (!isObject(raw) || !Array.isArray(raw.elements) || !Array.isArray(raw.bonds)) return undefined;
  const elements: BondElement[] = [];
  for (const e of raw.elements) {
    if (!isObject(e) || typeof e.id !== 'string' || !ELEMENT_TYPES.includes(e.type as ElementType)) return undefined;
    const pos = e.position;
    if (!isObject(pos) || !finite(pos.x) || !finite(pos.y)) return undefined;
    const params = isObject(e.parameters) ? e.parameters : {};
    if (!Object.values(params).every(finite)) return undefined;
    if (e.label !== undefined && typeof e.label !== 'string') return undefined;
    elements.push({ id: e.id, type: e.type as ElementType, parameters: params as Record<string, number>, position: { x: pos.x, y: pos.y }, ...(e.label !== undefined ? { label: e.label as string } : {}), ...simulationFields(e) });
  }
  const ids = new Set(elements.map((e) => e.id));
  if (ids.size !== elements.length) return undefined;
  const bonds: Bond[] = [];
  for (const b of raw.bonds) {
    if (!isObject(b) || !Number.isInteger(b.number) || typeof b.from !== 'string' || typeof b.to !== 'string') return undefined;
    if (!ids.has(b.from) || !ids.has(b.to)) return undefined;
    bonds.push({ number: b.number as number, from: b.from, to: b.to });
  }
  const outputs = Array.isArray(raw.outputs) && raw.outputs.every((o) => typeof o === 'string') ? (raw.outputs as string[]) : undefined;
  return {
    format: 'ebike-bondgraph/1',
    name: typeof raw.name === 'string' ? raw.name : 'edited graph',
    notes: typeof raw.notes === 'string' ? raw.notes : '',
    elements,
    bonds,
    ...(outputs ? { outputs } : {}),
    ...(isObject(raw.simulation) ? { simulation: raw.simulation as EditableDoc['simulation'] } : {}),
  };
}

/** An edit the document cannot take (duplicate id, unknown element); the message says which. */
export class EditError extends BondGraphError {}

export function addElement(doc: EditableDoc, el: BondElement): EditableDoc {
  if (!el.id.trim()) throw new EditError('an element needs an id');
  if (doc.elements.some((e) => e.id === el.id)) throw new EditError(`there is already an element ${el.id}`, el.id);
  const need = REQUIRED_PARAMETER[el.type];
  const parameters = need && el.parameters[need] === undefined ? { ...el.parameters, [need]: 1 } : el.parameters;
  return { ...doc, elements: [...doc.elements, { ...el, parameters }] };
}

/** Removes the element, the bonds at it and the outputs that named those bonds. */
export function removeElement(doc: EditableDoc, id: string): EditableDoc {
  const gone = doc.bonds.filter((b) => b.from === id || b.to === id).map((b) => b.number);
  const next = gone.reduce((d, k) => removeBond(d, k), doc);
  return { ...next, elements: next.elements.filter((e) => e.id !== id) };
}

export function addBond(doc: EditableDoc, bond: Bond): EditableDoc {
  if (!Number.isInteger(bond.number) || bond.number < 1) throw new EditError('a bond number is a positive integer');
  if (doc.bonds.some((b) => b.number === bond.number)) throw new EditError(`there is already a bond ${bond.number}`, `bond ${bond.number}`);
  for (const end of [bond.from, bond.to]) {
    if (!doc.elements.some((e) => e.id === end)) throw new EditError(`bond ${bond.number}: no element ${end}`, `bond ${bond.number}`);
  }
  if (bond.from === bond.to) throw new EditError(`bond ${bond.number} would start and end on ${bond.from}`, `bond ${bond.number}`);
  return { ...doc, bonds: [...doc.bonds, { ...bond }] };
}

/**
 * Removes bond k and the outputs naming it (e_k, f_k, p_k, q_k): otherwise the parser would
 * report the stale output before the real consequence, the element left without its bond.
 */
export function removeBond(doc: EditableDoc, k: number): EditableDoc {
  const outputs = doc.outputs?.filter((o) => Number(o.slice(1)) !== k);
  return { ...doc, bonds: doc.bonds.filter((b) => b.number !== k), ...(outputs ? { outputs } : {}) };
}

export function reverseBond(doc: EditableDoc, k: number): EditableDoc {
  return { ...doc, bonds: doc.bonds.map((b) => (b.number === k ? { ...b, from: b.to, to: b.from } : b)) };
}

function updateElement(doc: EditableDoc, id: string, change: (e: BondElement) => BondElement): EditableDoc {
  if (!doc.elements.some((e) => e.id === id)) throw new EditError(`no element ${id}`, id);
  return { ...doc, elements: doc.elements.map((e) => (e.id === id ? change(e) : e)) };
}

export function setParameter(doc: EditableDoc, id: string, name: string, value: number): EditableDoc {
  if (!Number.isFinite(value)) throw new EditError(`element ${id}: parameter "${name}" must be a finite number`, id);
  return updateElement(doc, id, (e) => ({ ...e, parameters: { ...e.parameters, [name]: value } }));
}

export function setPosition(doc: EditableDoc, id: string, x: number, y: number): EditableDoc {
  if (!Number.isFinite(x) || !Number.isFinite(y)) throw new EditError(`element ${id}: a position is two finite numbers`, id);
  return updateElement(doc, id, (e) => ({ ...e, position: { x, y } }));
}

export function setLabel(doc: EditableDoc, id: string, label: string): EditableDoc {
  return updateElement(doc, id, (e) => ({ ...e, label }));
}

/** The next free bond number (one more than the largest). */
export const nextBondNumber = (doc: EditableDoc) => Math.max(0, ...doc.bonds.map((b) => b.number)) + 1;
